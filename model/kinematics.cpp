#include "model/kinematics.h"

namespace lwr {

void forwardKinematics(const Model& model, Data& data, const Vec7& q) {
  updateJointTransforms(model, data, q);
  data.oMj[0].R = data.R[0];
  data.oMj[0].p = model.p_tree[0];
  for (int k = 1; k < kNumJoints; ++k) {
    const Pose& parent = data.oMj[k - 1];
    data.oMj[k].p = parent.p + parent.R * model.p_tree[k];
    data.oMj[k].R = parent.R * data.R[k];
  }
}

namespace {
Pose compose(const Pose& a, const Pose& b) { return {a.R * b.R, a.p + a.R * b.p}; }
}  // namespace

Pose linkPose(const Model& model, const Data& data, int k) { return compose(data.oMj[k], model.dh_in_joint[k]); }

Pose flangePose(const Model& model, const Data& data) {
  return compose(data.oMj[kNumJoints - 1], model.flange_in_joint7);
}

}  // namespace lwr
