#include "model/joint_stops.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lwr {

double endStopTorque(const PlantConfig& stop, double q, double qd, double q_min, double q_max) {
  if (q > q_max) {
    const double e = q - q_max;
    const double s = std::min(1.0, e / stop.stop_damping_ramp);
    return -std::max(0.0, stop.stop_stiffness * e + stop.stop_damping * s * qd);
  }
  if (q < q_min) {
    const double e = q_min - q;  // depth below the lower limit, > 0
    const double s = std::min(1.0, e / stop.stop_damping_ramp);
    return std::max(0.0, stop.stop_stiffness * e - stop.stop_damping * s * qd);
  }
  return 0.0;
}

double endStopPotential(const PlantConfig& stop, double q, double q_min, double q_max) {
  const double e = q > q_max ? q - q_max : (q < q_min ? q_min - q : 0.0);
  return 0.5 * stop.stop_stiffness * e * e;
}

JointStops::JointStops(const SimbodyPlant& plant, const LwrParameters& params, const PlantConfig& stop)
    : plant_(plant), stop_(stop), q_min_(params.q_min_rad), q_max_(params.q_max_rad) {
  for (int j = 0; j < kNumJoints; ++j)
    if (!(q_min_[j] < q_max_[j]))
      throw std::invalid_argument("joint stops: joint " + std::to_string(j + 1) + " has q_min >= q_max");
}

Vec7 JointStops::torque(const Vec7& q, const Vec7& qd) const {
  Vec7 tau;
  for (int j = 0; j < kNumJoints; ++j) tau[j] = endStopTorque(stop_, q[j], qd[j], q_min_[j], q_max_[j]);
  return tau;
}

double JointStops::margin(const SimTK::State& state, int j) const {
  const double q = plant_.link(j).getOneQ(state, SimTK::MobilizerQIndex(0));
  return std::min(q - q_min_[j], q_max_[j] - q);
}

void JointStops::addMobilityForces(const SimTK::State& state, SimTK::Vector& f) const {
  const Vec7 tau = torque(state);
  for (int j = 0; j < kNumJoints; ++j) f[plant_.link(j).getFirstUIndex(state)] += tau[j];
}

double JointStops::potentialEnergy(const SimTK::State& state) const {
  const Vec7 q = plant_.jointQ(state);
  double V = 0.0;
  for (int j = 0; j < kNumJoints; ++j) V += endStopPotential(stop_, q[j], q_min_[j], q_max_[j]);
  return V;
}

}  // namespace lwr
