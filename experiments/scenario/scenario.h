#pragma once
// One simulated case: every parameter of a run, SI units, with the paper's
// defaults written next to each field (De Luca & Ferrajoli 2008, sec. VI;
// design.md sec. 6). The command-line/INI option of each field is named in
// docs/options.md, the single table that drives the parser, the INI files and
// the HDF5 attribute names.
#include <string>

#include "model/types.h"

namespace lwr {

struct Scenario {
  std::string name = "run";  // HDF5 group /runs/<name>

  // --- model -----------------------------------------------------------
  std::string model_file;              // empty: the shipped model/lwr4_params.yaml
  double rotor_inertia_scale = 1.0;    // multiplies drives.reflected_rotor_inertia
  std::string rotor_model = "implicit";  // implicit | constrained (see model/simbody_plant.h)
  // Model error: the controller's and observer's own model (the plant keeps
  // model_file). Empty: the plant's file. The dynamics set may be one that is
  // not physically consistent (controller side only); the mass scale
  // multiplies every link's mass and inertia (not the rotors).
  std::string controller_model_file;
  std::string controller_dynamics_set = "recommended";  // recommended | gaz2016_verbatim
  double controller_mass_scale = 1.0;

  // --- trajectory: straight line, trapezoidal acceleration, constant orientation
  // Elbow up, tool pointing down, flange at (0.55, -0.445, 0.45) m: the line
  // then runs across the front of the robot along +y. Chosen with the sphere
  // by `lwr-scene-search --poses` (start pose 16; README, "The scene").
  Vec7 q_initial_rad = (Vec7() << -0.5430, -0.9413, -0.3881, 0.7153, 0.3113, -1.5245, 2.3474).finished();
  Vec3 line_direction = Vec3(0.0, 1.0, 0.0);  // unit vector (normalised on load), world frame
  // The line starts at the flange position of q_initial plus this offset, so
  // a non-zero offset is an initial task error e(0) (m, world frame).
  Vec3 start_offset_m = Vec3::Zero();
  double line_length_m = 0.89;
  double motion_time_s = 0.9;
  double rest_before_s = 0.1;
  double rest_after_s = 0.1;
  // Fraction of each acceleration (and deceleration) phase over which the
  // acceleration ramps up, and again down; the middle is constant. 1/3 with no
  // cruise gives a_max ≈ 6.6 m/s², v_max ≈ 1.98 m/s for the paper's line.
  double ramp_fraction = 1.0 / 3.0;
  double cruise_fraction = 0.0;  // fraction of motion_time_s at constant speed

  // --- obstacle: fixed sphere, Hunt-Crossley F = k δⁿ (1 + 3/2 c δ̇), F >= 0
  bool obstacle_enabled = true;
  // 0.2 m above the path, near the elbow, shortly before halfway (found by
  // lwr-scene-search --poses: test 1's first impact on link 4 at 0.274 s).
  Vec3 obstacle_center_m = Vec3(0.3632, -0.1331, 0.6502);
  double obstacle_radius_m = 0.04;           // 8 cm diameter
  double obstacle_stiffness_N_per_mn = 1e4;  // k, N/mⁿ
  double obstacle_exponent = 1.0;            // n
  double obstacle_damping_s_per_m = 0.0;     // c

  // --- digital controller: Cartesian inverse dynamics, eqs. (20)-(22)
  double control_rate_Hz = 1000.0;
  double Kp_per_s2 = 170.0;  // all six task axes
  double Kd_per_s = 20.0;
  Vec7 K_V0_Nms_per_rad = (Vec7() << 25.0, 20.0, 15.0, 10.0, 7.5, 6.5, 5.0).finished();
  bool saturation = true;  // clip τ at the model's limits (ticks counted)

  // --- collision detection (eqs. 7, 23, 25) and reaction (eqs. 9, 24, 26)
  std::string strategy = "relax";  // none | reflex | nullspace | relax | stop
  Vec7 K_I_per_s = Vec7::Constant(100.0);  // observer gain, eq. (7)
  std::string observer_quadrature = "trapezoid";  // of β = Cᵀq̇ − g over a tick: rectangle | trapezoid
  std::string observer_filter = "exact";          // explicit | implicit | exact
  // Detection thresholds r_low: 1 % of the torque limits 200, 200, 100, 100, 100, 40, 40 N·m.
  Vec7 r_low_Nm = (Vec7() << 2.0, 2.0, 1.0, 1.0, 1.0, 0.4, 0.4).finished();
  double r_low_scale = 1.0;          // detection uses r_low_scale · r_low (one knob for threshold studies)
  double r_relax_Nm = 0.0;           // 0: no relaxation (paper test 1); test 2 and 3: 3 N·m
  double r_abort_Nm = 0.0;           // 0: no abort; test 3: 4 N·m
  double relax_hysteresis_Nm = 0.0;  // relaxed until r_CD < r_relax − band
  Vec7 K_R0 = Vec7::Constant(50.0);  // null-space reflex gain, eq. (24)
  Vec7 K_R = Vec7::Constant(150.0);  // abort / reflex gain, eqs. (26), (9)
  Vec7 K_V_Nms_per_rad = (Vec7() << 50.0, 40.0, 30.0, 20.0, 15.0, 13.0, 10.0).finished();  // 2 K_V0, eq. (26)
  Vec7 K_V_reflex_Nms_per_rad = (Vec7() << 50.0, 40.0, 30.0, 20.0, 15.0, 13.0, 10.0).finished();
  std::string null_projector = "dynamic";  // dynamic (eq. 18) | pinv (I − J#J)

  // Scripted self-motion excitation added to τ0 (A sin(2π f t + j), joint j).
  double excitation_amplitude_Nm = 0.0;
  double excitation_frequency_Hz = 2.0;

  // --- unmodelled external forces on the plant (observer studies and tests),
  // from disturbance_start_s on: a joint torque, and a force (world frame) at
  // a point fixed on one link (its DH frame; link 0 = none).
  Vec7 disturbance_torque_Nm = Vec7::Zero();
  int disturbance_link = 0;
  Vec3 disturbance_force_N = Vec3::Zero();
  Vec3 disturbance_point_m = Vec3::Zero();
  double disturbance_start_s = 0.0;

  // --- joint friction in the plant (eq. 1's f), and the observer's model of it
  Vec7 friction_viscous_Nms_per_rad = Vec7::Zero();
  Vec7 friction_coulomb_Nm = Vec7::Zero();
  double friction_smoothing_rad_per_s = 0.01;
  // The observer's f hook uses the plant's friction times this scale (0: no
  // compensation; 1: exact; other values: a wrong friction model).
  double observer_friction_scale = 0.0;

  // --- sensing (experiments/sim/sensors.h; all off by default) ----------------
  int sensors_encoder_bits = 0;            // bits per turn; 0: ideal
  double sensors_velocity_filter_Hz = 0.0; // q̇ from filtered differences; 0: the true q̇
  double sensors_q_noise_rad = 0.0;        // standard deviation
  double sensors_tau_noise_Nm = 0.0;       // standard deviation, torque seen by the observer
  int sensors_seed = 1;

  // --- integration -------------------------------------------------------
  std::string integrator = "rk-merson";  // rk-merson | rk3 | verlet | cpodes | cvode | cvode-adams
  double accuracy = 1e-5;                // integrator relative accuracy
  double abs_tolerance = 0.0;            // CVODE's absolute tolerance (rad, rad/s); 0: = accuracy
  double max_step_s = 0.0;               // 0: one control period
  double event_localization_s = 1e-5;    // contact onset/loss located to this window

  double controlPeriod() const { return 1.0 / control_rate_Hz; }
  double duration() const { return rest_before_s + motion_time_s + rest_after_s; }
  // The thresholds the monitor and the metrics use, eq. (23).
  Vec7 detectionThresholds() const { return r_low_scale * r_low_Nm; }
};

}  // namespace lwr
