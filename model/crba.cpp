#include "model/crba.h"

namespace lwr {

const Mat7& crba(const Model& model, Data& data, const Vec7& q) {
  updateJointTransforms(model, data, q);
  return crbaGivenTransforms(model, data);
}

const Mat7& crbaGivenTransforms(const Model& model, Data& data) {
  for (int k = 0; k < kNumJoints; ++k) data.composite[k] = model.inertia[k];
  for (int k = kNumJoints - 1; k > 0; --k) {
    const spatial::Inertia Ip = spatial::toParent(data.R[k], model.p_tree[k], data.composite[k]);
    spatial::Inertia& c = data.composite[k - 1];
    c.m += Ip.m;
    c.h += Ip.h;
    c.I += Ip.I;
  }
  for (int k = 0; k < kNumJoints; ++k) {
    // F = I^c_k s_k with s_k = (e_z, 0).
    const spatial::Inertia& c = data.composite[k];
    spatial::Force F{c.I.col(2), Vec3(-c.h.y(), c.h.x(), 0.0)};  // e_z × h
    data.M(k, k) = F.n.z() + model.rotor_inertia_kg_m2[k];
    for (int j = k; j > 0; --j) {
      F = spatial::toParent(data.R[j], model.p_tree[j], F);
      data.M(j - 1, k) = F.n.z();
      data.M(k, j - 1) = F.n.z();
    }
  }
  return data.M;
}

}  // namespace lwr
