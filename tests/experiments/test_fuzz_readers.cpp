// A seeded fuzz test of the readers of user input, in process: thousands of
// inputs mutated from the shipped files (the scenario INI files of
// experiments/examples/, the grids of experiments/studies/, the model YAML
// files under model/, and an option file and a command line of every option
// of docs/options.md at its default) by byte flips, line deletions and
// duplications, numbers replaced by NaN, inf, huge, negative or empty values,
// and truncation. Each goes to its reader (the option parser and
// applyOptions, the INI reader and loadScenarioFile, the grid reader with its
// count, first cases and their checks, validateScenario and the work
// estimate, the model-file reader) and must end in success or an InputError
// (OptionError, ParameterError: exit 2), never in a crash or another
// exception. A hang is caught by the CTest timeout (tests/CMakeLists.txt).
// The seed is fixed: a failure prints the input, and the same run finds it again.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/batch/grid.h"
#include "experiments/scenario/ini.h"
#include "experiments/scenario/options.h"
#include "model/lwr_parameters.h"

namespace lwr {
namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::vector<std::string> shippedFiles(const std::string& folder, const std::string& extension) {
  std::vector<std::string> texts;
  std::vector<fs::path> paths;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(LWR_SOURCE_DIR) / folder))
    if (entry.path().extension() == extension) paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());  // the same order, hence the same inputs, on every machine
  for (const fs::path& p : paths) texts.push_back(readFile(p));
  return texts;
}

// An option file setting every option of docs/options.md to its default,
// by section, as a user would write it.
std::string everyOptionFile() {
  std::string text, section;
  for (const OptionSpec& spec : optionTable()) {
    const std::string name = spec.name;
    if (name == "name") continue;
    const std::size_t dot = name.find('.');
    const std::string sec = dot == std::string::npos ? "" : name.substr(0, dot);
    if (sec != section && !sec.empty()) text += "\n[" + sec + "]\n";
    if (sec.empty() && !section.empty()) continue;  // a name without a dot goes before the first section
    section = sec.empty() ? section : sec;
    std::string value = spec.default_text;
    if (value == "\"\"") value = "";
    text += (dot == std::string::npos ? name : name.substr(dot + 1)) + " = " + value + "\n";
  }
  return "name = fuzz\nstrategy = nullspace\n" + text;
}

// The values that break readers: not numbers, beyond a double, beyond an
// int, below zero, empty, denormal, hex.
const std::vector<std::string> kNastyNumbers = {
    "nan", "NaN", "inf", "-inf", "1e308", "1e309", "-1e300", "1e-300", "1e-320", "", "-1", "0", "-0",
    "1e20", "2147483648", "4294967296", "99999999999999999999999", "0x10", "+", "-", ".", "1e", "1,", ";"};

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : gen_(seed) {}

  std::size_t below(std::size_t n) { return n ? static_cast<std::size_t>(gen_() % n) : 0; }

  // One to three mutations of `text`.
  std::string mutate(std::string text) {
    const std::size_t count = 1 + below(3);
    for (std::size_t m = 0; m < count; ++m) text = once(std::move(text));
    return text;
  }

  std::string nasty() { return kNastyNumbers[below(kNastyNumbers.size())]; }

 private:
  std::string once(std::string t) {
    switch (below(7)) {
      case 0: return flipByte(std::move(t));
      case 5: return replaceValue(t);
      case 1: return editLine(std::move(t), false);
      case 2: return editLine(std::move(t), true);
      case 3:
      case 4: return replaceNumber(std::move(t));
      default: return t.substr(0, below(t.size() + 1));  // truncation
    }
  }

  std::string flipByte(std::string t) {
    if (t.empty()) return "\xff";
    const std::size_t i = below(t.size());
    t[i] = below(2) ? static_cast<char>(gen_() & 0xFF) : static_cast<char>(t[i] ^ (1 << below(8)));
    return t;
  }

  // Deletes one line, or duplicates it.
  std::string editLine(const std::string& t, bool duplicate) {
    std::vector<std::string> lines = split(t, '\n');
    const std::size_t i = below(lines.size());
    if (duplicate) lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
    else lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
  }

  // The value of a `key = value` line (or a YAML `key: value`) becomes a
  // nasty number, or the value of another such line (a string where a number is due).
  std::string replaceValue(const std::string& t) {
    std::vector<std::string> lines = split(t, '\n');
    std::vector<std::size_t> keyed;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].find_first_of("=:") != std::string::npos) keyed.push_back(i);
    if (keyed.empty()) return flipByte(t);
    auto valueOf = [&](std::size_t i) { return lines[i].substr(lines[i].find_first_of("=:") + 1); };
    std::string& line = lines[keyed[below(keyed.size())]];
    const std::string value = below(2) ? " " + nasty() : valueOf(keyed[below(keyed.size())]);
    line = line.substr(0, line.find_first_of("=:") + 1) + value;
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
  }

  // A number of the text (digits, with sign, point and exponent) becomes a nasty one.
  std::string replaceNumber(const std::string& t) {
    std::vector<std::pair<std::size_t, std::size_t>> numbers;
    for (std::size_t i = 0; i < t.size();) {
      if (!std::isdigit(static_cast<unsigned char>(t[i]))) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < t.size() && (std::isdigit(static_cast<unsigned char>(t[j])) || t[j] == '.' || t[j] == 'e' ||
                              ((t[j] == '-' || t[j] == '+') && t[j - 1] == 'e')))
        ++j;
      numbers.emplace_back(i, j - i);
      i = j;
    }
    if (numbers.empty()) return flipByte(t);
    const auto [pos, len] = numbers[below(numbers.size())];
    return t.substr(0, pos) + nasty() + t.substr(pos + len);
  }

  std::mt19937_64 gen_;
};

// Runs one reader on one input: success or InputError pass; any other
// exception fails the test with the input (escaped), saved for a rerun.
class Harness {
 public:
  explicit Harness(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }

  void feed(const std::string& reader, const std::string& input, const std::function<void()>& run) {
    ++inputs_;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      run();
      ++accepted_;
    } catch (const InputError&) {
      ++refused_;  // exit 2
    } catch (const std::exception& e) {
      const fs::path saved = dir_ / ("failure-" + std::to_string(inputs_) + ".txt");
      std::ofstream(saved, std::ios::binary) << input;
      ADD_FAILURE() << reader << ": not an input error but " << typeid(e).name() << ": " << e.what()
                    << "\ninput saved as " << saved << ":\n" << input.substr(0, 2000);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s > slowest_s_) {
      slowest_s_ = s;
      slowest_ = reader;
    }
  }

  fs::path file(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  std::size_t inputs_ = 0, accepted_ = 0, refused_ = 0;
  double slowest_s_ = 0.0;
  std::string slowest_;

 private:
  fs::path dir_;
};

// The command line of a random subset of the options, at their defaults,
// then mutated word by word (a value replaced, dropped, duplicated, a stray word).
std::vector<std::string> commandLine(Mutator& m) {
  std::vector<std::string> args = {"lwr-sim"};
  for (const OptionSpec& spec : optionTable()) {
    if (m.below(4) != 0) continue;
    std::string value = spec.default_text;
    if (value == "\"\"") value = "";
    args.push_back(std::string("--") + spec.name);
    args.push_back(value);
  }
  const std::size_t edits = 1 + m.below(3);
  for (std::size_t e = 0; e < edits && args.size() > 1; ++e) {
    const std::size_t i = 1 + m.below(args.size() - 1);
    switch (m.below(5)) {
      case 0: args[i] = m.nasty(); break;
      case 1: args.erase(args.begin() + static_cast<std::ptrdiff_t>(i)); break;
      case 2: args.insert(args.begin() + static_cast<std::ptrdiff_t>(i), args[i]); break;
      case 3: args[i] = m.mutate(args[i]); break;
      default: args.push_back("stray"); break;
    }
  }
  return args;
}

void parseArgs(const std::vector<std::string>& args) {
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  const auto desc = scenarioOptions();
  const auto vm = parseCommandLine(static_cast<int>(argv.size()), argv.data(), desc);
  Scenario s;
  applyOptions(vm, s);
  checkWorkEstimate(s);
}

// The grid reader as lwr-batch uses it: the count, the first cases, their checks.
void readGrid(const std::string& text, const fs::path& path) {
  const Grid g = parseGridText(text, path.string(), path.string());
  const std::size_t n = std::min<std::size_t>(g.size(), 3);
  for (std::size_t i = 0; i < n; ++i) g.at(i);
  g.checkCases(0, 1, 1);
}

void readModel(const std::string& text, Mutator& m) {
  LoadOptions options;
  options.dynamics_set = m.below(2) ? "recommended" : "gaz2016_verbatim";
  options.allow_physically_inconsistent = m.below(2) != 0;
  parseLwrParameters(text, "fuzz.yaml", options);
}

constexpr std::uint64_t kSeed = 20261220;
constexpr int kRounds = 1000;  // 7 inputs each

TEST(FuzzReaders, MutatedShippedFilesEndInSuccessOrInputError) {
  const std::vector<std::string> scenarios = shippedFiles("experiments/examples", ".ini");
  std::vector<std::string> grids = shippedFiles("experiments/studies", ".ini");
  const std::vector<std::string> models = shippedFiles("model", ".yaml");
  ASSERT_FALSE(scenarios.empty());
  ASSERT_FALSE(grids.empty());
  ASSERT_FALSE(models.empty());
  for (const std::string& s : scenarios) grids.push_back(s);  // the example grid is among them
  Harness h(fs::path(testing::TempDir()) / ("lwr_fuzz_" + std::to_string(::getpid())));
  // LWR_FUZZ_SEED=N explores other inputs by hand; CTest runs the fixed seed.
  const char* seed_env = std::getenv("LWR_FUZZ_SEED");
  const std::uint64_t seed = seed_env ? std::strtoull(seed_env, nullptr, 10) : kSeed;
  Mutator m(seed);
  const std::string every = everyOptionFile();
  for (int round = 0; round < kRounds; ++round) {
    for (const std::string& base : {every, scenarios[m.below(scenarios.size())]}) {
      const std::string text = m.mutate(base);
      const fs::path ini = h.file("scenario.ini", text);
      h.feed("parseIni", text, [&] { parseIni(text, "fuzz.ini"); });
      h.feed("loadScenarioFile", text, [&] { checkWorkEstimate(loadScenarioFile(ini.string())); });
    }
    const std::string grid = m.mutate(grids[m.below(grids.size())]);
    const fs::path grid_path = h.file("grid.ini", grid);
    h.feed("parseGridText", grid, [&] { readGrid(grid, grid_path); });
    const std::string model = m.mutate(models[m.below(models.size())]);
    h.feed("parseLwrParameters", model, [&] { readModel(model, m); });
    const std::vector<std::string> args = commandLine(m);
    std::string shown;
    for (const std::string& a : args) shown += "'" + a + "' ";
    h.feed("parseCommandLine", shown, [&] { parseArgs(args); });
  }
  std::printf("fuzz: %zu inputs (seed %llu): %zu accepted, %zu refused as input errors; slowest input %.3f s (%s)\n",
              h.inputs_, static_cast<unsigned long long>(seed), h.accepted_, h.refused_, h.slowest_s_,
              h.slowest_.c_str());
  EXPECT_GE(h.inputs_, 7000u);
  // Both outcomes occur: the mutations are neither all harmless nor all fatal.
  EXPECT_GT(h.accepted_, h.inputs_ / 20);
  EXPECT_GT(h.refused_, h.inputs_ / 5);
}

}  // namespace
}  // namespace lwr
