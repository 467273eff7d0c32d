#pragma once
// The ground truth of the obstacle contact at one instant, per link 1..7 (index
// 0..6 here): what ObstacleContact (contact/obstacle_contact.h) evaluates and
// the recorder stores. Eigen only, so that readers of the record need not
// compile Simbody.
#include <array>

#include "model/types.h"

namespace lwr {

struct LinkContact {
  double gap_m = 0.0;                     // signed surface distance (< 0 penetrating)
  bool active = false;                    // this link's force acts
  double penetration_m = 0.0;             // δ, 0 when inactive
  double penetration_rate_m_per_s = 0.0;  // δ̇, 0 when inactive
  double normal_force_N = 0.0;
  Vec3 point_m = Vec3::Zero();  // world, 0 when inactive
  Vec3 force_N = Vec3::Zero();  // world, on the robot
  Vec3 point_velocity_m_per_s = Vec3::Zero();  // of the link's material point at point_m
};

struct ContactSnapshot {
  std::array<LinkContact, kNumJoints> links{};
  Vec3 total_force_N = Vec3::Zero();
  int strongest_link = -1;  // 0-based link with the largest force, -1 none
};

}  // namespace lwr
