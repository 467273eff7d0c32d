#pragma once
// The forces on the Simbody plant besides its own dynamics: the obstacle's
// contact (contact/obstacle_contact.h), joint friction and the unmodelled
// disturbance of observer studies, and the joint end stops
// (model/joint_stops.h). The controller knows none of them.
#include <memory>

#include "contact/obstacle_contact.h"
#include "experiments/scenario/scenario.h"
#include "model/joint_stops.h"
#include "model/simbody_plant.h"

namespace lwr {

class Disturbance;
class PlantFriction;

// Each source is present only when the scenario asks for it, and is
// registered with the plant in this order (contact, friction, disturbance,
// stops).
struct PlantForces {
  std::unique_ptr<ObstacleContact> contact;
  std::unique_ptr<PlantFriction> friction;
  std::unique_ptr<Disturbance> disturbance;
  std::unique_ptr<JointStops> stops;
  PlantForces();
  PlantForces(PlantForces&&) noexcept;
  ~PlantForces();
};

// Before plant.initialize(). The sources must outlive the plant's use of them.
PlantForces addPlantForces(SimbodyPlant& plant, const LwrParameters& plant_params, const Scenario& sc);

}  // namespace lwr
