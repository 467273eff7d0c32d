// The pipeline study's group in a finished batch file (experiments/io/pipeline_hdf5.h).
#include "experiments/io/pipeline_hdf5.h"

#include <filesystem>
#include <functional>

#include "experiments/io/atomic_file.h"
#include "experiments/io/hdf5_file_parts.h"
#include "experiments/io/hdf5_objects.h"

namespace lwr {
namespace {

using h5::Handle;

constexpr const char* kDescription =
    "lwr-batch --study pipeline: random contacts on every link at each sensor noise level, the collision "
    "pipeline scored against the truth (docs/pipeline.md); `confusion`: cases by true link x isolated link, "
    "`groups`: medians of the scores (docs/schema.md, /study/pipeline)";

void writeConfusion(hid_t loc, const PipelineStudyAnalysis& a) {
  const std::size_t n = a.confusion.size() * 7;
  std::vector<int> level, link;
  std::vector<double> tau, qn, counts;
  for (std::size_t l = 0; l < a.confusion.size(); ++l)
    for (std::size_t row = 0; row < 7; ++row) {
      level.push_back(static_cast<int>(l));
      link.push_back(static_cast<int>(row) + 1);
      tau.push_back(a.tau_noise_Nm[l]);
      qn.push_back(a.q_noise_rad[l]);
      for (double c : a.confusion[l][row]) counts.push_back(c);
    }
  h5::Table t(n);
  t.addInt("noise_level", std::move(level));
  t.addDouble("tau_noise_Nm", std::move(tau));
  t.addDouble("q_noise_rad", std::move(qn));
  t.addInt("true_link", std::move(link));
  t.addDoubleArray("cases", kConfusionColumns, std::move(counts));
  t.write(loc, "confusion",
          "cases per noise level and true link (most frequent over the scored ticks): cases[j] isolated as link j "
          "(0 none) for j = 0..7, cases[8] no scored tick (row: the placed link)");
}

void groupColumn(h5::Table& t, const std::vector<PipelineStudyGroup>& groups, const std::string& name,
                 const std::function<double(const PipelineStudyGroup&)>& value) {
  std::vector<double> v;
  for (const PipelineStudyGroup& g : groups) v.push_back(value(g));
  t.addDouble(name, std::move(v));
}

void writeGroups(hid_t loc, const std::vector<PipelineStudyGroup>& groups) {
  h5::Table t(groups.size());
  std::vector<int> level, link;
  for (const PipelineStudyGroup& g : groups) {
    level.push_back(g.level);
    link.push_back(g.link);
  }
  t.addInt("noise_level", std::move(level));
  t.addInt("link", std::move(link));
  using G = const PipelineStudyGroup&;
  groupColumn(t, groups, "tau_noise_Nm", [](G g) { return g.tau_noise_Nm; });
  groupColumn(t, groups, "q_noise_rad", [](G g) { return g.q_noise_rad; });
  groupColumn(t, groups, "cases", [](G g) { return g.cases; });
  groupColumn(t, groups, "scored_cases", [](G g) { return g.scored_cases; });
  groupColumn(t, groups, "isolation_accuracy_median", [](G g) { return g.isolation_accuracy; });
  groupColumn(t, groups, "identification_error_median", [](G g) { return g.identification_error; });
  groupColumn(t, groups, "identification_error_filtered_median", [](G g) { return g.identification_error_filtered; });
  groupColumn(t, groups, "contact_point_error_m_median", [](G g) { return g.contact_point_error_m; });
  groupColumn(t, groups, "classification_accuracy_median", [](G g) { return g.classification_accuracy; });
  groupColumn(t, groups, "detection_delay_s_median", [](G g) { return g.detection_delay_s; });
  t.write(loc, "groups",
          "per noise level and link (0: all; a case by its true link, else its placed link): case counts and the "
          "medians over the scored cases of each case's scores (docs/schema.md)");
}

void writeGroup(const std::string& file, const PipelineStudyAnalysis& a, const PipelinePlacement& p) {
  Handle f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), h5::flushAndCloseFile, "cannot open '" + file + "'");
  {
    const Handle study = h5::createGroup(f.id(), "study");
    const Handle g = h5::createGroup(study.id(), "pipeline");
    h5::writeStringAttribute(g.id(), "description", kDescription);
    h5::writeAttribute(g.id(), "seed", AttributeValue(static_cast<double>(p.seed)));
    h5::writeAttribute(g.id(), "contacts_per_link", AttributeValue(static_cast<double>(p.contacts_per_link)));
    h5::writeAttribute(g.id(), "placed_per_link", AttributeValue(std::vector<double>(p.placed.begin(), p.placed.end())));
    h5::writeAttribute(g.id(), "not_placed_per_link",
                       AttributeValue(std::vector<double>(p.failed.begin(), p.failed.end())));
    writeConfusion(g.id(), a);
    writeGroups(g.id(), a.groups);
  }
  h5::check(f.close(), "cannot close (flush) '" + file + "'");
}

}  // namespace

void writePipelineStudy(const std::string& path, const PipelineStudyAnalysis& analysis, const PipelinePlacement& p) {
  h5::writeDurably(path, "writing /study/pipeline", [&](const std::string& tmp) {
    std::filesystem::copy_file(path, tmp, std::filesystem::copy_options::overwrite_existing);
    writeGroup(tmp, analysis, p);
  });
}

}  // namespace lwr
