#pragma once
// Minimal spatial (6-D) algebra on pairs of 3-vectors, in the body-local form
// of Featherstone, "Rigid Body Dynamics Algorithms" (2008), ch. 2:
//   motion  (w, v): angular velocity and the velocity of the frame origin;
//   force   (n, f): moment about the frame origin and force;
//   inertia (m, h = m c, I_o): mass, first moment, rotational inertia about the origin.
// A frame pair (R, p) places a child frame in its parent: x_parent = R x_child + p.
#include "model/types.h"

namespace lwr::spatial {

struct Motion {
  Vec3 w = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

struct Force {
  Vec3 n = Vec3::Zero();
  Vec3 f = Vec3::Zero();
};

struct Inertia {
  double m = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 I = Mat3::Zero();  // about the frame origin

  // Momentum of a body moving with m = (w, v): I (w, v) (Featherstone eq. 2.63).
  Force operator*(const Motion& mo) const {
    return {I * mo.w + h.cross(mo.v), m * mo.v - h.cross(mo.w)};
  }
};

// Parent motion expressed in the child frame (R, p): X m.
inline Motion toChild(const Mat3& R, const Vec3& p, const Motion& parent) {
  return {R.transpose() * parent.w, R.transpose() * (parent.v + parent.w.cross(p))};
}

// Child force expressed in the parent frame: X^* f.
inline Force toParent(const Mat3& R, const Vec3& p, const Force& child) {
  const Vec3 f = R * child.f;
  return {R * child.n + p.cross(f), f};
}

// parent += X^* child: a child's force accumulated into its parent's (the
// backward pass of every Newton-Euler recursion).
inline void addToParent(Force& parent, const Mat3& R, const Vec3& p, const Force& child) {
  const Force f = toParent(R, p, child);
  parent.n += f.n;
  parent.f += f.f;
}

// Motion cross product a x b (Featherstone eq. 2.31).
inline Motion cross(const Motion& a, const Motion& b) {
  return {a.w.cross(b.w), a.w.cross(b.v) + a.v.cross(b.w)};
}

// Force cross product a x* f (Featherstone eq. 2.32).
inline Force crossForce(const Motion& a, const Force& f) {
  return {a.w.cross(f.n) + a.v.cross(f.f), a.w.cross(f.f)};
}

// Motion cross product with a joint axis s = (e_z, 0): a x s.
inline Motion crossAxisZ(const Motion& a) {
  return {Vec3(a.w.y(), -a.w.x(), 0.0), Vec3(a.v.y(), -a.v.x(), 0.0)};
}

// A child's inertia (its frame placed at (R, p)) expressed about the parent origin.
inline Inertia toParent(const Mat3& R, const Vec3& p, const Inertia& child) {
  const Vec3 h = R * child.h;  // first moment about the child origin, parent axes
  Inertia out;
  out.m = child.m;
  out.h = h + child.m * p;
  // Parallel-axis shift of sum m_i (|r|^2 1 - r r^T) from r to r + p.
  out.I = R * child.I * R.transpose() + (2.0 * h.dot(p)) * Mat3::Identity() - h * p.transpose() -
          p * h.transpose() + child.m * (p.squaredNorm() * Mat3::Identity() - p * p.transpose());
  return out;
}

}  // namespace lwr::spatial
