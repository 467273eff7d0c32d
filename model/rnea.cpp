#include "model/rnea.h"

namespace lwr {

const Vec7& rnea(const Model& model, Data& data, const Vec7& q, const Vec7& qd, const Vec7& qdd) {
  updateJointTransforms(model, data, q);
  // Gravity enters as an upward acceleration of the base: a_0 = -a_g.
  spatial::Motion v_parent, a_parent;
  a_parent.v = -model.gravity_m_per_s2;
  for (int k = 0; k < kNumJoints; ++k) {
    spatial::Motion& v = data.vel[k];
    spatial::Motion& a = data.acc[k];
    v = spatial::toChild(data.R[k], model.p_tree[k], v_parent);
    v.w.z() += qd[k];
    a = spatial::toChild(data.R[k], model.p_tree[k], a_parent);
    const spatial::Motion vxs = spatial::crossAxisZ(v);  // ṡ = v × s
    a.w += vxs.w * qd[k];
    a.v += vxs.v * qd[k];
    a.w.z() += qdd[k];
    const spatial::Inertia& I = model.inertia[k];
    const spatial::Force Ia = I * a;
    const spatial::Force vxIv = spatial::crossForce(v, I * v);
    data.force[k].n = Ia.n + vxIv.n;
    data.force[k].f = Ia.f + vxIv.f;
    v_parent = v;
    a_parent = a;
  }
  for (int k = kNumJoints - 1; k >= 0; --k) {
    data.tau[k] = data.force[k].n.z() + model.rotor_inertia_kg_m2[k] * qdd[k];
    if (k > 0) {
      spatial::addToParent(data.force[k - 1], data.R[k], model.p_tree[k], data.force[k]);
    }
  }
  return data.tau;
}

}  // namespace lwr
