#include "model/model_file_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace lwr {
namespace {

using yaml_fields::fmt;
using yaml_fields::Reader;

// World poses of DH frames 0..7 at q = 0 (frame 0 = base) and the flange.
struct DhFramesAtZero {
  std::array<Mat3, kNumJoints + 1> R;
  std::array<Vec3, kNumJoints + 1> o;
  Vec3 flange;
};

DhFramesAtZero dhFramesAtZero(const LwrParameters& p) {
  DhFramesAtZero f;
  f.R[0] = Mat3::Identity();
  f.o[0] = Vec3::Zero();
  for (int i = 0; i < kNumJoints; ++i) {
    const DhRow& row = p.dh[i];
    // A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = 0 + theta_offset.
    const Mat3 rz = Eigen::AngleAxisd(row.theta_offset_rad, Vec3::UnitZ()).toRotationMatrix();
    const Mat3 rx = Eigen::AngleAxisd(row.alpha_rad, Vec3::UnitX()).toRotationMatrix();
    f.o[i + 1] = f.o[i] + f.R[i] * (Vec3(0, 0, row.d_m) + rz * Vec3(row.a_m, 0, 0));
    f.R[i + 1] = f.R[i] * rz * rx;
  }
  f.flange = f.o[kNumJoints] + p.flange_offset_m * f.R[kNumJoints].col(2);
  return f;
}

// Distance from x to the segment a-b, or to the ray from a through b when `ray`.
double distanceToSegment(const Vec3& x, const Vec3& a, const Vec3& b, bool ray) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (x - a).norm();
  double s = (x - a).dot(ab) / len2;
  s = ray ? std::max(0.0, s) : std::clamp(s, 0.0, 1.0);
  return (x - (a + s * ab)).norm();
}

// Link L's centreline (L 1-based), in DH frame L: the points on the joint
// axes that are fixed in link L, joint centre to joint centre. With a = 0
// that is o_{L-1} -> o_L -> o_L + d_{L+1} z_L; the d of a joint lies on its
// axis, so it belongs to both links it joins. Link 7 goes on past the flange
// along z7 (the flange plate and any tool are link 7).
std::vector<Vec3> centreline(const DhFramesAtZero& f, const LwrParameters& p, int L) {
  const Mat3& R = f.R[L];
  const Vec3& o = f.o[L];
  const Vec3 after = L < kNumJoints ? Vec3(o + p.dh[L].d_m * R.col(2)) : f.flange;
  const std::vector<Vec3> world = {f.o[L - 1], f.o[L - 1] + p.dh[L - 1].d_m * f.R[L - 1].col(2), o, after};
  std::vector<Vec3> local;
  for (const Vec3& w : world) local.push_back(R.transpose() * (w - o));
  return local;
}

double distanceToCentreline(const Vec3& x, const std::vector<Vec3>& line, bool ends_in_ray) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < line.size(); ++k) d = std::min(d, distanceToSegment(x, line[k], line[k + 1], false));
  if (ends_in_ray) {
    const Vec3 dir = Vec3::UnitZ();  // z_L in frame L
    d = std::min(d, distanceToSegment(x, line.back(), line.back() + dir, true));
  }
  return d;
}

std::string linkName(int i) { return "link " + std::to_string(i + 1); }

// The end `which` ("p0"/"p1") of capsule i against its link's centreline.
void checkOnCentreline(const Reader& r, const DhFramesAtZero& f, const LwrParameters& p, int i,
                       const std::string& path, const char* which, const Vec3& end) {
  const std::vector<Vec3> line = centreline(f, p, i + 1);
  const double d = distanceToCentreline(end, line, i + 1 == kNumJoints);
  if (d <= kCapsuleToleranceM) return;
  std::string points, last;
  for (const Vec3& v : line)
    if (fmt(v) != last) points += (points.empty() ? "" : " - ") + (last = fmt(v));
  r.fail(path, linkName(i) + " capsule: its axis end " + which + " " + fmt(end) + " m lies " + fmt(d) + " m from " +
                   linkName(i) + "'s centreline in DH frame " + std::to_string(i + 1) + " (" + points +
                   " m, joint centre to joint centre of kinematics.dh" +
                   (i + 1 == kNumJoints ? ", then on along z7" : "") + "); allowed: <= " + fmt(kCapsuleToleranceM) +
                   " m. Move the capsule with the kinematics, or delete p0_dh/p1_dh to derive them from "
                   "p0_urdf/p1_urdf");
}

}  // namespace

UrdfFrames readUrdfEquivalent(const Reader& r, const YAML::Node& kin, const LwrParameters& p) {
  UrdfFrames u;
  if (!kin.IsMap() || !kin["urdf_equivalent"]) return u;
  u.present = true;
  const std::string path = "kinematics.urdf_equivalent";
  const YAML::Node node = kin["urdf_equivalent"];
  const Vec7 offsets = r.vec7(r.child(node, "joint_origin_z_offsets", path), path + ".joint_origin_z_offsets");
  const YAML::Node axes = r.sequence(r.child(node, "joint_axes", path), kNumJoints, path + ".joint_axes");
  double h = 0.0;
  for (int i = 0; i < kNumJoints; ++i) {
    h += offsets[i];  // pure +z translations between frames parallel to the base at q = 0
    u.height[i] = h;
    const std::string axis_path = Reader::linkIndex(path + ".joint_axes", i);
    u.axis[i] = r.vec3(axes[i], axis_path);
    if (std::abs(u.axis[i].norm() - 1.0) > 1e-9) r.fail(axis_path, "must be a unit vector, got " + fmt(u.axis[i]));
  }
  if (node["link_frame_heights_at_q0"]) {
    const std::string hp = path + ".link_frame_heights_at_q0";
    const Vec7 heights = r.vec7(node["link_frame_heights_at_q0"], hp);
    for (int i = 0; i < kNumJoints; ++i)
      if (std::abs(heights[i] - u.height[i]) > kAxisToleranceM)
        r.fail(Reader::linkIndex(hp, i), "is " + fmt(heights[i]) + " m; the sum of joint_origin_z_offsets gives " +
                                             fmt(u.height[i]) + " m");
  }
  // Both frames are fixed in link i, so the transform between them is
  // constant; at q = 0 the URDF frame is the base frame moved up by height[i].
  const DhFramesAtZero f = dhFramesAtZero(p);
  for (int i = 0; i < kNumJoints; ++i) {
    u.rotation[i] = f.R[i + 1].transpose();
    u.translation[i] = f.R[i + 1].transpose() * (Vec3(0, 0, u.height[i]) - f.o[i + 1]);
  }
  return u;
}

void checkUrdfKinematics(const Reader& r, const UrdfFrames& u, const LwrParameters& p) {
  if (!u.present) return;
  const DhFramesAtZero f = dhFramesAtZero(p);
  for (int i = 0; i < kNumJoints; ++i) {
    const Vec3 z = f.R[i].col(2);  // joint i+1 turns about z_i through o_i
    const std::string joint = "joint " + std::to_string(i + 1);
    if ((u.axis[i] - z).norm() > 1e-9)
      r.fail(Reader::linkIndex("kinematics.urdf_equivalent.joint_axes", i),
             fmt(u.axis[i]) + " is not the axis of " + joint + " in kinematics.dh at q = 0, z" + std::to_string(i) +
                 " = " + fmt(z) + ": the two descriptions must turn each link about the same axis, the same way");
    const Vec3 origin(0, 0, u.height[i]);
    const double d = (origin - f.o[i]).cross(z).norm();
    if (d > kAxisToleranceM)
      r.fail("kinematics.urdf_equivalent.joint_origin_z_offsets",
             joint + "'s URDF origin " + fmt(origin) + " m lies " + fmt(d) + " m from its axis in kinematics.dh (z" +
                 std::to_string(i) + " through " + fmt(f.o[i]) + " m) at q = 0; allowed: <= " + fmt(kAxisToleranceM) +
                 " m: the two descriptions disagree");
  }
}

LinkInertial readInertial(const Reader& r, const YAML::Node& l, int i, const std::string& path) {
  if (r.number(r.child(l, "link", path), path + ".link") != i + 1)
    r.fail(path + ".link", "entries must list links 1..7 in order");
  LinkInertial li;
  li.mass_kg = r.number(l, "mass", path);
  li.com_m = r.vec3(r.child(l, "com", path), path + ".com");
  const YAML::Node in = r.child(l, "inertia_com", path);
  const std::string ip = path + ".inertia_com";
  const double ixx = r.number(in, "ixx", ip), iyy = r.number(in, "iyy", ip), izz = r.number(in, "izz", ip);
  const double ixy = r.number(in, "ixy", ip), ixz = r.number(in, "ixz", ip), iyz = r.number(in, "iyz", ip);
  li.inertia_com_kg_m2 << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return li;
}

void checkUrdfLinkTable(const Reader& r, const YAML::Node& set, const std::string& set_path, const UrdfFrames& u,
                        const LwrParameters& p) {
  if (!set.IsMap() || !set["links_urdf_frames"]) return;
  const std::string table = set_path + ".links_urdf_frames";
  if (!u.present) r.fail(table, "needs kinematics.urdf_equivalent (its frames) to be checked against " + set_path + ".links");
  const YAML::Node links = r.sequence(set["links_urdf_frames"], kNumJoints, table);
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string path = Reader::linkIndex(table, i);
    const std::string read = Reader::linkIndex(set_path + ".links", i);
    const LinkInertial urdf = readInertial(r, links[i], i, path);
    const LinkInertial& dh = p.links[i];
    if (std::abs(urdf.mass_kg - dh.mass_kg) > kMassRelTolerance * std::abs(dh.mass_kg))
      r.fail(path + ".mass", "is " + fmt(urdf.mass_kg) + " kg but " + read + ".mass (the table read) is " +
                                 fmt(dh.mass_kg) + " kg; allowed difference: " + fmt(kMassRelTolerance) + " of it");
    const Vec3 com = u.rotation[i] * urdf.com_m + u.translation[i];
    const double dc = (com - dh.com_m).norm();
    if (dc > kComToleranceM)
      r.fail(path + ".com", fmt(urdf.com_m) + " m in URDF frame " + std::to_string(i + 1) + " is " + fmt(com) +
                                " m in DH frame " + std::to_string(i + 1) + ", " + fmt(dc) + " m from " + read +
                                ".com (the table read) " + fmt(dh.com_m) + " m; allowed: <= " + fmt(kComToleranceM) + " m");
    const Mat3 inertia = u.rotation[i] * urdf.inertia_com_kg_m2 * u.rotation[i].transpose();
    const double di = (inertia - dh.inertia_com_kg_m2).cwiseAbs().maxCoeff();
    const double scale = dh.inertia_com_kg_m2.cwiseAbs().maxCoeff();
    if (di > kInertiaRelTolerance * scale)
      r.fail(path + ".inertia_com", "mapped into DH frame " + std::to_string(i + 1) + " differs from " + read +
                                        ".inertia_com (the table read) by up to " + fmt(di) +
                                        " kg*m^2; allowed: <= " + fmt(kInertiaRelTolerance) + " of its largest entry (" +
                                        fmt(kInertiaRelTolerance * scale) + " kg*m^2)");
  }
}

void checkTotalMass(const Reader& r, const YAML::Node& set, const std::string& set_path, const LwrParameters& p) {
  if (!set.IsMap() || !set["total_mass_links_1_7"]) return;
  const std::string path = set_path + ".total_mass_links_1_7";
  const double total = r.number(set["total_mass_links_1_7"], path);
  double sum = 0.0;
  for (const LinkInertial& l : p.links) sum += l.mass_kg;
  if (std::abs(total - sum) > kMassRelTolerance * std::abs(sum))
    r.fail(path, "is " + fmt(total) + " kg but the masses of " + set_path + ".links sum to " + fmt(sum) +
                     " kg; allowed difference: " + fmt(kMassRelTolerance) + " of the sum");
}

namespace {

// Endpoints p0, p1 of one capsule in DH frame i: given (p0_dh, p1_dh) and
// checked against p0_urdf/p1_urdf when both are there, or derived from those.
void capsuleEnds(const Reader& r, const YAML::Node& s, const std::string& path, const UrdfFrames& u, int i,
                 CollisionCapsule& c) {
  const bool has_dh = s["p0_dh"] || s["p1_dh"];
  const bool has_urdf = (s["p0_urdf"] || s["p1_urdf"]) && u.present;
  std::array<Vec3, 2> derived;
  if (has_urdf) {
    const char* keys[2] = {"p0_urdf", "p1_urdf"};
    for (int k = 0; k < 2; ++k)
      derived[k] = u.rotation[i] * r.vec3(r.child(s, keys[k], path), path + "." + keys[k]) + u.translation[i];
  }
  if (!has_dh) {
    if (!has_urdf)
      r.fail(path, linkName(i) + " capsule: needs p0_dh and p1_dh (DH frame " + std::to_string(i + 1) +
                       "), or p0_urdf and p1_urdf with kinematics.urdf_equivalent");
    c.p0_m = derived[0];
    c.p1_m = derived[1];
    return;
  }
  c.p0_m = r.vec3(r.child(s, "p0_dh", path), path + ".p0_dh");
  c.p1_m = r.vec3(r.child(s, "p1_dh", path), path + ".p1_dh");
  if (!has_urdf) return;
  const Vec3 given[2] = {c.p0_m, c.p1_m};
  const char* names[2] = {"p0", "p1"};
  for (int k = 0; k < 2; ++k) {
    const double d = (given[k] - derived[k]).norm();
    if (d > kCapsuleToleranceM)
      r.fail(path + "." + names[k] + "_dh",
             linkName(i) + " capsule: " + fmt(given[k]) + " m lies " + fmt(d) + " m from " + names[k] +
                 "_urdf mapped into DH frame " + std::to_string(i + 1) + " by the kinematics, " + fmt(derived[k]) +
                 " m; allowed: <= " + fmt(kCapsuleToleranceM) +
                 " m. kinematics.dh, kinematics.urdf_equivalent and the capsules must describe one arm: after "
                 "changing one, move the capsule (" + names[k] + "_dh) and update the other");
  }
}

}  // namespace

void readCollisionGeometry(const Reader& r, const YAML::Node& root, const UrdfFrames& urdf, LwrParameters& p) {
  const YAML::Node cg = r.child(root, "collision_geometry", "");
  const YAML::Node shapes = r.child(cg, "shapes", "collision_geometry");
  if (!shapes.IsSequence()) r.fail("collision_geometry.shapes", "expected a list");
  const DhFramesAtZero frames = dhFramesAtZero(p);
  std::array<bool, kNumJoints> seen{};
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const std::string at = Reader::index("collision_geometry.shapes", static_cast<int>(k));
    const YAML::Node s = shapes[k];
    const double link = r.number(r.child(s, "link", at), at + ".link");
    if (link == 0) continue;
    if (link != std::floor(link) || link < 1 || link > kNumJoints) r.fail(at + ".link", "must be 0..7");
    const int i = static_cast<int>(link) - 1;
    const std::string path = at + " (" + linkName(i) + ")";
    if (seen[i]) r.fail(path + ".link", linkName(i) + " has a second shape");
    seen[i] = true;
    CollisionCapsule& c = p.capsules[i];
    const YAML::Node type = r.child(s, "type", path);
    c.source_type = type.IsScalar() ? type.Scalar() : "";
    if (c.source_type != "capsule" && c.source_type != "sphere" && c.source_type != "cylinder")
      r.fail(path + ".type", "must be capsule, sphere or cylinder");
    c.radius_m = r.number(s, "radius", path);
    if (!(c.radius_m > 0.0)) r.fail(path + ".radius", "must be > 0 m");
    capsuleEnds(r, s, path, urdf, i, c);
    checkOnCentreline(r, frames, p, i, path, "p0", c.p0_m);
    checkOnCentreline(r, frames, p, i, path, "p1", c.p1_m);
  }
  for (int i = 0; i < kNumJoints; ++i)
    if (!seen[i]) r.fail("collision_geometry.shapes", "no shape for " + linkName(i));
}

}  // namespace lwr
