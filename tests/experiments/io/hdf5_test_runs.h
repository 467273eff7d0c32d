#pragma once
// Test data shared by the HDF5 writer tests (test_hdf5_writer.cpp,
// test_hdf5_record.cpp): two runs with every field filled or none, the
// bit-exact comparison, and a fixture with a directory of its own per test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "analysis/run_result.h"
#include "experiments/io/hdf5_writer.h"

namespace lwr::test_runs {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------
// Deterministic test data: every field filled, seeded, so failures reproduce.

class Filler {
 public:
  explicit Filler(unsigned seed) : rng_(seed) {}
  double real() { return std::uniform_real_distribution<double>(-10.0, 10.0)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  template <class Vec>
  Vec vec() {
    Vec v;
    for (int i = 0; i < v.size(); ++i) v[i] = real();
    return v;
  }
  template <class Vec>
  std::vector<Vec> rows(std::size_t n) {
    std::vector<Vec> out;
    for (std::size_t k = 0; k < n; ++k) out.push_back(vec<Vec>());
    return out;
  }
  std::vector<double> scalars(std::size_t n) {
    std::vector<double> out;
    for (std::size_t k = 0; k < n; ++k) out.push_back(real());
    return out;
  }

 private:
  std::mt19937_64 rng_;
};

// Every field of analysis/run_record.h that is always recorded (the sensor
// fields stay empty, as with ideal sensors); t is 1 kHz ticks.
inline void fillTicks(RunResult& run, std::size_t n, Filler& f) {
  forEachRecordField(
      [&](const RecordField& field, auto& series) {
        using Row = typename std::decay_t<decltype(series)>::value_type;
        if (field.presence != Presence::Always) return;
        for (std::size_t k = 0; k < n; ++k) {
          Row row = RecordElement<Row>::zero();
          // row is ours and not const: its scalars may be written.
          auto* scalars = const_cast<typename RecordElement<Row>::Scalar*>(RecordElement<Row>::scalars(row));
          for (std::size_t i = 0; i < field.rowSize(); ++i) {
            if constexpr (std::is_same_v<typename RecordElement<Row>::Scalar, int>) {
              scalars[i] = f.integer(0, 4);
            } else {
              scalars[i] = f.real();
            }
          }
          series.push_back(row);
        }
      },
      run);
  for (std::size_t k = 0; k < n; ++k) run.t[k] = 0.001 * static_cast<double>(k);
}

// Values whose bits a lossy or converting path would change.
inline void plantSpecialValues(RunResult& run) {
  run.q[0] << kNaN, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), -0.0,
      std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest();
  run.contact_link[1] = 0;
  run.mode[2] = 4;
}

// N = 5, everything filled. Named "test2" so that creation order (test2,
// test10) differs from alphabetical order.
inline RunResult makeFullRun() {
  Filler f(20081013u);
  RunResult run;
  run.name = "test2";
  run.status = RunStatus();
  run.parameters = {{"obstacle.stiffness", 5000.0},
                    {"strategy", std::string("reflex")},
                    {"observer.K_I", std::vector<double>{25, 26, 27, 28, 29, 30, 31}},
                    {"empty_list", std::vector<double>{}},
                    {"dt_s", 0.001}};
  run.metrics = {{"peak_contact_force_N", 41.5}, {"impact_speed_m_per_s", kNaN}, {"num_impacts", 2.0}};
  run.text_metrics = {{"links_hit", "4,5"}};
  fillTicks(run, 5, f);
  plantSpecialValues(run);
  run.events = {{0.002, "contact_onset", 4, 1.25},
                {0.003, "a_kind_name_longer_than_thirty_two_characters", 0, -0.5},
                {0.004, "contact_loss", 7, kNaN}};
  return run;
}

// N = 0, failed, a string where the other run has a double.
inline RunResult makeEmptyRun() {
  RunResult run;
  run.name = "test10";
  run.status = RunStatus::failure(std::string(100, 'x'));  // longer than the 64-byte minimum width
  run.parameters = {{"obstacle.stiffness", std::string("soft")}, {"other", 1.0}};
  run.metrics = {{"peak_contact_force_N", 0.0}, {"rest_time_s", 1.5}};
  return run;
}

inline const std::vector<std::string> kSummaryParameters = {"obstacle.stiffness", "dt_s", "missing"};

// ---------------------------------------------------------------------------
// Comparison helpers.

inline std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

inline ::testing::AssertionResult sameBits(const std::vector<double>& actual, const std::vector<double>& expected) {
  if (actual.size() != expected.size()) {
    return ::testing::AssertionFailure() << "size " << actual.size() << " != " << expected.size();
  }
  for (std::size_t i = 0; i < actual.size(); ++i) {
    if (bits(actual[i]) != bits(expected[i])) {
      return ::testing::AssertionFailure() << "element " << i << ": " << actual[i] << " != " << expected[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// Each test gets its own directory: ctest may run them in parallel.
class Hdf5Writer : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("lwr_test_hdf5_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Writes the two standard runs to `file` and returns its path.
  std::string writeStandard(const std::string& file) {
    const std::string p = path(file);
    writeRunsToHdf5(p, {makeFullRun(), makeEmptyRun()}, {"lwr-sim --test 1 # δ̇ UTF-8", "2008-05-19T09:00:00Z"},
                    kSummaryParameters);
    return p;
  }

  std::filesystem::path dir_;
};

}  // namespace lwr::test_runs
