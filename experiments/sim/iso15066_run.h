#pragma once
// The context of a run's ISO/TS 15066 verdict (analysis/iso15066_verdict.h)
// from its scenario and the plant's model: which obstacles are body regions
// and their contact laws, the capsule radii, the robot's moving mass M, and
// the arm's effective mass m_u = (nᵀ J M⁻¹ Jᵀ n)⁻¹ at the peak link's contact
// (M with the rotor inertias, eq. (1); the Eigen kernels), at the first row
// of that contact with a force, n the direction the arm pushes in there.
#include "analysis/iso15066_verdict.h"
#include "analysis/run_result.h"
#include "experiments/scenario/scenario.h"
#include "model/lwr_parameters.h"

namespace lwr {

Iso15066Context iso15066Context(const Scenario& sc, const LwrParameters& plant_params, const RunResult& run,
                                const MetricList& metrics);

}  // namespace lwr
