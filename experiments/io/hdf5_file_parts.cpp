#include "experiments/io/hdf5_file_parts.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <limits>
#include <set>
#include <utility>

#include "experiments/io/hdf5_objects.h"
#include "lwr_version.h"

namespace lwr::h5 {
namespace {

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

double summaryParameter(const RunResult& run, const std::string& name) {
  for (const auto& [key, value] : run.parameters) {
    if (key != name) continue;
    if (const auto* d = std::get_if<double>(&value)) return *d;
    break;  // present but not a double
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double metric(const RunResult& run, const std::string& name) {
  for (const auto& [key, value] : run.metrics) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// Text metrics (e.g. links_hit) as string columns, "" where a run lacks one.
void addTextMetrics(Table& table, const std::vector<RunResult>& runs) {
  std::vector<std::string> text_names;
  for (const RunResult& run : runs)
    for (const auto& [key, value] : run.text_metrics)
      if (std::find(text_names.begin(), text_names.end(), key) == text_names.end()) text_names.push_back(key);
  for (const std::string& m : text_names) {
    std::vector<std::string> values;
    for (const RunResult& run : runs) {
      std::string v;
      for (const auto& [key, value] : run.text_metrics)
        if (key == m) v = value;
      values.push_back(v);
    }
    table.addString(m, std::move(values), kMinNameWidth);
  }
}

}  // namespace

void writeRootAttributes(hid_t file, const FileInfo& info, const WriteOptions& options) {
  writeStringAttribute(file, "software_version",
                       options.software_version.empty() ? LWR_SOFTWARE_VERSION : options.software_version);
  writeStringAttribute(file, "git_commit", options.git_commit.empty() ? LWR_GIT_COMMIT : options.git_commit);
  writeStringAttribute(file, "created_utc", info.created_utc.empty() ? utcNow() : info.created_utc);
  writeStringAttribute(file, "command_line", info.command_line);
  writeStringAttribute(file, "schema_version", kSchemaVersion);
  for (const auto& [name, value] : options.root_attributes) writeStringAttribute(file, name, value);
  for (const auto& [name, values] : options.root_string_lists) writeStringListAttribute(file, name, values);
}

std::vector<std::string> metricUnion(const std::vector<RunResult>& runs) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const RunResult& run : runs) {
    for (const auto& m : run.metrics) {
      if (seen.insert(m.first).second) names.push_back(m.first);
    }
  }
  return names;
}

void writeSummary(hid_t file, const std::vector<RunResult>& runs, const std::vector<std::string>& summary_parameters) {
  std::vector<std::string> names, statuses;
  for (const RunResult& run : runs) {
    names.push_back(run.name);
    statuses.push_back(run.status.text());
  }
  auto column = [&](auto value_of) {
    std::vector<double> values;
    for (const RunResult& run : runs) values.push_back(value_of(run));
    return values;
  };
  Table table(runs.size());
  table.addString("name", std::move(names), kMinNameWidth);
  for (const std::string& p : summary_parameters) {
    table.addDouble(p, column([&](const RunResult& run) { return summaryParameter(run, p); }));
  }
  table.addString("status", std::move(statuses), kMinNameWidth);
  for (const std::string& m : metricUnion(runs)) {
    table.addDouble(m, column([&](const RunResult& run) { return metric(run, m); }));
  }
  addTextMetrics(table, runs);
  table.write(file, "summary", "one row per run: name, summary parameters, status, metrics (NaN where missing)");
}

Handle createTimingGroup(hid_t file, const WriteOptions& options) {
  Handle timing = createGroup(file, "timing");
  writeStringAttribute(timing.id(), "description",
                       "wall-clock and CPU times, host and worker ids; not part of any equality check");
  for (const auto& [name, value] : options.timing_attributes) writeAttribute(timing.id(), name, value);
  return timing;
}

bool isSha256Hex(const std::string& text) {
  return text.size() == 64 && text.find_first_not_of("0123456789abcdef") == std::string::npos;
}

void writeModelFiles(hid_t file, const std::vector<RunResult>& runs) {
  const Handle group = createGroup(file, kModelFilesGroup);
  std::set<std::string> written;
  for (const RunResult& run : runs)
    for (const ModelFileUse& m : run.model_files) {
      if (!written.insert(m.sha256).second) continue;
      const Handle entry = createGroup(group.id(), m.sha256);
      writeStringAttribute(entry.id(), "path", m.path);
      writeStringAttribute(entry.id(), "content", m.content);
    }
}

void removeTemporary(const std::string& tmp) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(tmp, ec)) std::filesystem::remove(tmp, ec);
}

}  // namespace lwr::h5
