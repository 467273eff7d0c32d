#include "model/coriolis.h"

namespace lwr {

const Vec7& coriolisTimesVector(const Model& model, Data& data, const Vec7& q, const Vec7& qd, const Vec7& x) {
  updateJointTransforms(model, data, q);
  spatial::Motion v_parent, u_parent, w_parent;
  for (int k = 0; k < kNumJoints; ++k) {
    spatial::Motion& v = data.vel[k];   // J_k q̇
    spatial::Motion& u = data.vel2[k];  // J_k x
    spatial::Motion& w = data.acc[k];   // J̇_k x
    v = spatial::toChild(data.R[k], model.p_tree[k], v_parent);
    v.w.z() += qd[k];
    u = spatial::toChild(data.R[k], model.p_tree[k], u_parent);
    u.w.z() += x[k];
    w = spatial::toChild(data.R[k], model.p_tree[k], w_parent);
    const spatial::Motion vxs = spatial::crossAxisZ(v);
    w.w += vxs.w * x[k];
    w.v += vxs.v * x[k];
    const spatial::Inertia& I = model.inertia[k];
    const spatial::Force Iw = I * w;
    const spatial::Force vxIu = spatial::crossForce(v, I * u);
    data.force[k].n = Iw.n + vxIu.n;
    data.force[k].f = Iw.f + vxIu.f;
    v_parent = v;
    u_parent = u;
    w_parent = w;
  }
  for (int k = kNumJoints - 1; k >= 0; --k) {
    data.Cx[k] = data.force[k].n.z();
    if (k > 0) spatial::addToParent(data.force[k - 1], data.R[k], model.p_tree[k], data.force[k]);
  }
  return data.Cx;
}

const Vec7& coriolisTransposeTimesVelocity(const Model& model, Data& data, const Vec7& q, const Vec7& qd) {
  // The base is fixed, so ṡ_1 = v_base × s_1 = 0 and (Cᵀq̇)_1 = 0 for any
  // state: T does not depend on q1. Link 1 therefore needs neither its
  // momentum nor the last backward transform, and R_1 is not needed at all.
  updateJointTransforms(model, data, q, 1);
  data.vel[0].w = Vec3(0.0, 0.0, qd[0]);
  data.vel[0].v.setZero();
  for (int k = 1; k < kNumJoints; ++k) {
    spatial::Motion& v = data.vel[k];
    v = spatial::toChild(data.R[k], model.p_tree[k], data.vel[k - 1]);
    v.w.z() += qd[k];
    data.force[k] = model.inertia[k] * v;  // momentum of link k
  }
  data.CTqd[0] = 0.0;
  for (int k = kNumJoints - 1; k >= 1; --k) {
    // ṡ_k · (momentum of the subtree), with ṡ_k = v_k × s_k.
    const spatial::Motion sdot = spatial::crossAxisZ(data.vel[k]);
    data.CTqd[k] = sdot.w.dot(data.force[k].n) + sdot.v.dot(data.force[k].f);
    if (k > 1) spatial::addToParent(data.force[k - 1], data.R[k], model.p_tree[k], data.force[k]);
  }
  return data.CTqd;
}

double kineticEnergy(const Model& model, Data& data, const Vec7& q, const Vec7& qd) {
  updateJointTransforms(model, data, q);
  spatial::Motion v_parent;
  double T = 0.0;
  for (int k = 0; k < kNumJoints; ++k) {
    spatial::Motion& v = data.vel[k];
    v = spatial::toChild(data.R[k], model.p_tree[k], v_parent);
    v.w.z() += qd[k];
    const spatial::Force h = model.inertia[k] * v;
    T += 0.5 * (v.w.dot(h.n) + v.v.dot(h.f)) + 0.5 * model.rotor_inertia_kg_m2[k] * qd[k] * qd[k];
    v_parent = v;
  }
  return T;
}

}  // namespace lwr
