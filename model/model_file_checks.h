#pragma once
// Private to the model file's loader (model/lwr_parameters.cpp): what ties
// the file's redundant descriptions together, so that the file says one
// thing (docs/model.md, "The model file"):
//   - kinematics.urdf_equivalent is read and checked against the DH table
//     (every joint axis at q = 0), and gives the constant transform from URDF
//     link frame i to DH frame i, derived from both descriptions at q = 0;
//   - dynamics.<set>.links_urdf_frames and total_mass_links_1_7, when
//     present, are checked against the DH table that is read;
//   - the collision capsules are checked against the link's centreline of
//     the DH table, and against p0_urdf/p1_urdf, or derived from those.
#include <array>
#include <string>

#include <yaml-cpp/yaml.h>

#include "model/lwr_parameters.h"
#include "model/yaml_fields.h"

namespace lwr {

struct UrdfFrames {
  bool present = false;                // kinematics.urdf_equivalent is in the file
  std::array<double, kNumJoints> height{};  // origin of URDF link frame i on the base z axis at q = 0
  std::array<Vec3, kNumJoints> axis{};      // joint i's axis in URDF frame i (parallel to the base at q = 0)
  // p_dh = rotation[i] * p_urdf + translation[i]: URDF link frame i+1 into DH frame i+1.
  std::array<Mat3, kNumJoints> rotation{};
  std::array<Vec3, kNumJoints> translation{};
};

// The transforms from the DH table (already in p) and the URDF description;
// present = false when the file has no kinematics.urdf_equivalent.
UrdfFrames readUrdfEquivalent(const yaml_fields::Reader& r, const YAML::Node& kinematics, const LwrParameters& p);

// Each URDF joint axis must be the DH one at q = 0 (same direction, same line).
void checkUrdfKinematics(const yaml_fields::Reader& r, const UrdfFrames& urdf, const LwrParameters& p);

// One entry {link, mass, com, inertia_com} of a link table; `i` 0-based.
LinkInertial readInertial(const yaml_fields::Reader& r, const YAML::Node& entry, int i, const std::string& path);

// `set.links_urdf_frames` (if present) mapped into the DH frames against p.links.
void checkUrdfLinkTable(const yaml_fields::Reader& r, const YAML::Node& set, const std::string& set_path,
                        const UrdfFrames& urdf, const LwrParameters& p);

// `set.total_mass_links_1_7` (if present) against the sum of p.links' masses.
void checkTotalMass(const yaml_fields::Reader& r, const YAML::Node& set, const std::string& set_path,
                    const LwrParameters& p);

// collision_geometry: one capsule per link 1..7 (link 0, the base, is not a
// contact body), checked or derived as above.
void readCollisionGeometry(const yaml_fields::Reader& r, const YAML::Node& root, const UrdfFrames& urdf,
                           LwrParameters& p);

}  // namespace lwr
