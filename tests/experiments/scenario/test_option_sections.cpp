// The generated section structs (cmake/gen_options.py), the option table of
// docs/options.md and --help agree: every row reaches exactly one field
// through Scenario::visit, of the row's type; every field has a row; each
// field sits in the section its name says; the struct defaults are the
// table's defaults parsed; --help lists every row with its default; every row has a role.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <type_traits>

#include "experiments/scenario/options.h"

namespace lwr {
namespace {

struct FieldSeen {
  OptionType type;
  int count;
  int times = 0;
};

template <class T>
void describe(const T&, OptionType& type, int& count) {
  count = 0;
  if constexpr (std::is_same_v<T, double>) type = OptionType::Double;
  else if constexpr (std::is_same_v<T, int>) type = OptionType::Int;
  else if constexpr (std::is_same_v<T, bool>) type = OptionType::Bool;
  else if constexpr (std::is_same_v<T, std::string>) type = OptionType::String;
  else {
    type = OptionType::DoubleVector;
    count = static_cast<int>(T::RowsAtCompileTime);
  }
}

std::map<std::string, FieldSeen> visitedFields(const Scenario& s) {
  std::map<std::string, FieldSeen> seen;
  s.visit([&](const char* name, const auto& field) {
    FieldSeen& f = seen[name];
    describe(field, f.type, f.count);
    ++f.times;
  });
  return seen;
}

TEST(OptionSections, EveryRowReachesExactlyOneFieldOfItsType) {
  const std::map<std::string, FieldSeen> seen = visitedFields(Scenario{});
  for (const OptionSpec& spec : optionTable()) {
    auto it = seen.find(spec.name);
    if (it == seen.end()) {
      ADD_FAILURE() << spec.name << ": row of docs/options.md that no field of Scenario::visit answers";
      continue;
    }
    EXPECT_EQ(it->second.times, 1) << spec.name << " is visited more than once";
    EXPECT_EQ(it->second.type, spec.type) << spec.name << ": the field's type differs from the row's";
    EXPECT_EQ(it->second.count, spec.count) << spec.name << ": the field's size differs from the row's";
  }
  for (const auto& [name, field] : seen)
    EXPECT_NE(findOption(name), nullptr) << name << ": field without a row in docs/options.md";
  EXPECT_EQ(seen.size(), optionTable().size());
}

// Each section's visit yields only its own options (`obstacle.*` from
// ObstacleConfig), and `strategy`, `integrator` from their sections' `kind`.
TEST(OptionSections, EachSectionVisitsItsOwnOptions) {
  const Scenario s;
  auto expectPrefix = [](const auto& section, const std::string& prefix) {
    int n = 0;
    section.visit([&](const char* name, const auto&) {
      const std::string option = name;
      EXPECT_TRUE(option == prefix || option.rfind(prefix + ".", 0) == 0) << option << " in section " << prefix;
      ++n;
    });
    EXPECT_GT(n, 0) << prefix;
  };
  expectPrefix(s.model, "model");
  expectPrefix(s.plant, "plant");
  expectPrefix(s.trajectory, "trajectory");
  expectPrefix(s.obstacle, "obstacle");
  expectPrefix(s.waypoint, "waypoint");
  expectPrefix(s.control, "control");
  expectPrefix(s.strategy, "strategy");
  expectPrefix(s.observer, "observer");
  expectPrefix(s.monitor, "monitor");
  expectPrefix(s.disturbance, "disturbance");
  expectPrefix(s.friction, "friction");
  expectPrefix(s.sensors, "sensors");
  expectPrefix(s.integrator, "integrator");
  expectPrefix(s.checks, "checks");
  EXPECT_EQ(s.strategy.kind, "nullspace");
  EXPECT_EQ(s.integrator.kind, "rk-merson");
}

// Field names are the option names after the dot (docs/options.md, "Sections").
TEST(OptionSections, FieldsAreNamedLikeTheirOptions) {
  Scenario s;
  setOption(s, "obstacle.stiffness", "2e4");
  setOption(s, "trajectory.duration", "1.5");
  setOption(s, "monitor.r_low", "3");
  setOption(s, "strategy", "stop");
  setOption(s, "integrator", "cvode");
  setOption(s, "sensors.seed", "7");
  EXPECT_EQ(s.obstacle.stiffness, 2e4);
  EXPECT_EQ(s.trajectory.duration, 1.5);
  EXPECT_EQ(s.monitor.r_low, Vec7::Constant(3.0));
  EXPECT_EQ(s.strategy.kind, "stop");
  EXPECT_EQ(s.integrator.kind, "cvode");
  EXPECT_EQ(s.sensors.seed, 7);
  EXPECT_EQ(s.totalDuration(), s.trajectory.rest_before + 1.5 + s.trajectory.rest_after);
}

// A default-constructed Scenario's attributes are the table's defaults parsed.
TEST(OptionSections, StructDefaultsAreTheTablesDefaults) {
  const auto attributes = scenarioAttributes(Scenario{});
  ASSERT_EQ(attributes.size(), optionTable().size());
  for (std::size_t i = 0; i < attributes.size(); ++i) {
    const OptionSpec& spec = optionTable()[i];
    EXPECT_EQ(attributes[i].first, spec.name);
    EXPECT_TRUE(attributes[i].second == parseOptionValue(spec, spec.default_text, spec.name))
        << spec.name << ": the generated default differs from `" << spec.default_text << "` in docs/options.md";
  }
}

TEST(OptionSections, HelpListsEveryRowWithItsDefault) {
  const boost::program_options::options_description desc = scenarioOptions();
  ASSERT_EQ(desc.options().size(), optionTable().size());
  std::ostringstream help;
  help << desc;
  for (const OptionSpec& spec : optionTable()) {
    EXPECT_NE(help.str().find(std::string("--") + spec.name + " "), std::string::npos) << spec.name;
    const auto* option = desc.find_nothrow(spec.name, false);
    ASSERT_NE(option, nullptr) << spec.name;
    const std::string def = *spec.default_text ? spec.default_text : "\"\"";
    EXPECT_NE(option->description().find("default " + def + ";"), std::string::npos) << spec.name << " default " << def;
  }
}

// The role column (docs/options.md, "Columns") reaches every row, one of the four roles, and the
// sections the page assigns wholesale carry theirs (lwr-batch's varied_roles come from here).
TEST(OptionSections, EveryRowHasARole) {
  const std::map<std::string, std::string> section_role = {
      {"control", "controller"}, {"observer", "controller"}, {"monitor", "controller"},
      {"obstacle", "environment"}, {"disturbance", "environment"}, {"friction", "environment"},
      {"trajectory", "environment"}, {"waypoint", "environment"}, {"integrator", "numerics"}, {"checks", "report"}};
  for (const OptionSpec& spec : optionTable()) {
    ASSERT_NE(spec.role, nullptr) << spec.name;
    const std::string role = spec.role;
    EXPECT_TRUE(role == "controller" || role == "environment" || role == "numerics" || role == "report")
        << spec.name << ": role '" << role << "'";
    const std::string name = spec.name;
    const auto it = section_role.find(name.substr(0, name.find('.')));
    if (it != section_role.end()) {
      EXPECT_EQ(role, it->second) << name;
    }
  }
  EXPECT_STREQ(findOption("strategy")->role, "controller");
  EXPECT_STREQ(findOption("model.controller_mass_scale")->role, "environment");  // a model error, not a choice
  EXPECT_STREQ(findOption("name")->role, "report");
}

}  // namespace
}  // namespace lwr
