// Large grids (experiments/batch/grid.h, docs/batch.md "Large grids"): the
// count is computed, case i is built from its index alone, generated values
// are not stored, `invalid = skip` keeps one bit per case, and the pre-pass
// validates the cases of a shard one at a time. A grid of 10^7 cases takes
// the time of a few cases (the enumeration took 46 us and 1.6 KB per case).
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "experiments/batch/grid.h"
#include "experiments/scenario/options.h"

namespace lwr {
namespace {

std::string value(const GridCase& c, const std::string& option) {
  for (const auto& [k, v] : c.varied)
    if (k == option) return v;
  return "<none>";
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const OptionError& e) {
    return e.what();
  }
  return "<no error>";
}

// 100 x 100 x 100 x 10 = 10^7 cases, at the cap. Every value is an integer
// of a known place in the product, so case i's values follow from i alone:
// digits of i in the radices (100, 100, 100, 10), the last option fastest.
constexpr const char* kTenMillion =
    "[obstacle]\nstiffness = 1000:1000:100000\n"
    "[sensors]\nseed = 0:1:99\n"
    "[monitor]\nspike_ticks = 1:1:100\n"
    "[sensors]\nencoder_bits = 0:1:9\n";

TEST(GridStreaming, TenMillionCasesCountedAndBuiltFromTheirIndex) {
  const Grid g = parseGridText(kTenMillion, "big.ini");
  ASSERT_EQ(g.size(), 10'000'000u);
  for (const std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{12'345}, std::size_t{5'000'017},
                              std::size_t{9'999'999}}) {
    const GridCase c = g.at(i);
    EXPECT_EQ(c.index, i);
    EXPECT_EQ(c.name, "case-" + std::string(8 - std::to_string(i).size(), '0') + std::to_string(i));
    EXPECT_EQ(c.scenario.name, c.name);
    EXPECT_EQ(c.scenario.obstacle.stiffness, 1000.0 * static_cast<double>(i / 100'000 + 1)) << i;
    EXPECT_EQ(c.scenario.sensors.seed, static_cast<int>(i / 1000 % 100)) << i;
    EXPECT_EQ(c.scenario.monitor.spike_ticks, static_cast<int>(i / 10 % 100 + 1)) << i;
    EXPECT_EQ(c.scenario.sensors.encoder_bits, static_cast<int>(i % 10)) << i;
  }
  g.checkCases(0, 1, 3);  // the first cases pass their checks, as --dry-run asks
  // One more value crosses the cap: refused, naming the line and the cap.
  std::string over = kTenMillion;
  over.replace(over.find("0:1:9"), 5, "0:1:10");
  const std::string e = errorOf([&] { parseGridText(over, "big.ini"); });
  EXPECT_NE(e.find("big.ini:8: the grid has more than 10000000 cases; allowed: at most 10000000"), std::string::npos)
      << e;
}

// A range or linspace() of 10^7 values is three numbers, not 10^7 texts.
TEST(GridStreaming, GeneratedValuesOnDemand) {
  const Grid g = parseGridText("[obstacle]\nstiffness = linspace(1e4, 2e4, 10000000)\n", "g.ini");
  ASSERT_EQ(g.size(), 10'000'000u);
  EXPECT_EQ(value(g.at(0), "obstacle.stiffness"), "1e4");  // the end points as written
  EXPECT_EQ(value(g.at(9'999'999), "obstacle.stiffness"), "2e4");
  // Interior values: the shortest decimal within 1e-12 of the range's scale (docs/batch.md).
  EXPECT_NEAR(g.at(4'999'999).scenario.obstacle.stiffness, 1e4 + 1e4 * 4'999'999.0 / 9'999'999.0, 2e4 * 1e-12);
  // The ends are checked against the option's range (an interval), and an
  // int option's step must be an integer: its second value says so.
  EXPECT_NE(errorOf([] { parseGridText("[obstacle]\nradius = linspace(0.01, -0.01, 1000)\n", "g.ini"); })
                .find("g.ini:2: obstacle.radius"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseGridText("[monitor]\nspike_ticks = 1:0.5:100\n", "g.ini"); }).find("not an integer"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseGridText("[obstacle]\nstiffness = 1:1e-300:2\n", "g.ini"); }).find("the cap"),
            std::string::npos);
}

// A line of 2 * 10^6 listed values (15 MB) is read in seconds.
TEST(GridStreaming, ALineOfTwoMillionValues) {
  std::string line = "[obstacle]\nstiffness = ";
  for (int k = 0; k < 2'000'000; ++k) line += (k ? "," : "") + std::to_string(10'000 + k);
  const Grid g = parseGridText(line + "\n", "g.ini");
  ASSERT_EQ(g.size(), 2'000'000u);
  EXPECT_EQ(g.at(1'999'999).scenario.obstacle.stiffness, 2'009'999.0);
  // An empty value is named by its place, not by quoting 15 MB.
  const std::string e = errorOf([&] { parseGridText(line + ",\n", "g.ini"); });
  EXPECT_NE(e.find("empty value (value 2000001)"), std::string::npos) << e.substr(0, 200);
  EXPECT_LT(e.size(), 400u);
}

// invalid = skip: case k is the k-th valid case of the full product, found
// through the kept bits (more than one block of 512, and empty blocks).
TEST(GridStreaming, SkippedCasesRenumberTheOthers) {
  // r_relax = 2.5, 2.501, ..., 3.5 x r_abort = 0, 3: valid when r_abort = 0 or r_abort > r_relax.
  const Grid g = parseGridText("[grid]\ninvalid = skip\n[monitor]\nr_relax = 2.5:0.001:3.5\nr_abort = 0, 3\n", "g.ini");
  std::vector<std::pair<double, double>> expected;
  for (int k = 0; k <= 1000; ++k) {
    const double relax = 2.5 + 0.001 * k;
    expected.emplace_back(relax, 0.0);
    if (3.0 > relax + 1e-9) expected.emplace_back(relax, 3.0);
  }
  ASSERT_EQ(g.size(), expected.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    const GridCase c = g.at(k);
    ASSERT_NEAR(c.scenario.monitor.r_relax, expected[k].first, 1e-12) << k;
    ASSERT_EQ(c.scenario.monitor.r_abort, expected[k].second) << k;
    ASSERT_EQ(c.index, k);
  }
  // Only r_abort = 0 survives beyond r_relax = 3: long runs of dropped cases.
  // r_abort slowest: 0 keeps all 1001, 0.5 .. 2.5 none (5005 dropped in a row), 3 the 500 below 3.
  const Grid sparse =
      parseGridText("[grid]\ninvalid = skip\n[monitor]\nr_abort = 0:0.5:3\nr_relax = 2.5:0.001:3.5\n", "g.ini");
  ASSERT_EQ(sparse.size(), 1001u + 500u);
  EXPECT_EQ(sparse.at(1000).scenario.monitor.r_abort, 0.0);
  EXPECT_EQ(sparse.at(1001).scenario.monitor.r_abort, 3.0);
  EXPECT_EQ(sparse.at(1001).scenario.monitor.r_relax, 2.5);
  EXPECT_EQ(sparse.at(1500).scenario.monitor.r_relax, 2.999);
}

// The pre-pass of a batch (lwr-batch runs it before anything runs): the cases
// of one shard, one at a time; the first invalid one is named with its values.
TEST(GridStreaming, ThePrePassChecksTheCasesOfAShard) {
  const Grid g = parseGridText("[monitor]\nr_relax = 3\nr_abort = 5, 6, 7, 2\n", "g.ini");
  ASSERT_EQ(g.size(), 4u);
  g.checkCases(0, 2);  // cases 0 and 2
  const std::string e = errorOf([&] { g.checkCases(1, 2); });
  EXPECT_NE(e.find("g.ini: case-0003 (monitor.r_abort = 2): monitor.r_abort"), std::string::npos) << e;
  g.checkCases(0, 1, 3);  // the first three only
  // Case 3 built on its own is refused the same way (a worker never gets it: the pre-pass stops first).
  EXPECT_NE(errorOf([&] { g.at(3); }).find("case-0003"), std::string::npos);
}

}  // namespace
}  // namespace lwr
