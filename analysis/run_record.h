#pragma once
// The per-tick record of a run, described once. Row k of every field is
// controller tick k: the true plant state at t_k, and the torque computed at
// t_k and held over [t_k, t_{k+1}) (docs/schema.md, "Conventions").
//
// LWR_RUN_RECORD_FIELDS is the one list of the recorded fields. From it come
// the per-tick vectors of RunResult (analysis/run_result.h, one
// std::vector<type> per field, named as the field), the row the recorder
// fills at each tick (experiments/sim/recorder.cpp, the one place that
// computes the values), the datasets of the HDF5 writer (name, shape, dtype,
// `unit`, `description`, in this order) and the fields the reader and
// tests/apps/test_schema_doc.py know. To record a new field: add a line here,
// compute it in experiments/sim/recorder.cpp, add its row to the per-tick
// table of docs/schema.md (the schema test checks that table against this list
// and against real files).
//
// Columns of X(name, type, unit, description, presence, value_names):
//   type         one row: double or int (scalar), Vec3, Vec6, Vec7, LinkVec3
//                (a Vec3 per link 1..7), LinkPose (a Vec7 per link 1..7),
//                ObstacleVec3 (a Vec3 per obstacle 1..4), ObstacleInt (an int per
//                obstacle); the file stores float64, int int32
//   unit         the dataset's `unit` attribute ("1": dimensionless or an index)
//   description  the dataset's `description` attribute
//   presence     Always, or WithSensors: only when a sensor model is on
//                (empty vectors and no dataset with ideal sensors)
//   value_names  for an int field whose values name something: the dataset's
//                `names` attribute (names[v] = name of value v); else kNoValueNames
// One X(...) per line or per backslash-continued group, strings unsplit: the
// schema test reads this list.
#include <array>
#include <cstddef>

#include "model/mode.h"
#include "model/types.h"

namespace lwr {

using LinkVec3 = std::array<Vec3, kNumJoints>;  // [link 1..7][x, y, z]
using LinkPose = std::array<Vec7, kNumJoints>;  // [link 1..7][x, y, z, qw, qx, qy, qz]
using ObstacleVec3 = std::array<Vec3, kMaxObstacles>;  // [obstacle 1..4][x, y, z]
using ObstacleInt = std::array<int, kMaxObstacles>;    // [obstacle 1..4]
inline constexpr std::array<const char*, 0> kNoValueNames{};
// strategies/contact_classifier.h ContactClass: names[v] of value v.
inline constexpr std::array<const char*, 3> kContactClassNames = {"none", "accidental", "intentional"};

// clang-format off
#define LWR_RUN_RECORD_FIELDS(X) \
  X(t, double, "s", "time of controller tick k", Always, kNoValueNames) \
  X(q, Vec7, "rad", "joint positions, true plant state at t_k", Always, kNoValueNames) \
  X(qd, Vec7, "rad/s", "joint velocities, true plant state at t_k", Always, kNoValueNames) \
  X(q_meas, Vec7, "rad", "joint positions the controller measured at t_k", WithSensors, kNoValueNames) \
  X(qd_meas, Vec7, "rad/s", "joint velocities the controller measured at t_k", WithSensors, kNoValueNames) \
  X(tau, Vec7, "N*m", "joint torque computed at t_k after saturation, applied over [t_k, t_k+1)", Always, \
    kNoValueNames) \
  X(tau_cmd, Vec7, "N*m", "joint torque at t_k before saturation", Always, kNoValueNames) \
  X(tau_ext, Vec7, "N*m", "sum of J_K^T F_K of the contact model at t_k (ground truth for r)", Always, \
    kNoValueNames) \
  X(tau_stop, Vec7, "N*m", "joint end-stop torque of the plant at t_k (0 without plant.joint_stops)", Always, \
    kNoValueNames) \
  X(r, Vec7, "N*m", "momentum residual (observer output)", Always, kNoValueNames) \
  X(CD, double, "1", "collision detection index, eq. (23)", Always, kNoValueNames) \
  X(r_CD, double, "N*m", "residual of the detection index, eq. (25)", Always, kNoValueNames) \
  X(r_low, Vec7, "N*m", "detection thresholds r_low,j(t) the monitor used at t_k, eq. (23)", Always, kNoValueNames) \
  X(x, Vec6, "m,m,m,rad,rad,rad", "end-effector position and ZYX angles of R R0^T", Always, kNoValueNames) \
  X(x_d, Vec6, "m,m,m,rad,rad,rad", "desired end-effector position and ZYX angles", Always, kNoValueNames) \
  X(e_pos, Vec3, "m", "position error x_d - x", Always, kNoValueNames) \
  X(e_ori, Vec3, "rad", "orientation error (ZYX angles) x_d - x", Always, kNoValueNames) \
  X(contact_force, LinkVec3, "N", "contact force on each link (1..7), world frame, acting on the robot", Always, \
    kNoValueNames) \
  X(contact_point, LinkVec3, "m", "contact point on each link (1..7), world frame", Always, kNoValueNames) \
  X(penetration, Vec7, "m", "penetration depth per link, 0 without contact", Always, kNoValueNames) \
  X(penetration_rate, Vec7, "m/s", "penetration rate per link", Always, kNoValueNames) \
  X(contact_point_speed, Vec7, "m/s", "speed of the link's material point at its contact point (0 without contact)", \
    Always, kNoValueNames) \
  X(contact_force_total, Vec3, "N", "sum of the contact forces on the robot, world frame", Always, kNoValueNames) \
  X(contact_link, int, "1", "link with the largest contact force, 1..7, 0 = none", Always, kNoValueNames) \
  X(obstacle_position, ObstacleVec3, "m", "position of each obstacle (1..4): obstacle.center plus its motion, world frame", \
    Always, kNoValueNames) \
  X(obstacle_force, ObstacleVec3, "N", "sum of each obstacle's (1..4) contact forces on the robot, world frame", Always, \
    kNoValueNames) \
  X(obstacle_point, ObstacleVec3, "m", "contact point of each obstacle's (1..4) strongest link, 0 without contact", \
    Always, kNoValueNames) \
  X(obstacle_link, ObstacleInt, "1", "each obstacle's (1..4) link with the largest force, 1..7, 0 = none", Always, \
    kNoValueNames) \
  X(mode, int, "1", "0 tracking, 1 reacting, 2 relaxed, 3 aborted, 4 stopped", Always, kModeNames) \
  X(link_pose, LinkPose, "m,m,m,1,1,1,1", \
    "world pose of each link's DH frame (1..7) in the plant at t_k: position x, y, z and unit quaternion w, x, y, z (w >= 0)", \
    Always, kNoValueNames) \
  X(isolated_link, int, "1", "collision pipeline: estimated contact link 1..7 while detecting, 0 = none", Always, \
    kNoValueNames) \
  X(force_estimate, Vec3, "N", "collision pipeline: estimated contact force, world frame, on the robot (0 when none)", \
    Always, kNoValueNames) \
  X(contact_point_estimate, Vec3, "m", "collision pipeline: estimated contact point, world frame (0 when none)", \
    Always, kNoValueNames) \
  X(contact_class, int, "1", "collision pipeline: 0 none, 1 accidental collision, 2 intentional contact (while detecting)", \
    Always, kContactClassNames)
// clang-format on

enum class Presence { Always, WithSensors };
enum class ElementType { Float64, Int32 };

// What one row of a field is in memory and in the file.
template <class T>
struct RecordElement;
template <>
struct RecordElement<double> {
  using Scalar = double;
  static constexpr ElementType kType = ElementType::Float64;
  static constexpr std::size_t kRank = 0;
  static constexpr std::array<std::size_t, 2> kDims{0, 0};
  static double zero() { return 0.0; }
  static const double* scalars(const double& row) { return &row; }
};
template <>
struct RecordElement<int> {
  using Scalar = int;
  static constexpr ElementType kType = ElementType::Int32;
  static constexpr std::size_t kRank = 0;
  static constexpr std::array<std::size_t, 2> kDims{0, 0};
  static int zero() { return 0; }
  static const int* scalars(const int& row) { return &row; }
};
template <int N>
struct RecordElement<Eigen::Matrix<double, N, 1>> {
  using Scalar = double;
  static constexpr ElementType kType = ElementType::Float64;
  static constexpr std::size_t kRank = 1;
  static constexpr std::array<std::size_t, 2> kDims{N, 0};
  static Eigen::Matrix<double, N, 1> zero() { return Eigen::Matrix<double, N, 1>::Zero(); }
  static const double* scalars(const Eigen::Matrix<double, N, 1>& row) { return row.data(); }
};
// One vector per link or per obstacle (LinkVec3, LinkPose, ObstacleVec3).
template <int N, std::size_t M>
struct RecordElement<std::array<Eigen::Matrix<double, N, 1>, M>> {
  using Row = std::array<Eigen::Matrix<double, N, 1>, M>;
  using Scalar = double;
  static constexpr ElementType kType = ElementType::Float64;
  static constexpr std::size_t kRank = 2;
  static constexpr std::array<std::size_t, 2> kDims{M, N};
  static Row zero() {
    Row v;
    v.fill(Eigen::Matrix<double, N, 1>::Zero());
    return v;
  }
  // The vectors are back to back: [link or obstacle][component], row-major.
  static const double* scalars(const Row& row) { return row[0].data(); }
};
static_assert(sizeof(LinkVec3) == kNumJoints * 3 * sizeof(double), "LinkVec3 must be 21 contiguous doubles");
static_assert(sizeof(LinkPose) == kNumJoints * 7 * sizeof(double), "LinkPose must be 49 contiguous doubles");
static_assert(sizeof(ObstacleVec3) == kMaxObstacles * 3 * sizeof(double), "ObstacleVec3 must be contiguous doubles");
template <>
struct RecordElement<ObstacleInt> {
  using Scalar = int;
  static constexpr ElementType kType = ElementType::Int32;
  static constexpr std::size_t kRank = 1;
  static constexpr std::array<std::size_t, 2> kDims{kMaxObstacles, 0};
  static ObstacleInt zero() { return ObstacleInt{}; }
  static const int* scalars(const ObstacleInt& row) { return row.data(); }
};

// One field of the list, without its values.
struct RecordField {
  const char* name;
  const char* unit;
  const char* description;
  Presence presence;
  ElementType type;
  std::size_t rank;                   // of one row: 0 scalar, 1 vector, 2 matrix
  std::array<std::size_t, 2> dims;    // the first `rank` are used: {7}, {7, 3}, ...
  const char* const* value_names;     // value_names[v] = name of value v; nullptr: none
  std::size_t num_value_names;

  std::size_t rowSize() const { return rank == 0 ? 1 : rank == 1 ? dims[0] : dims[0] * dims[1]; }
};

#define LWR_RECORD_FIELD_INFO(name, type, unit, description, presence, value_names)                        \
  RecordField{#name, unit, description, Presence::presence, RecordElement<type>::kType,                     \
              RecordElement<type>::kRank, RecordElement<type>::kDims, value_names.data(), value_names.size()},
inline constexpr RecordField kRecordFields[] = {LWR_RUN_RECORD_FIELDS(LWR_RECORD_FIELD_INFO)};
#undef LWR_RECORD_FIELD_INFO
inline constexpr std::size_t kNumRecordFields = sizeof(kRecordFields) / sizeof(kRecordFields[0]);

// One value per field: the row the recorder fills at a tick (zeros until set).
struct RecordRow {
#define LWR_RECORD_ROW_MEMBER(name, type, ...) type name = RecordElement<type>::zero();
  LWR_RUN_RECORD_FIELDS(LWR_RECORD_ROW_MEMBER)
#undef LWR_RECORD_ROW_MEMBER
};

// Calls f(field, records.<field>...) for every field in list order, e.g.
// forEachRecordField(f, run) with f(const RecordField&, const std::vector<T>&),
// or forEachRecordField(f, run, row) to append a row. f is called with a
// different T per field: a generic lambda.
template <class F, class... Records>
void forEachRecordField(F&& f, Records&... records) {
  std::size_t i = 0;
#define LWR_RECORD_VISIT(name, ...) f(kRecordFields[i++], records.name...);
  LWR_RUN_RECORD_FIELDS(LWR_RECORD_VISIT)
#undef LWR_RECORD_VISIT
}

}  // namespace lwr
