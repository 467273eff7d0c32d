// The loader reads the shipped file and rejects each kind of malformed or
// physically impossible file with its own message naming the field.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "model/lwr_parameters.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

std::string shippedText() { return test::shippedModelText(); }

// Loads the shipped file, applies `edit`, and returns the loader's message
// (empty if it accepted the file).
std::string errorAfter(const std::function<void(YAML::Node&)>& edit, const LoadOptions& options = {}) {
  YAML::Node root = YAML::Load(shippedText());
  edit(root);
  YAML::Emitter out;
  out << root;
  try {
    parseLwrParameters(out.c_str(), "edited.yaml", options);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(LwrParameters, ShippedFileLoads) {
  const LwrParameters p = loadLwrParameters(defaultModelFile());
  EXPECT_EQ(p.dynamics_set, "recommended");
  EXPECT_NEAR(p.links[0].mass_kg, 2.60369, 1e-12);
  EXPECT_NEAR(p.links[6].inertia_com_kg_m2(1, 2), 6.54209e-05, 1e-15);
  EXPECT_EQ(p.links[6].inertia_com_kg_m2(1, 2), p.links[6].inertia_com_kg_m2(2, 1));
  EXPECT_DOUBLE_EQ(p.tau_max_Nm[0], 200.0);
  EXPECT_DOUBLE_EQ(p.tau_max_Nm[6], 40.0);
  EXPECT_DOUBLE_EQ(p.rotor_inertia_kg_m2[0], 0.1);
  EXPECT_DOUBLE_EQ(p.flange_offset_m, 0.078);
  EXPECT_DOUBLE_EQ(p.capsules[5].radius_m, 0.08);
  EXPECT_EQ(p.capsules[5].p0_m, p.capsules[5].p1_m);  // link-6 sphere = zero-length capsule
  EXPECT_TRUE(isPhysicallyConsistent(p));
}

TEST(LwrParameters, MissingFile) {
  try {
    loadLwrParameters("/nonexistent/lwr.yaml");
    FAIL() << "accepted a missing file";
  } catch (const ParameterError& e) {
    EXPECT_CONTAINS(e.what(), "/nonexistent/lwr.yaml: cannot open");
  }
}

TEST(LwrParameters, NotYaml) {
  try {
    parseLwrParameters("links: [1, 2", "broken.yaml");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_CONTAINS(e.what(), "broken.yaml: not valid YAML");
  }
}

TEST(LwrParameters, NegativeMass) {
  const std::string msg = errorAfter([](YAML::Node& r) { r["dynamics"]["recommended"]["links"][3]["mass"] = -1.0; });
  EXPECT_CONTAINS(msg, "dynamics.recommended.links[3] (link 4).mass");
  EXPECT_CONTAINS(msg, "is -1 kg; allowed: > 0 and <= 10000 kg");
}

// The controller's sets may skip the inertia checks, never the masses and bounds.
TEST(LwrParameters, MassBoundsHoldForEveryModel) {
  LoadOptions controller;
  controller.allow_physically_inconsistent = true;
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["dynamics"]["recommended"]["links"][0]["mass"] = 0.0; }, controller),
                  "links[0] (link 1).mass: is 0 kg; allowed: > 0 and <= 10000 kg");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["dynamics"]["recommended"]["links"][2]["mass"] = 1e300; }),
                  "links[2] (link 3).mass: is 1e+300 kg; allowed: > 0 and <= 10000 kg");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) {
                    r["dynamics"]["recommended"]["links"][4]["inertia_com"]["iyz"] = -2e4;
                  }, controller),
                  "links[4] (link 5).inertia_com: has an entry of magnitude 20000 kg*m^2; allowed: <= 10000 kg*m^2");
  controller.dynamics_set = "gaz2016_verbatim";  // not positive definite, within the bounds
  EXPECT_FALSE(isPhysicallyConsistent(loadLwrParameters(defaultModelFile(), controller)));
}

// yaml-cpp keeps both pairs of a repeated key and finds the first.
TEST(LwrParameters, DuplicatedKey) {
  std::string text = shippedText();
  const std::string units = "  units: SI\n";
  const std::size_t at = text.find(units);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + units.size(), "  units: SI\n");
  try {
    parseLwrParameters(text, "twice.yaml");
    FAIL() << "a repeated key was accepted";
  } catch (const ParameterError& e) {
    EXPECT_CONTAINS(e.what(), "twice.yaml: meta.units: is given twice (lines 16 and 17)");
  }
  text = shippedText();
  const std::string mass = "{link: 3, mass: 3.68265";
  ASSERT_NE(text.find(mass), std::string::npos);
  text.replace(text.find(mass), mass.size(), "{link: 3, mass: 1, mass: 3.68265");  // inside a flow mapping
  try {
    parseLwrParameters(text, "twice.yaml");
    FAIL() << "a repeated key in a flow mapping was accepted";
  } catch (const ParameterError& e) {
    EXPECT_CONTAINS(e.what(), "dynamics.recommended.links[2].mass: is given twice");
  }
}

TEST(LwrParameters, TriangleInequality) {
  const std::string msg = errorAfter([](YAML::Node& r) {
    YAML::Node in = r["dynamics"]["recommended"]["links"][1]["inertia_com"];
    in["ixx"] = 0.001;
    in["iyy"] = 0.001;
    in["izz"] = 0.01;
    in["ixy"] = 0.0;
    in["ixz"] = 0.0;
    in["iyz"] = 0.0;
  });
  EXPECT_CONTAINS(msg, "links[1] (link 2).inertia_com");
  EXPECT_CONTAINS(msg, "triangle inequality");
}

TEST(LwrParameters, NotPositiveDefinite) {
  const std::string msg = errorAfter([](YAML::Node& r) {
    r["dynamics"]["recommended"]["links"][6]["inertia_com"]["ixx"] = -0.01;
  });
  EXPECT_CONTAINS(msg, "links[6] (link 7).inertia_com");
  EXPECT_CONTAINS(msg, "not positive definite");
}

TEST(LwrParameters, WrongCounts) {
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) {
                    YAML::Node six;
                    for (int i = 0; i < 6; ++i) six.push_back(r["kinematics"]["dh"][i]);
                    r["kinematics"]["dh"] = six;
                  }),
                  "kinematics.dh: expected 7 entries, got 6");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["drives"]["reflected_rotor_inertia"].push_back(0.1); }),
                  "drives.reflected_rotor_inertia: expected 7 entries, got 8");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["meta"]["gravity"] = YAML::Load("[0, -9.8]"); }),
                  "meta.gravity: expected 3 entries, got 2");
}

TEST(LwrParameters, MissingAndNonNumericFields) {
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["dynamics"]["recommended"]["links"][2].remove("com"); }),
                  "dynamics.recommended.links[2] (link 3).com: missing");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["kinematics"]["dh"][4]["d"] = "long"; }),
                  "kinematics.dh[4] (link 5).d: expected a number, got 'long'");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["kinematics"]["dh"][4]["d"] = ".nan"; }),
                  "kinematics.dh[4] (link 5).d: must be finite");
}

TEST(LwrParameters, ImpossibleLimitsAndShapes) {
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["kinematics"]["limits"]["torque_Nm_paper"][5] = 0.0; }),
                  "torque_Nm_paper[5] (link 6): must be > 0 N*m");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["kinematics"]["limits"]["position_rad"][1] = YAML::Load("[1, -1]"); }),
                  "position_rad[1] (link 2): lower limit must be below the upper limit");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["drives"]["reflected_rotor_inertia"][0] = -0.1; }),
                  "drives.reflected_rotor_inertia[0] (link 1): must be >= 0");
  EXPECT_CONTAINS(errorAfter([](YAML::Node& r) { r["collision_geometry"]["shapes"][4]["radius"] = -0.07; }),
                  "collision_geometry.shapes[4] (link 4).radius: must be > 0 m");
}

TEST(LwrParameters, InconsistentSetOnlyWithFlag) {
  LoadOptions gaz;
  gaz.dynamics_set = "gaz2016_verbatim";
  const std::string msg = errorAfter([](YAML::Node&) {}, gaz);
  EXPECT_CONTAINS(msg, "dynamics.gaz2016_verbatim.links[0] (link 1).inertia_com");
  gaz.allow_physically_inconsistent = true;
  EXPECT_EQ(errorAfter([](YAML::Node&) {}, gaz), "");
  const LwrParameters p = parseLwrParameters(shippedText(), "shipped", gaz);
  EXPECT_FALSE(isPhysicallyConsistent(p));
  EXPECT_NEAR(p.links[0].mass_kg, 4.19482, 1e-12);
}

TEST(LwrParameters, UnknownSet) {
  LoadOptions o;
  o.dynamics_set = "cad";
  EXPECT_CONTAINS(errorAfter([](YAML::Node&) {}, o), "dynamics.cad: missing");
}

}  // namespace
}  // namespace lwr
