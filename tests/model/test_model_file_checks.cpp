// The model file says one thing (docs/model.md, "The model file"): the URDF
// description and its link table agree with the DH ones the loader reads, the
// total mass with the masses, and the capsules with the kinematics; any
// disagreement is a ParameterError naming the link and the field.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "model/kinematics.h"
#include "model/lwr_parameters.h"
#include "model/model_file_checks.h"
#include "model/yaml_fields.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

std::string shippedText() { return test::shippedModelText(); }

// The shipped text with `from` replaced by `to` (exactly once).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = shippedText();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from << " is not unique";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string errorOf(const std::string& text) {
  try {
    parseLwrParameters(text, "edited.yaml");
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

Mat3 rotationAbout(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

// The transform the loader derives at q = 0 is the one between the two
// descriptions' link frames at every q: URDF forward kinematics (a chain of
// +z offsets and rotations about the URDF axes) against the DH kernel.
TEST(ModelFileChecks, UrdfToDhTransformIsConstantAlongMotions) {
  const std::string text = shippedText();
  const LwrParameters p = parseLwrParameters(text, "shipped");
  const YAML::Node root = YAML::Load(text);
  const UrdfFrames u = readUrdfEquivalent(yaml_fields::Reader("shipped"), root["kinematics"], p);
  ASSERT_TRUE(u.present);
  const Model model = buildModel(p);
  Data data;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vec7 q;
    for (int i = 0; i < kNumJoints; ++i) q[i] = angle(rng);
    forwardKinematics(model, data, q);
    Mat3 R = Mat3::Identity();
    Vec3 o = Vec3::Zero();
    for (int i = 0; i < kNumJoints; ++i) {
      const double offset = u.height[i] - (i ? u.height[i - 1] : 0.0);
      o += R * Vec3(0, 0, offset);
      R = R * rotationAbout(u.axis[i], q[i]);
      const Pose dh = linkPose(model, data, i);
      // A point fixed in URDF frame i, seen through both descriptions.
      const Vec3 x(0.03, -0.02, 0.05);
      const Vec3 via_urdf = o + R * x;
      const Vec3 via_dh = dh.p + dh.R * (u.rotation[i] * x + u.translation[i]);
      EXPECT_LT((via_urdf - via_dh).norm(), 1e-12) << "link " << i + 1 << " trial " << trial;
    }
  }
}

TEST(ModelFileChecks, UrdfLinkTableMustAgree) {
  // Link 3: the DH table says com y = 0.102788; the URDF copy z = 0.0972124.
  EXPECT_CONTAINS(errorOf(edited("com: [0.000225114, 0.00394413, 0.0972124]", "com: [0.000225114, 0.00394413, 0.0982124]")),
                  "edited.yaml: dynamics.recommended.links_urdf_frames[2] (link 3).com: ");
  EXPECT_CONTAINS(errorOf(edited("com: [0.000225114, 0.00394413, 0.0972124]", "com: [0.000225114, 0.00394413, 0.0982124]")),
                  "(0.000225114, 0.101788, 0.00394413) m in DH frame 3, 0.0010004 m from "
                  "dynamics.recommended.links[2] (link 3).com (the table read)");
  // Link 5's URDF ixz is the DH -ixy: flipping its sign breaks the rotation.
  EXPECT_CONTAINS(errorOf(edited("ixy: 4.13361e-05, ixz: -0.000114569", "ixy: 4.13361e-05, ixz: 0.000114569")),
                  "links_urdf_frames[4] (link 5).inertia_com: mapped into DH frame 5 differs from "
                  "dynamics.recommended.links[4] (link 5).inertia_com (the table read) by up to 0.000229138 kg*m^2");
  EXPECT_CONTAINS(errorOf(edited("- {link: 6, mass: 0.316226, com: [0.00262194, 0.0307884, -0.00279727], inertia_com: "
                                 "{ixx: 0.000165123, iyy: 0.00142869, izz: 0.00138982, ixy: 2.50719e-05, ixz: 9.34405e-06, "
                                 "iyz: -3.56699e-05}}\n      - {link: 7, mass: 0.445305, com: [-0.000670058, 0.00214295, -",
                                 "- {link: 6, mass: 0.316226, com: [0.00262194, 0.0307884, -0.00279727], inertia_com: "
                                 "{ixx: 0.000165123, iyy: 0.00142869, izz: 0.00138982, ixy: 2.50719e-05, ixz: 9.34405e-06, "
                                 "iyz: -3.56699e-05}}\n      - {link: 7, mass: 0.5, com: [-0.000670058, 0.00214295, -")),
                  "links_urdf_frames[6] (link 7).mass: is 0.5 kg but dynamics.recommended.links[6] (link 7).mass");
}

TEST(ModelFileChecks, TotalMassMustBeTheSum) {
  EXPECT_CONTAINS(errorOf(edited("total_mass_links_1_7: 14.9171", "total_mass_links_1_7: 15.9171")),
                  "dynamics.recommended.total_mass_links_1_7: is 15.9171 kg but the masses of "
                  "dynamics.recommended.links sum to 14.9171 kg");
}

TEST(ModelFileChecks, UrdfKinematicsMustBeTheDhOnes) {
  EXPECT_CONTAINS(errorOf(edited("joint_axes: [[0,0,1], [0,-1,0]", "joint_axes: [[0,0,1], [0,1,0]")),
                  "kinematics.urdf_equivalent.joint_axes[1] (link 2): (0, 1, 0) is not the axis of joint 2 in "
                  "kinematics.dh at q = 0, z1 = (0, -1, 0)");
  // The base offset moves every URDF frame; the heights list then disagrees first.
  EXPECT_CONTAINS(errorOf(edited("joint_origin_z_offsets: [0.11,", "joint_origin_z_offsets: [0.12,")),
                  "link_frame_heights_at_q0[0] (link 1): is 0.11 m; the sum of joint_origin_z_offsets gives 0.12 m");
}

// Changing a DH length without the capsules was silent; now the capsule that
// no longer follows the kinematics is named, with its distances.
TEST(ModelFileChecks, DhLengthChangedWithoutCapsulesIsRefused) {
  const std::string msg = errorOf(edited("d: 0.4, theta_offset", "d: 0.45, theta_offset"));
  EXPECT_CONTAINS(msg, "collision_geometry.shapes[3] (link 3).p0_dh: link 3 capsule: (0, 0.2, 0) m lies 0.05 m from "
                       "p0_urdf mapped into DH frame 3 by the kinematics, (0, 0.25, 0) m; allowed: <= 0.001 m");
}

TEST(ModelFileChecks, CapsuleOffItsLinkIsRefused) {
  // Without URDF ends, the DH ends alone are checked against the centreline.
  std::string text = edited("p0_urdf: [0.0, 0.0, 0.0], p1_urdf: [0.0, 0.0, 0.2], p0_dh: [0.0, 0.2, 0.0]",
                            "p0_dh: [0.005, 0.2, 0.0]");
  const std::string msg = errorOf(text);
  EXPECT_CONTAINS(msg, "collision_geometry.shapes[3] (link 3): link 3 capsule: its axis end p0 (0.005, 0.2, 0) m lies "
                       "0.005 m from link 3's centreline in DH frame 3 (");
  EXPECT_CONTAINS(msg, "allowed: <= 0.001 m");
  // Within the tolerance it loads.
  EXPECT_EQ(errorOf(edited("p0_urdf: [0.0, 0.0, 0.0], p1_urdf: [0.0, 0.0, 0.2], p0_dh: [0.0, 0.2, 0.0]",
                           "p0_dh: [0.0009, 0.2, 0.0]")),
            "");
  // The flange cylinder may reach past the flange along z7, not sideways.
  EXPECT_CONTAINS(errorOf(edited("p0_dh: [0.0, 0.0, 0.053], p1_dh: [0.0, 0.0, 0.103]",
                                 "p0_dh: [0.0, 0.0, 0.053], p1_dh: [0.0, 0.003, 0.103]")),
                  "(link 7).p1_dh: link 7 capsule: (0, 0.003, 0.103) m lies 0.003 m from p1_urdf");
}

// Capsules given only in URDF frames are derived: equal to the shipped DH ends.
TEST(ModelFileChecks, CapsulesDerivedWithoutDhEnds) {
  std::string text = shippedText();
  for (std::size_t at = text.find(", p0_dh: ["); at != std::string::npos; at = text.find(", p0_dh: [")) {
    const std::size_t end = text.find("]", text.find("p1_dh: [", at)) + 1;
    text.erase(at, end - at);
  }
  ASSERT_EQ(text.find("p1_dh: ["), std::string::npos);
  const LwrParameters derived = parseLwrParameters(text, "derived.yaml");
  const LwrParameters shipped = parseLwrParameters(shippedText(), "shipped");
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_LT((derived.capsules[i].p0_m - shipped.capsules[i].p0_m).norm(), 1e-12) << "link " << i + 1;
    EXPECT_LT((derived.capsules[i].p1_m - shipped.capsules[i].p1_m).norm(), 1e-12) << "link " << i + 1;
    EXPECT_EQ(derived.capsules[i].radius_m, shipped.capsules[i].radius_m);
  }
  // Derived after a consistent change of d3 (DH and URDF): the capsules move along.
  std::string longer = text;
  longer.replace(longer.find("d: 0.4, theta_offset"), 20, "d: 0.5, theta_offset");
  longer.replace(longer.find("0.2005, 0.20, 0.20,"), 19, "0.2005, 0.30, 0.20,");
  longer.replace(longer.find("0.3105, 0.5105, 0.7105, 0.9105, 1.1005, 1.1785"), 46,
                 "0.3105, 0.6105, 0.8105, 1.0105, 1.2005, 1.2785");
  const LwrParameters moved = parseLwrParameters(longer, "longer.yaml");
  EXPECT_LT((moved.capsules[2].p0_m - Vec3(0, 0.2, 0)).norm(), 1e-12);  // 0.2 m below the elbow, as before
  EXPECT_LT((moved.capsules[1].p1_m - Vec3(0, 0, 0.2)).norm(), 1e-12);
}

TEST(ModelFileChecks, LoadRecordsTextAndHash) {
  const LwrParameters p = loadLwrParameters(defaultModelFile());
  EXPECT_EQ(p.source_text, shippedText());
  EXPECT_EQ(p.source_sha256.size(), 64u);
  {
    const ModelFileSubstitution sub(defaultModelFile(), edited("total_mass_links_1_7: 14.9171", "total_mass_links_1_7: 14.91714"));
    const LwrParameters q = loadLwrParameters(defaultModelFile());
    EXPECT_NE(q.source_sha256, p.source_sha256);
    EXPECT_NE(q.source_text.find("14.91714"), std::string::npos);
  }
  EXPECT_EQ(loadLwrParameters(defaultModelFile()).source_sha256, p.source_sha256);  // the substitution ended
}

// A section of another YAML kind than the loader expects is bad input
// (ParameterError, exit 2), not a yaml-cpp exception (exit 1). Found by
// tests/experiments/test_fuzz_readers.cpp: `meta:` followed by a bare word.
TEST(ModelFileChecks, ASectionOfAnotherKindIsAParameterError) {
  // The shipped file cut after `meta:`'s first word: meta is a scalar.
  const std::string text = shippedText();
  const std::string cut = text.substr(0, text.find("meta:\n  robot") + 13) + "\n";
  EXPECT_CONTAINS(errorOf(cut), "edited.yaml: meta: expected a mapping");
}

}  // namespace
}  // namespace lwr
