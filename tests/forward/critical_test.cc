// Critical capillary number (critical.h). The paper's table 1 values are withheld from the
// reference copy: these tests check the method and the paper's qualitative statements (section
// 4.3): eps_c is quite sensitive to pre-inflation and fairly independent of size.
#include "forward/critical.h"

#include <gtest/gtest.h>

namespace capfit {
namespace {

CriticalResult Find(double alpha, double size, int n) {
  CapsuleSolverOptions o;
  o.membrane_intervals = n;
  CapsuleParameters p;
  p.law = SkalakLaw{1.0};
  p.alpha = alpha;
  p.size = size;
  CriticalResult r = FindCriticalCapillary(o, p);
  EXPECT_EQ(r.status, SolveStatus::kSteady) << r.message;
  return r;
}

// The bracket is tight and really brackets the sign change of Cr.
TEST(Critical, BracketsTheSignChangeOfRearCurvature) {
  const CriticalResult r = Find(0.025, 0.8, 32);
  EXPECT_LE(r.eps_lo, r.eps_c);
  EXPECT_LE(r.eps_c, r.eps_hi);
  EXPECT_LT(r.eps_hi - r.eps_lo, 2e-4);
  CapsuleSolverOptions o;
  o.membrane_intervals = 32;
  CapsuleSolver solver(o);
  CapsuleParameters p;
  p.alpha = 0.025;
  p.size = 0.8;
  p.eps = r.eps_lo - 2e-3;
  EXPECT_GT(solver.Solve(p).Cr, 0.0);
  p.eps = r.eps_hi + 2e-3;
  EXPECT_LT(solver.Solve(p).Cr, 0.0);
}

// Doubling the pre-inflation from 2.5% to 5% doubles eps_c (measured 0.0453 -> 0.0916 at
// a/R = 0.9, standard preset), while a/R 0.9 -> 0.8 changes it by less than 20% (0.0916 ->
// 0.0949 at 5%).
TEST(Critical, SensitiveToPreInflationNotToSize) {
  const double base = Find(0.05, 0.9, 48).eps_c;
  EXPECT_LT(Find(0.025, 0.9, 48).eps_c, base / 1.8);
  EXPECT_NEAR(Find(0.05, 0.8, 48).eps_c, base, 0.2 * base);
}

// Without pre-inflation the slug's rear is compressed (paper section 4.1) and the slug is lost by
// buckling, not by a smooth change of sign of Cr: the largest growth rate of the branch from the
// sphere at a/R = 0.8 is -4.517 at eps = 0.002 and +4.407 at 0.0025 at N = 48, 64 and 96 (four
// digits alike: a resolved instability), so the onset lies in (0.002, 0.0025); N = 32 finds 0.0024.
TEST(Critical, UnstressedSlugIsLostByBuckling) {
  const CriticalResult r = Find(0.0, 0.8, 32);
  EXPECT_EQ(r.transition, SlugLoss::kBuckling);
  EXPECT_GT(r.eps_c, 0.002);
  EXPECT_LT(r.eps_c, 0.0025);
}

// A capsule as wide as the tube without pre-inflation, started pre-inflated (capsule.h,
// max_start_radius). The paper finds it convex at eps = 0.012 (figure 6a) and concave at 0.06
// (figure 6b); its rear inverts at eps_c = 0.0204 at N = 32 (0.0209 with the fast preset's
// coarser wall), 0.0203 at N = 48 and 64 (docs/accuracy.md).
TEST(Critical, TubeWideUnstressedCapsuleIsASlugAtWeakFlow) {
  const CriticalResult r = Find(0.0, 1.0, 32);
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
  o.membrane_intervals = 32;
  CapsuleParameters p;
  p.alpha = 0.0;
  p.size = 0.9;
  const CriticalResult r = FindCriticalCapillary(o, p);
  EXPECT_EQ(r.status, SolveStatus::kNotConverged);
  EXPECT_NE(r.message.find("jumps"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace capfit
