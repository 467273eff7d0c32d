#pragma once
// Internal to the simulator (experiments/sim/): what one run shares between
// its assembly (simulator.cpp), the controller tick (controller_tick.cpp)
// and the two integration loops (simbody_loop.cpp, cvode_loop.cpp).
#include <memory>
#include <string>

#include "analysis/run_result.h"
#include "contact/obstacle_contact.h"
#include "model/joint_stops.h"
#include "experiments/scenario/scenario.h"
#include "experiments/sim/sensors.h"
#include "experiments/sim/simulator.h"
#include "experiments/sim/trajectory.h"
#include "model/simbody_plant.h"
#include "strategies/cartesian_controller.h"
#include "strategies/collision_monitor.h"
#include "strategies/collision_pipeline.h"
#include "strategies/momentum_observer.h"
#include "strategies/strategy.h"

namespace lwr {

class PlantEvents;

// The controller side of one run: its model, the observer, the monitor, the
// strategy and the collision pipeline, with its workspace (the controller sees nothing else).
struct Controller {
  const Model& model;
  CartesianInverseDynamics task;
  MomentumObserver observer;
  CollisionMonitor monitor;
  std::unique_ptr<Strategy> strategy;
  CollisionPipeline pipeline;  // isolation, identification, localisation (docs/pipeline.md)
  Data terms;
  Vec7 tau_applied_prev = Vec7::Zero();
  FrictionConfig friction_model;  // the observer's f (eq. 7); zero: none
  Sensors sensors;
  bool ideal_sensors;
  bool react_accidental_only = false;  // strategy.react_to accidental
};

// Everything one run shares between the controller tick and the event handlers.
struct RunContext {
  const Scenario& sc;
  SimbodyPlant& plant;
  const ObstacleContact* contact;
  const Reference& trajectory;  // the line or another path (trajectory.type)
  Controller& controller;
  Vec7 tau_max;
  RunResult& out;
  long last_tick = -1;
  std::string failure;
  const JointStops* stops = nullptr;  // the plant's end stops, if on
  PlantEvents* events = nullptr;      // the plant's event witnesses and log
};

// The plant's initial state: at rest at trajectory.q_initial, realized to Position.
SimTK::State initialState(RunContext& c);

// The digital controller: samples the true q, q̇ at t_k, computes τ, saturates,
// holds it (DiscreteForces), and records row k. A tick already taken is
// skipped; a non-finite or runaway state sets c.failure.
void controllerTick(RunContext& c, SimTK::State& s);

// The two ways to integrate the plant between ticks, from the initial state
// (tick 0 included); a failure is left in c.failure.
void integrateWithSimbody(RunContext& c, SimulationStats* stats);
void integrateWithCvode(RunContext& c, SimulationStats* stats);

}  // namespace lwr
