#include "model/gravity.h"

namespace lwr {

const Vec7& computeGravity(const Model& model, Data& data, const Vec7& q) {
  updateJointTransforms(model, data, q);
  Vec3 a_parent = -model.gravity_m_per_s2;  // linear part; the angular part stays zero
  for (int k = 0; k < kNumJoints; ++k) {
    const Vec3 a = data.R[k].transpose() * a_parent;
    const spatial::Inertia& I = model.inertia[k];
    data.force[k].n = I.h.cross(a);
    data.force[k].f = I.m * a;
    a_parent = a;
  }
  for (int k = kNumJoints - 1; k >= 0; --k) {
    data.g[k] = data.force[k].n.z();
    if (k > 0) {
      spatial::addToParent(data.force[k - 1], data.R[k], model.p_tree[k], data.force[k]);
    }
  }
  return data.g;
}

}  // namespace lwr
