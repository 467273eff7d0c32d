// One run assembled from its scenario: the plant and the forces on it, the
// reference line, the controller, then the integration loop.
#include "experiments/sim/simulator.h"

#include "experiments/sim/force_sources.h"
#include "experiments/sim/integrator_choice.h"
#include "experiments/sim/plant_events.h"
#include "experiments/sim/reference_path.h"
#include "experiments/sim/run_context.h"
#include "model/joint_friction.h"
#include "model/kinematics.h"

namespace lwr {
namespace {

// The flange pose at q_initial, by the controller's model: the line starts
// there (plus trajectory.start_offset) and keeps its orientation R_0.
Pose initialFlangePose(const Model& model, const TrajectoryConfig& trajectory) {
  Data d;
  forwardKinematics(model, d, trajectory.q_initial);
  return flangePose(model, d);
}

// The controller side: Cartesian inverse dynamics (eqs. 20-22), the momentum
// observer (eq. 7) with its friction model, the monitor (eqs. 23, 25), the
// collision pipeline on the capsules of the controller's model file, the
// sensors; the strategy is added once the controller has its final address.
Controller makeController(const Scenario& sc, const Model& model, const Mat3& R_0,
                          const std::array<CollisionCapsule, kNumJoints>& capsules) {
  const double dt = sc.controlPeriod();
  return Controller{model,
                    CartesianInverseDynamics(model, R_0, sc.control.Kp, sc.control.Kd),
                    MomentumObserver(sc.observer, dt),
                    CollisionMonitor(sc.monitor),
                    nullptr,
                    CollisionPipeline(sc.pipeline, capsules, dt),
                    Data(),
                    Vec7::Zero(),
                    scaledFriction(sc.friction, sc.observer.friction_scale),
                    Sensors(sc.sensors, dt),
                    idealSensors(sc.sensors),
                    sc.strategy.react_to == "accidental"};
}

}  // namespace

LwrParameters scaledParameters(const LwrParameters& params, const ModelConfig& model) {
  LwrParameters p = params;
  p.rotor_inertia_kg_m2 *= model.rotor_inertia_scale;
  return p;
}

RunResult simulateRun(const Scenario& sc, const LwrParameters& plant_params, const LwrParameters& controller_params,
                      SimulationStats* stats, const StrategyFactory& strategy) {
  RunResult out;
  out.name = sc.name;
  const LwrParameters pp = scaledParameters(plant_params, sc.model);
  const LwrParameters cp = scaledParameters(controller_params, sc.model);

  SimbodyPlant plant(pp, sc.plant);
  const PlantForces forces = addPlantForces(plant, pp, sc);

  const Model cmodel = buildModel(cp);
  const Pose start = initialFlangePose(cmodel, sc.trajectory);
  const std::unique_ptr<Reference> reference = makeReference(sc, cmodel, start.p + sc.trajectory.start_offset, start.R);
  const Reference& trajectory = *reference;
  Controller controller = makeController(sc, cmodel, start.R, cp.capsules);  // its own model's capsules
  controller.strategy =
      strategy ? strategy(sc, controller.task) : makeStrategy(sc.strategy, sc.control, controller.task);

  PlantEvents events(plant, forces.contact.get(), forces.stops.get(), out.events);
  RunContext ctx{sc, plant, forces.contact.get(), trajectory, controller, pp.tau_max_Nm, out, -1, "",
                 forces.stops.get(), &events};
  if (usesCvode(sc.integrator))
    integrateWithCvode(ctx, stats);
  else
    integrateWithSimbody(ctx, stats);
  if (!ctx.failure.empty()) out.status = RunStatus::failure(ctx.failure);
  return out;
}

}  // namespace lwr
