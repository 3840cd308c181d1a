// Critical capillary number (critical.h) where the search is long: a capsule as wide as the tube
// without pre-inflation, and a buckling onset past which the continuation jumps between branches
// (label slow, docs/testing.md; the quick cases are in critical_test.cc).
#include "forward/critical.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/forward/capsule_test_support.h"

namespace capfit {
namespace {

using test_support::FindCritical;

// A capsule as wide as the tube without pre-inflation, started pre-inflated (capsule.h,
// continuation.max_start_radius). The paper finds it convex at eps = 0.012 (figure 6a) and
// concave at 0.06 (figure 6b); its rear inverts at eps_c = 0.0204 at N = 32 (0.0209 with the
// fast preset's coarser wall), 0.0203 at N = 48 and 64 (docs/accuracy.md).
TEST(Critical, TubeWideUnstressedCapsuleIsASlugAtWeakFlow) {
  const CriticalResult r = FindCritical(0.0, 1.0, 32);
  EXPECT_EQ(r.transition, SlugLoss::kRearInversion);
  EXPECT_GT(r.eps_lo, 0.012);
  EXPECT_LT(r.eps_hi, 0.06);
  EXPECT_NEAR(r.eps_c, 0.0204, 3e-4);
}

// Past the buckling onset at a/R 0.9 the N = 32 continuation slides onto the second branch
// without the growth rate passing through zero (-1.59 and -1.63 V/R at the final bracket's
// ends, where a crossing at the slope from the slug below allows about 0.7): the bracket is
// refused, not reported. N = 48 and 64 find the onset at 0.00138 (docs/accuracy.md).
TEST(Critical, JumpBetweenBranchesIsNotAnOnset) {
  CapsuleSolverOptions o;
  o.resolution.membrane_intervals = 32;
  CapsuleParameters p;
  p.alpha = 0.0;
  p.size = 0.9;
  const CriticalResult r = FindCriticalCapillary(o, p);
  EXPECT_EQ(r.status, SolveStatus::kNotConverged);
  EXPECT_NE(r.message.find("jumps"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace capfit
