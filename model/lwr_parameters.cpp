#include "model/lwr_parameters.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <sstream>

namespace lwr {
namespace {

// Reads fields with messages that name the YAML path of the offending value.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ParameterError(source_ + ": " + path + ": " + what);
  }

  YAML::Node child(const YAML::Node& node, const std::string& key, const std::string& path) const {
    if (!node.IsMap()) fail(path, "expected a mapping");
    YAML::Node c = node[key];
    if (!c) fail(join(path, key), "missing");
    return c;
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(path, "expected a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(path, "must be finite, got '" + node.Scalar() + "'");
    return v;
  }

  double number(const YAML::Node& node, const std::string& key, const std::string& path) const {
    return number(child(node, key, path), join(path, key));
  }

  YAML::Node sequence(const YAML::Node& node, std::size_t count, const std::string& path) const {
    if (!node.IsSequence()) fail(path, "expected a list of " + std::to_string(count) + " entries");
    if (node.size() != count)
      fail(path, "expected " + std::to_string(count) + " entries, got " + std::to_string(node.size()));
    return node;
  }

  Vec3 vec3(const YAML::Node& node, const std::string& path) const {
    sequence(node, 3, path);
    return Vec3(number(node[0], path + "[0]"), number(node[1], path + "[1]"), number(node[2], path + "[2]"));
  }

  Vec7 vec7(const YAML::Node& node, const std::string& path) const {
    sequence(node, kNumJoints, path);
    Vec7 v;
    for (int i = 0; i < kNumJoints; ++i) v[i] = number(node[i], index(path, i));
    return v;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, int i) { return path + "[" + std::to_string(i) + "]"; }
  // Path of a per-link list entry, with the 1-based link number for humans.
  static std::string linkIndex(const std::string& path, int i) {
    return index(path, i) + " (link " + std::to_string(i + 1) + ")";
  }

 private:
  std::string source_;
};

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// Principal moments of a rotational inertia, ascending.
Vec3 principalMoments(const Mat3& inertia) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia, Eigen::EigenvaluesOnly);
  return eig.eigenvalues();
}

void checkInertial(const Reader& r, const LinkInertial& link, const std::string& path) {
  if (!(link.mass_kg > 0.0)) r.fail(path + ".mass", "is " + fmt(link.mass_kg) + " kg; must be > 0");
  const Vec3 p = principalMoments(link.inertia_com_kg_m2);
  const std::string moments = "principal moments (" + fmt(p[0]) + ", " + fmt(p[1]) + ", " + fmt(p[2]) + ") kg*m^2";
  if (!(p[0] > 0.0)) r.fail(path + ".inertia_com", moments + " are not all > 0 (inertia not positive definite)");
  // With p sorted ascending, the only triangle inequality that can fail is p0 + p1 >= p2.
  const double tol = 1e-12 * p[2];
  if (p[0] + p[1] < p[2] - tol)
    r.fail(path + ".inertia_com", moments + " violate the triangle inequality I1 + I2 >= I3");
}

}  // namespace

std::string defaultModelFile() { return LWR_DEFAULT_MODEL_FILE; }

namespace {

// kinematics: the standard DH table, the flange offset and the joint limits.
void readKinematics(const Reader& r, const YAML::Node& root, LwrParameters& p) {
  const YAML::Node kin = r.child(root, "kinematics", "");
  const YAML::Node conv = r.child(kin, "convention", "kinematics");
  if (!conv.IsScalar() || conv.Scalar() != "standard_DH")
    r.fail("kinematics.convention", "must be 'standard_DH'");
  const YAML::Node dh = r.sequence(r.child(kin, "dh", "kinematics"), kNumJoints, "kinematics.dh");
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string path = Reader::linkIndex("kinematics.dh", i);
    const YAML::Node row = dh[i];
    const YAML::Node joint = r.child(row, "joint", path);
    if (r.number(joint, path + ".joint") != i + 1)
      r.fail(path + ".joint", "rows must list joints 1..7 in order");
    p.dh[i].a_m = r.number(row, "a", path);
    p.dh[i].alpha_rad = r.number(row, "alpha", path);
    p.dh[i].d_m = r.number(row, "d", path);
    p.dh[i].theta_offset_rad = row["theta_offset"] ? r.number(row["theta_offset"], path + ".theta_offset") : 0.0;
  }
  p.flange_offset_m = r.number(kin, "flange_d_along_z7", "kinematics");
  if (p.flange_offset_m < 0.0) r.fail("kinematics.flange_d_along_z7", "must be >= 0 m");

  const YAML::Node lim = r.child(kin, "limits", "kinematics");
  const YAML::Node pos = r.sequence(r.child(lim, "position_rad", "kinematics.limits"), kNumJoints,
                                    "kinematics.limits.position_rad");
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string path = Reader::linkIndex("kinematics.limits.position_rad", i);
    r.sequence(pos[i], 2, path);
    p.q_min_rad[i] = r.number(pos[i][0], path + "[0]");
    p.q_max_rad[i] = r.number(pos[i][1], path + "[1]");
    if (!(p.q_min_rad[i] < p.q_max_rad[i])) r.fail(path, "lower limit must be below the upper limit");
  }
  p.qd_max_rad_per_s = r.vec7(r.child(lim, "velocity_rad_s", "kinematics.limits"), "kinematics.limits.velocity_rad_s");
  p.tau_max_Nm = r.vec7(r.child(lim, "torque_Nm_paper", "kinematics.limits"), "kinematics.limits.torque_Nm_paper");
  for (int i = 0; i < kNumJoints; ++i) {
    if (!(p.qd_max_rad_per_s[i] > 0.0))
      r.fail(Reader::linkIndex("kinematics.limits.velocity_rad_s", i), "must be > 0 rad/s");
    if (!(p.tau_max_Nm[i] > 0.0)) r.fail(Reader::linkIndex("kinematics.limits.torque_Nm_paper", i), "must be > 0 N*m");
  }
}

// dynamics.<set>.links: mass, centre of mass and inertia of links 1..7.
void readLinkDynamics(const Reader& r, const YAML::Node& root, const LoadOptions& options, LwrParameters& p) {
  const YAML::Node dyn = r.child(root, "dynamics", "");
  const std::string set_path = "dynamics." + options.dynamics_set;
  const YAML::Node set = r.child(dyn, options.dynamics_set, "dynamics");
  const std::string links_path = set_path + ".links";
  const YAML::Node links = r.sequence(r.child(set, "links", set_path), kNumJoints, links_path);
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string path = Reader::linkIndex(links_path, i);
    const YAML::Node l = links[i];
    if (r.number(r.child(l, "link", path), path + ".link") != i + 1)
      r.fail(path + ".link", "entries must list links 1..7 in order");
    LinkInertial& li = p.links[i];
    li.mass_kg = r.number(l, "mass", path);
    li.com_m = r.vec3(r.child(l, "com", path), path + ".com");
    const YAML::Node in = r.child(l, "inertia_com", path);
    const std::string ip = path + ".inertia_com";
    const double ixx = r.number(in, "ixx", ip), iyy = r.number(in, "iyy", ip), izz = r.number(in, "izz", ip);
    const double ixy = r.number(in, "ixy", ip), ixz = r.number(in, "ixz", ip), iyz = r.number(in, "iyz", ip);
    li.inertia_com_kg_m2 << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    if (!options.allow_physically_inconsistent) checkInertial(r, li, path);
  }
}

// drives: reflected rotor inertias (link side), added to diag(M).
void readDrives(const Reader& r, const YAML::Node& root, LwrParameters& p) {
  const YAML::Node drives = r.child(root, "drives", "");
  p.rotor_inertia_kg_m2 = r.vec7(r.child(drives, "reflected_rotor_inertia", "drives"), "drives.reflected_rotor_inertia");
  for (int i = 0; i < kNumJoints; ++i)
    if (!(p.rotor_inertia_kg_m2[i] >= 0.0))
      r.fail(Reader::linkIndex("drives.reflected_rotor_inertia", i), "must be >= 0 kg*m^2");
}

// collision_geometry: one capsule per link 1..7 (entry link 0, the base, is
// not a contact body).
void readCollisionGeometry(const Reader& r, const YAML::Node& root, LwrParameters& p) {
  const YAML::Node cg = r.child(root, "collision_geometry", "");
  const YAML::Node shapes = r.child(cg, "shapes", "collision_geometry");
  if (!shapes.IsSequence()) r.fail("collision_geometry.shapes", "expected a list");
  std::array<bool, kNumJoints> seen{};
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const std::string path = Reader::index("collision_geometry.shapes", static_cast<int>(k));
    const YAML::Node s = shapes[k];
    const double link = r.number(r.child(s, "link", path), path + ".link");
    if (link == 0) continue;
    if (link != std::floor(link) || link < 1 || link > kNumJoints) r.fail(path + ".link", "must be 0..7");
    const int i = static_cast<int>(link) - 1;
    if (seen[i]) r.fail(path + ".link", "link " + std::to_string(i + 1) + " has a second shape");
    seen[i] = true;
    CollisionCapsule& c = p.capsules[i];
    const YAML::Node type = r.child(s, "type", path);
    c.source_type = type.IsScalar() ? type.Scalar() : "";
    if (c.source_type != "capsule" && c.source_type != "sphere" && c.source_type != "cylinder")
      r.fail(path + ".type", "must be capsule, sphere or cylinder");
    c.radius_m = r.number(s, "radius", path);
    if (!(c.radius_m > 0.0)) r.fail(path + ".radius", "must be > 0 m");
    c.p0_m = r.vec3(r.child(s, "p0_dh", path), path + ".p0_dh");
    c.p1_m = r.vec3(r.child(s, "p1_dh", path), path + ".p1_dh");
  }
  for (int i = 0; i < kNumJoints; ++i)
    if (!seen[i]) r.fail("collision_geometry.shapes", "no shape for link " + std::to_string(i + 1));
}

}  // namespace

LwrParameters parseLwrParameters(const std::string& yaml_text, const std::string& source_name,
                                 const LoadOptions& options) {
  const Reader r(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ParameterError(source_name + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) r.fail("(top level)", "expected a mapping with meta, kinematics, dynamics, drives, collision_geometry");

  LwrParameters p;
  p.source_file = source_name;
  p.dynamics_set = options.dynamics_set;

  const YAML::Node meta = r.child(root, "meta", "");
  if (meta["robot"] && meta["robot"].IsScalar()) p.robot = meta["robot"].Scalar();
  p.gravity_m_per_s2 = r.vec3(r.child(meta, "gravity", "meta"), "meta.gravity");

  readKinematics(r, root, p);
  readLinkDynamics(r, root, options, p);
  readDrives(r, root, p);
  readCollisionGeometry(r, root, p);
  return p;
}

LwrParameters loadLwrParameters(const std::string& path, const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) throw ParameterError(path + ": cannot open the model file");
  std::stringstream text;
  text << in.rdbuf();
  return parseLwrParameters(text.str(), path, options);
}

bool isPhysicallyConsistent(const LwrParameters& params) {
  for (const LinkInertial& l : params.links) {
    if (!(l.mass_kg > 0.0)) return false;
    const Vec3 m = principalMoments(l.inertia_com_kg_m2);
    if (!(m[0] > 0.0) || m[0] + m[1] < m[2] * (1.0 - 1e-12)) return false;
  }
  return true;
}

}  // namespace lwr
