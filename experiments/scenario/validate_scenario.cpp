// validateScenario: every field against its row of docs/options.md, then the
// rules between fields, which no single row can state.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>

#include "experiments/scenario/option_fields.h"
#include "experiments/scenario/option_values.h"
#include "model/urdf_robot.h"
#include "strategies/collision_monitor.h"

namespace lwr {
namespace {

// The controller holds its torque over a period; a longer step would skip
// ticks. A step below the floor cannot finish a run in bounded work (at
// 1e-300 s, t + h == t).
void checkMaxStep(const Scenario& s) {
  const double period = s.controlPeriod();
  const double max_step = s.integrator.max_step;
  if (max_step > 0.0 && max_step < kMinMaxStep_s)
    throw OptionError("integrator.max_step: " + formatNumber(max_step) + " s is below the floor of " +
                      formatNumber(kMinMaxStep_s) + " s; allowed: 0 (one control period) or in [" +
                      formatNumber(kMinMaxStep_s) + ", " + formatNumber(period) + "] s");
  if (max_step > 0.0 && max_step > period * (1.0 + 1e-12))
    throw OptionError("integrator.max_step: " + formatNumber(max_step) +
                      " s is longer than one control period (1/control.rate = " + formatNumber(period) +
                      " s); allowed: 0 (one period) or <= " + formatNumber(period) + " s");
}

// CVODE integrates y = (q, q̇) of the joints; it cannot project the rotor
// constraints. The implicit armature is the same ODE, q̈ = (M + B)⁻¹(...).
void checkCvodeRotors(const Scenario& s) {
  const std::string& kind = s.integrator.kind;
  if ((kind == "cvode" || kind == "cvode-adams") && s.plant.rotor_model != "implicit")
    throw OptionError("integrator: " + kind + " cannot project the constraints of plant.rotor_model " +
                      quoted(s.plant.rotor_model) + "; allowed with cvode: plant.rotor_model implicit (the same ODE)");
}

// One way to name the robot (docs/options.md): model.robot or model.file;
// a URDF robot has one dynamics set.
void checkRobotOptions(const ModelConfig& m) {
  if (m.robot.empty()) return;
  if (!m.file.empty())
    throw OptionError("model.robot: '" + m.robot + "' and model.file '" + m.file +
                      "' both name the robot; allowed: one of them (model.file: the YAML model file)");
  if (m.controller_file.empty() && m.controller_dynamics != ModelConfig{}.controller_dynamics)
    throw OptionError("model.controller_dynamics: " + m.controller_dynamics + " with model.robot '" + m.robot +
                      "'; allowed: recommended (a URDF has one set; gaz2016_verbatim is a set of the YAML model file, "
                      "name it with model.controller_file)");
}

// monitor.r_low left at its default with model.robot: 1 % of the robot's
// effort limits (the default's rule: 1 % of the LWR4's torque limits, which
// model/robots/lwr4 reproduces exactly). Each robot is read once.
void applyRobotThresholds(Scenario& s) {
  if (s.model.robot.empty() || s.r_low_given) return;
  static std::mutex mutex;
  static std::map<std::string, Vec7> limits;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = limits.find(s.model.robot);
  if (it == limits.end()) {
    try {
      it = limits.emplace(s.model.robot, loadRobot(s.model.robot).tau_max_Nm).first;
    } catch (const ParameterError& e) {
      throw OptionError(std::string("model.robot: ") + e.what());
    }
  }
  s.monitor.r_low = it->second / 100.0;
}

// The paper's ordering of the thresholds (sec. V): r_relax > max r_low, r_abort > r_relax.
void checkThresholdOrder(const MonitorConfig& m) {
  const double low = detectionThresholds(m).maxCoeff();
  if (m.r_relax > 0.0 && !(m.r_relax > low))
    throw OptionError("monitor.r_relax: " + formatNumber(m.r_relax) +
                      " N*m; allowed: 0 (none) or > max monitor.r_low (times monitor.r_low_scale) = " +
                      formatNumber(low) + " N*m");
  const double floor = m.r_relax > 0.0 ? m.r_relax : low;
  if (m.r_abort > 0.0 && !(m.r_abort > floor))
    throw OptionError("monitor.r_abort: " + formatNumber(m.r_abort) +
                      " N*m is not above monitor.r_relax (or max monitor.r_low) = " + formatNumber(floor) +
                      " N*m; allowed: 0 (none) or > " + formatNumber(floor) + " N*m");
}

// The median of an even window has no middle sample (model/spike_filter.h).
void checkSpikeFilter(const MonitorConfig& m) {
  if (m.spike_filter == "median" && m.spike_ticks % 2 == 0)
    throw OptionError("monitor.spike_ticks: " + std::to_string(m.spike_ticks) +
                      " with monitor.spike_filter median; allowed: an odd number (1, 3, 5, ...)");
}

// What reads the collision pipeline's estimates needs it on (docs/pipeline.md).
void checkPipelineUsers(const Scenario& s) {
  if (s.pipeline.enabled) return;
  if (s.strategy.kind == "retract")
    throw OptionError("strategy: retract reads the collision pipeline's estimates, but pipeline.enabled is false; "
                      "allowed: pipeline.enabled true, or another strategy");
  if (s.strategy.react_to == "accidental")
    throw OptionError("strategy.react_to: accidental needs the pipeline's classification, but pipeline.enabled is "
                      "false; allowed: all, or pipeline.enabled true");
}

void checkExplicitFilter(const Scenario& s) {
  const double gain = s.observer.K_I.maxCoeff() * s.controlPeriod();
  if (s.observer.filter == "explicit" && gain >= 2.0)
    throw OptionError("observer.K_I: K_I/control.rate = " + formatNumber(gain) +
                      " makes the explicit filter unstable; allowed: < 2 (or observer.filter exact|implicit)");
}

// Valid UTF-8: no stray continuation byte, no overlong form, no surrogate, <= U+10FFFF.
bool validUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    if (n < 0 || i + static_cast<std::size_t>(n) >= s.size()) return false;
    std::uint32_t cp = n == 0 ? c : c & (0x3F >> n);
    for (int k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b >> 6) != 0x2) return false;
      cp = (cp << 6) | (b & 0x3F);
    }
    const std::uint32_t min[] = {0, 0x80, 0x800, 0x10000};
    if (cp < min[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

// The run's name is an HDF5 group name (/runs/NAME) and a word of the table.
void checkName(const std::string& name) {
  const bool control = std::any_of(name.begin(), name.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7F;
  });
  const char* why = name.find('/') != std::string::npos ? "contains '/'"
                    : name == "." || name == ".."        ? "is a path component"
                    : control                            ? "contains a control character"
                    : !validUtf8(name)                   ? "is not valid UTF-8"
                                                         : nullptr;
  if (!why) return;
  std::string shown;  // one line: control characters and bytes >= 0x80 as \xNN
  for (char c : name) {
    const auto b = static_cast<unsigned char>(c);
    if (b >= 0x20 && b < 0x7F) {
      shown += c;
    } else {
      const char* hex = "0123456789abcdef";
      shown += std::string("\\x") + hex[b >> 4] + hex[b & 0xF];
    }
  }
  throw OptionError("name: " + lwr::quoted(shown) + " " + why +
                      "; allowed: non-empty, valid UTF-8, not . or .., no / and no control characters "
                      "(an HDF5 group name)");
}

}  // namespace

WorkEstimate workEstimate(const Scenario& s) {
  const double period = s.controlPeriod();
  const double step = s.integrator.max_step > 0.0 ? std::min(s.integrator.max_step, period) : period;
  return {s.totalDuration() * s.control.rate, s.totalDuration() / step};
}

void checkWorkEstimate(const Scenario& s) {
  if (s.checks.allow_long) return;
  const WorkEstimate w = workEstimate(s);
  const std::string time = "(" + formatNumber(s.trajectory.rest_before) + " + " + formatNumber(s.trajectory.duration) +
                           " + " + formatNumber(s.trajectory.rest_after) + ") s";
  if (w.ticks > kMaxTicks)
    throw OptionError("trajectory.duration, trajectory.rest_before, trajectory.rest_after, control.rate: the run asks "
                      "for " + formatNumber(std::round(w.ticks)) + " control ticks (" + time + " x " +
                      formatNumber(s.control.rate) + " Hz); allowed: at most " + std::to_string(static_cast<long long>(kMaxTicks)) +
                      " without --allow-long (checks.allow_long = true)");
  if (w.step_bound > kMaxStepBound)
    throw OptionError("integrator.max_step: the run asks for at least " + formatNumber(std::round(w.step_bound)) +
                      " integrator steps (" + time + " / " + formatNumber(s.totalDuration() / w.step_bound) +
                      " s); allowed: at most " + std::to_string(static_cast<long long>(kMaxStepBound)) +
                      " without --allow-long (checks.allow_long = true)");
}

void validateScenario(Scenario& s) {
  // Fields may have been set in code, not only through the parser.
  forEachField(s, [](const OptionSpec& spec, const AttributeValue& value) { checkStored(spec, value); });
  checkName(s.name);
  s.trajectory.direction.normalize();  // nonzero was checked above
  validateObstacles(s);
  validateTrajectory(s);
  checkMaxStep(s);
  checkCvodeRotors(s);
  checkRobotOptions(s.model);
  applyRobotThresholds(s);
  checkThresholdOrder(s.monitor);
  checkSpikeFilter(s.monitor);
  checkExplicitFilter(s);
  checkPipelineUsers(s);
}

}  // namespace lwr
