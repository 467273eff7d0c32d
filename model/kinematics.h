#pragma once
// Forward kinematics: world poses of every joint frame, DH link frame and the
// flange (the task frame). Standard DH, Siciliano et al., "Robotics:
// Modelling, Planning and Control" (2009), sec. 2.8.
#include "model/rigid_body_model.h"

namespace lwr {

// Fills data.R and data.oMj for configuration q (rad).
void forwardKinematics(const Model& model, Data& data, const Vec7& q);

// World pose of DH frame k+1 of the parameter file (link k+1's body frame);
// needs forwardKinematics first.
Pose linkPose(const Model& model, const Data& data, int k);

// World pose of the flange frame (DH frame 7 moved along z7 by the flange
// offset); needs forwardKinematics first.
Pose flangePose(const Model& model, const Data& data);

}  // namespace lwr
