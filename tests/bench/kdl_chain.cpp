#include "tests/bench/kdl_chain.h"

#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

namespace lwr::bench {

KDL::Chain makeKdlChain(const LwrParameters& p) {
  KDL::Chain chain;
  for (int k = 0; k < kNumJoints; ++k) {
    const DhRow& dh = p.dh[k];
    const LinkInertial& li = p.links[k];
    const Mat3& I = li.inertia_com_kg_m2;
    const KDL::RigidBodyInertia inertia(
        li.mass_kg, KDL::Vector(li.com_m.x(), li.com_m.y(), li.com_m.z()),
        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    const KDL::Joint joint(KDL::Joint::RotZ, 1.0, dh.theta_offset_rad, p.rotor_inertia_kg_m2[k]);
    chain.addSegment(KDL::Segment(joint, KDL::Frame::DH(dh.a_m, dh.alpha_rad, dh.d_m, 0.0), inertia));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Vector(0, 0, p.flange_offset_m))));
  return chain;
}

}  // namespace lwr::bench
