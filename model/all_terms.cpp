#include "model/all_terms.h"

#include "model/crba.h"
#include "model/jacobian.h"
#include "model/kinematics.h"

namespace lwr {

void computeAllTerms(const Model& model, Data& data, const Vec7& q, const Vec7& qd) {
  forwardKinematics(model, data, q);  // also sets data.R

  // Forward pass: velocity v_k, bias acceleration J̇_k q̇ (no gravity) and the
  // gravity acceleration -a_g seen in each frame (its angular part is zero).
  spatial::Motion v_parent, a_parent;
  Vec3 ag_parent = -model.gravity_m_per_s2;
  for (int k = 0; k < kNumJoints; ++k) {
    const Mat3& R = data.R[k];
    const Vec3& p = model.p_tree[k];
    spatial::Motion& v = data.vel[k];
    spatial::Motion& a = data.acc[k];
    v = spatial::toChild(R, p, v_parent);
    v.w.z() += qd[k];
    a = spatial::toChild(R, p, a_parent);
    const spatial::Motion vxs = spatial::crossAxisZ(v);
    a.w += vxs.w * qd[k];
    a.v += vxs.v * qd[k];
    const Vec3 ag = R.transpose() * ag_parent;

    const spatial::Inertia& I = model.inertia[k];
    const spatial::Force h = I * v;
    const spatial::Force Ia = I * a;
    const spatial::Force vxh = spatial::crossForce(v, h);
    data.momentum[k] = h;
    data.force[k].n = Ia.n + vxh.n;
    data.force[k].f = Ia.f + vxh.f;
    data.force_g[k].n = I.h.cross(ag);
    data.force_g[k].f = I.m * ag;
    v_parent = v;
    a_parent = a;
    ag_parent = ag;
  }

  // Backward pass: C q̇, g and Cᵀq̇ together.
  for (int k = kNumJoints - 1; k >= 0; --k) {
    data.Cqd[k] = data.force[k].n.z();
    data.g[k] = data.force_g[k].n.z();
    const spatial::Motion sdot = spatial::crossAxisZ(data.vel[k]);
    data.CTqd[k] = sdot.w.dot(data.momentum[k].n) + sdot.v.dot(data.momentum[k].f);
    if (k > 0) {
      const Mat3& R = data.R[k];
      const Vec3& p = model.p_tree[k];
      spatial::addToParent(data.force[k - 1], R, p, data.force[k]);
      spatial::addToParent(data.force_g[k - 1], R, p, data.force_g[k]);
      spatial::addToParent(data.momentum[k - 1], R, p, data.momentum[k]);
    }
  }
  // CRBA (reuses the transforms) and the flange Jacobian and bias.
  crbaGivenTransforms(model, data);
  flangeJacobianGivenKinematics(model, data);
  data.Jdot_qd = flangeBiasGivenMotion(model, data);
}

}  // namespace lwr
