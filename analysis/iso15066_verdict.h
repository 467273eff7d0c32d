#pragma once
// The ISO/TS 15066 verdict of a run (docs/schema.md, "ISO/TS 15066 verdict"):
// for every obstacle that is a body region (`obstacle.region`; its limits from
// model/iso15066_regions.h), the peak force against the transient limit
// F_T = 2 F_qs, the pressure against its transient limit 2 p_qs, the energy
// the contact stores at the peak against F_T²/(2 k_H), and the normal impact
// speed against the largest permissible speed F_T / sqrt(μ k_H), with
// μ = (1/m_R + 1/m_H)⁻¹ and m_R = M/2 + m_L (the standard's robot mass), and
// beside it with m_R the arm's effective mass at the contact point. Any
// contact with the skull, forehead or face fails (no transient contact is
// permitted there). A ratio above 1 fails; the run's verdict is that of its
// worst region (a failing one first, then the largest ratio). Runs without a
// region: "n/a". Pure: the run's record and metrics, and a context.
//
// Definitions:
//  peak force F    max over the rows of |obstacle_force| of the obstacle; when
//                  it is the only obstacle, also the run's
//                  peak_contact_force_N (localised contact_peak events).
//  pressure p      F / A, A = π (2 R δ − δ²) the contact patch of a sphere of
//                  radius R pressed δ into a flat surface (A = π R² beyond
//                  δ = R), δ = (F/k)^(1/n) the penetration of the obstacle's
//                  contact law at F, R = (1/r_link + 1/r_obstacle)⁻¹ for a
//                  sphere or capsule region, r_link for a box or plane, r_link
//                  the capsule radius of the link of the peak.
//  energy E        ∫ F dδ up to δ: k δ^(n+1) / (n + 1); F²/(2 k_H) for the
//                  region's linear spring, so the energy ratio is then the
//                  force ratio squared.
//  speed v         impact_speed_normal_m_per_s (the relative normal speed at
//                  the onset of the peak link's contact).
#include <array>
#include <limits>
#include <string>

#include "analysis/metrics.h"
#include "analysis/run_result.h"
#include "model/iso15066_regions.h"
#include "model/types.h"

namespace lwr {

struct Iso15066Obstacle {
  const BodyRegion* region = nullptr;  // nullptr: not a body region (or not present)
  double stiffness = 0.0;              // the contact law in effect: F = k δ^n
  double exponent = 1.0;
  double radius_m = 0.0;  // sphere or capsule radius; 0 for a flat (box, plane)
};

struct Iso15066Context {
  std::array<Iso15066Obstacle, kMaxObstacles> obstacles{};
  int num_obstacles = 0;                          // present obstacles, regions or not
  std::array<double, kNumJoints> link_radius_m{};  // the capsules of the plant's model
  double robot_mass_kg = 0.0;                     // M: the moving links
  double payload_kg = 0.0;                        // m_L
  double effective_mass_kg = std::numeric_limits<double>::quiet_NaN();  // the arm's at the peak contact
};

struct Iso15066Verdict {
  std::string region = "n/a", verdict = "n/a";
  double force_ratio = std::numeric_limits<double>::quiet_NaN();
  double pressure_ratio = std::numeric_limits<double>::quiet_NaN();
  double energy_ratio = std::numeric_limits<double>::quiet_NaN();
  double speed_ratio = std::numeric_limits<double>::quiet_NaN();
  double speed_ratio_effective = std::numeric_limits<double>::quiet_NaN();
  double peak_force_N = std::numeric_limits<double>::quiet_NaN();
  double pressure_Pa = std::numeric_limits<double>::quiet_NaN();
  double energy_J = std::numeric_limits<double>::quiet_NaN();
  double speed_limit_m_per_s = std::numeric_limits<double>::quiet_NaN();  // with m_R = M/2 + m_L
};

// One region obstacle's verdict from its peak force, link radius and speed
// (exposed for the tests: hand-computed numbers).
Iso15066Verdict iso15066RegionVerdict(const Iso15066Obstacle& o, double peak_force_N, double link_radius_m,
                                      double normal_speed_m_per_s, double robot_mass_kg, double effective_mass_kg);
Iso15066Verdict iso15066Verdict(const RunResult& run, const MetricList& metrics, const Iso15066Context& ctx);
// The run attributes and /summary columns: metrics iso15066_force_ratio ...
// and the text metrics iso15066_region, iso15066_verdict.
void appendIso15066(const Iso15066Verdict& v, RunResult& run);

}  // namespace lwr
