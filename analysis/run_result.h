#pragma once
// The in-memory result of one simulated run: what the HDF5 writer stores
// under /runs/<name> (design.md sec. 7) and what the metrics read. One row
// per controller tick k: the true plant state at t_k, and the torque computed
// at t_k and held over [t_k, t_{k+1}). Joints and links are 0-based here and
// 1-based in the file (link indices in contact_link and events: 1..7, 0 = none).
#include <array>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "model/types.h"

namespace lwr {

// A run attribute: a scenario parameter or a metric.
using AttributeValue = std::variant<double, std::string, std::vector<double>>;

struct RunEvent {
  double t_s = 0.0;
  std::string kind;  // e.g. "contact_onset", "contact_loss", "saturation"
  int index = 0;     // link or joint, 1..7; 0 when none applies
  double value = 0.0;
};

struct RunResult {
  std::string name;
  std::string status = "ok";  // or "failed: <reason>"
  std::vector<std::pair<std::string, AttributeValue>> parameters;  // every scenario parameter, SI
  std::vector<std::pair<std::string, double>> metrics;             // NaN where not applicable
  std::vector<std::pair<std::string, std::string>> text_metrics;   // e.g. links_hit = "4,5"

  // Per tick.
  std::vector<double> t;                          // s
  std::vector<Vec7> q, qd;                        // rad, rad/s (true plant state)
  std::vector<Vec7> q_meas, qd_meas;              // what the controller measured; empty with ideal sensors
  std::vector<Vec7> tau, tau_cmd;                 // N·m, after / before saturation
  std::vector<Vec7> tau_ext;                      // N·m, Σ J_Kᵀ F_K of the contact model
  std::vector<Vec7> r;                            // N·m, momentum residual (zeros until issue 5)
  std::vector<double> CD, r_CD;                   // eq. (23) (-), eq. (25) (N·m)
  std::vector<Vec6> x, x_d;                       // m, rad: position + ZYX angles of R R0ᵀ
  std::vector<Vec3> e_pos, e_ori;                 // m, rad: x_d - x
  std::vector<std::array<Vec3, kNumJoints>> contact_force;  // N, world, on the robot, per link
  std::vector<std::array<Vec3, kNumJoints>> contact_point;  // m, world
  std::vector<Vec7> penetration;                  // m, per link (0 without contact)
  std::vector<Vec7> penetration_rate;             // m/s, δ̇ per link
  std::vector<Vec7> contact_point_speed;          // m/s, speed of the link's material point at its contact point
  std::vector<Vec3> contact_force_total;          // N
  std::vector<int> contact_link;                  // 1..7 of the largest force, 0 = none
  std::vector<int> mode;                          // 0 tracking, 1 reacting, 2 relaxed, 3 aborted, 4 stopped

  std::vector<RunEvent> events;

  std::size_t numTicks() const { return t.size(); }
};

}  // namespace lwr
