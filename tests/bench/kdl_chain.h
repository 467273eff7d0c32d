#pragma once
// The same arm as an Orocos KDL chain (a benchmark-only peer): one segment a
// joint, Joint::RotZ with the reflected rotor inertia as KDL's joint inertia,
// tip frame Frame::DH(a, alpha, d, theta) = Rz Tz Tx Rx, link inertia about
// the COM in the tip (DH) frame; a fixed last segment carries the flange.
#include <kdl/chain.hpp>
#include <kdl/jntarray.hpp>

#include "model/lwr_parameters.h"

namespace lwr::bench {

KDL::Chain makeKdlChain(const LwrParameters& p);

inline KDL::JntArray toKdl(const Vec7& v) {
  KDL::JntArray a(kNumJoints);
  a.data = v;
  return a;
}

}  // namespace lwr::bench
