// computeAllTerms shares passes between kernels; it must give what each
// kernel (verified on its own against Simbody and finite differences) gives.
#include <gtest/gtest.h>

#include "model/all_terms.h"
#include "model/coriolis.h"
#include "model/crba.h"
#include "model/gravity.h"
#include "model/jacobian.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

TEST(AllTerms, EqualsTheIndividualKernels) {
  const Model model = buildModel(test::defaultParams());
  Data all, one;
  test::StateSampler sampler(test::defaultParams());
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    computeAllTerms(model, all, s.q, s.qd);
    ASSERT_TRUE(test::nearNormwise(all.M, crba(model, one, s.q), 1e-13));
    ASSERT_TRUE(test::nearNormwise(all.g, computeGravity(model, one, s.q), 1e-13));
    ASSERT_TRUE(test::nearNormwise(all.Cqd, coriolisTimesVector(model, one, s.q, s.qd, s.qd), 1e-13));
    ASSERT_TRUE(test::nearNormwise(all.CTqd, coriolisTransposeTimesVelocity(model, one, s.q, s.qd), 1e-13));
    ASSERT_TRUE(test::nearNormwise(all.J, flangeJacobian(model, one, s.q), 1e-13));
    ASSERT_TRUE(test::nearNormwise(all.Jdot_qd, flangeJacobianDotTimesVelocity(model, one, s.q, s.qd), 1e-13));
  }
}

}  // namespace
}  // namespace lwr
