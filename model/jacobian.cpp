#include "model/jacobian.h"

#include "model/kinematics.h"

namespace lwr {

const Mat6x7& flangeJacobian(const Model& model, Data& data, const Vec7& q) {
  forwardKinematics(model, data, q);
  return flangeJacobianGivenKinematics(model, data);
}

const Mat6x7& flangeJacobianGivenKinematics(const Model& model, Data& data) {
  const Vec3 p_flange = flangePose(model, data).p;
  for (int k = 0; k < kNumJoints; ++k) {
    const Vec3 z = data.oMj[k].R.col(2);
    data.J.block<3, 1>(0, k) = z.cross(p_flange - data.oMj[k].p);
    data.J.block<3, 1>(3, k) = z;
  }
  return data.J;
}

Mat3x7 linkPointJacobian(const Data& data, int k, const Vec3& p_world) {
  Mat3x7 J = Mat3x7::Zero();
  for (int i = 0; i <= k; ++i) J.col(i) = data.oMj[i].R.col(2).cross(p_world - data.oMj[i].p);
  return J;
}

Vec6 flangeJacobianDotTimesVelocity(const Model& model, Data& data, const Vec7& q, const Vec7& qd) {
  forwardKinematics(model, data, q);
  spatial::Motion v_parent, a_parent;  // the base is at rest
  for (int k = 0; k < kNumJoints; ++k) {
    spatial::Motion& v = data.vel[k];
    spatial::Motion& a = data.acc[k];
    v = spatial::toChild(data.R[k], model.p_tree[k], v_parent);
    v.w.z() += qd[k];
    a = spatial::toChild(data.R[k], model.p_tree[k], a_parent);
    const spatial::Motion vxs = spatial::crossAxisZ(v);
    a.w += vxs.w * qd[k];
    a.v += vxs.v * qd[k];
    v_parent = v;
    a_parent = a;
  }
  return flangeBiasGivenMotion(model, data);
}

Vec6 flangeBiasGivenMotion(const Model& model, const Data& data) {
  // Spatial -> classical acceleration of the flange point r (local coordinates).
  const int e = kNumJoints - 1;
  const Vec3& r = model.flange_in_joint7.p;
  const Vec3& w = data.vel[e].w;
  const Vec3 v_r = data.vel[e].v + w.cross(r);
  const Vec3 a_lin = data.acc[e].v + data.acc[e].w.cross(r) + w.cross(v_r);
  const Mat3& R = data.oMj[e].R;
  Vec6 out;
  out << R * a_lin, R * data.acc[e].w;
  return out;
}

}  // namespace lwr
