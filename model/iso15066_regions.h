#pragma once
// The human body regions of ISO/TS 15066:2016, Annex A (Eigen-free data, one
// table for both uses: the body-region obstacles of contact/ and the verdict
// of analysis/iso15066_verdict.h). Source of every value: ISO/TS 15066:2016
// "Robots and robotic devices - Collaborative robots", Table A.2 (maximum
// permissible quasi-static force per body region and pressure per specific
// body area, from the University of Mainz pain-onset study; transient limits
// = 2 x quasi-static, not permitted for the skull, forehead and face) and
// Table A.3 (effective spring constant k and effective mass m_H per body
// region). The values and the choice of one pressure per region are listed in
// docs/simulation.md, "Body regions".
#include <string>
#include <vector>

namespace lwr {

struct BodyRegion {
  const char* name;                 // option value: `obstacle.region = hand`
  const char* standard_name;        // Table A.2's wording
  double force_quasi_static_N;      // Table A.2, F_qs
  double pressure_quasi_static_Pa;  // Table A.2: the smallest p_qs of the region's specific areas
  double stiffness_N_per_m;         // Table A.3, k (N/mm there)
  double mass_kg;                   // Table A.3, m_H
  bool transient_permitted;         // false: skull, forehead, face (Table A.2: no transient contact)
  // Transient limits (Table A.2: 2 x quasi-static).
  double forceTransientN() const { return 2.0 * force_quasi_static_N; }
  double pressureTransientPa() const { return 2.0 * pressure_quasi_static_Pa; }
};

// Every region, in Table A.2's order.
const std::vector<BodyRegion>& bodyRegions();
// The region called `name`; nullptr for "none" or an unknown name.
const BodyRegion* findBodyRegion(const std::string& name);
// "none | skull_forehead | face | ...": the allowed values of `obstacle.region`.
std::string bodyRegionNames();

}  // namespace lwr
