// Critical capillary number (critical.h). The paper's table 1 values are withheld from the
// reference copy: these tests check the method and the paper's qualitative statements (section
// 4.3): eps_c is quite sensitive to pre-inflation and fairly independent of size. The tube-wide
// and branch-jump cases, tens of seconds each, are in critical_extremes_test.cc (label slow).
#include "forward/critical.h"

#include <gtest/gtest.h>

#include "tests/forward/capsule_test_support.h"

namespace capfit {
namespace {

using test_support::FindCritical;

// The bracket is tight and really brackets the sign change of Cr.
TEST(Critical, BracketsTheSignChangeOfRearCurvature) {
  const CriticalResult r = FindCritical(0.025, 0.8, 32);
  EXPECT_LE(r.eps_lo, r.eps_c);
  EXPECT_LE(r.eps_c, r.eps_hi);
  EXPECT_LT(r.eps_hi - r.eps_lo, 2e-4);
  CapsuleSolverOptions o;
  o.resolution.membrane_intervals = 32;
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
  const double base = FindCritical(0.05, 0.9, 48).eps_c;
  EXPECT_LT(FindCritical(0.025, 0.9, 48).eps_c, base / 1.8);
  EXPECT_NEAR(FindCritical(0.05, 0.8, 48).eps_c, base, 0.2 * base);
}

// Without pre-inflation the slug's rear is compressed (paper section 4.1) and the slug is lost by
// buckling, not by a smooth change of sign of Cr: the largest growth rate of the branch from the
// sphere at a/R = 0.8 is -4.517 at eps = 0.002 and +4.407 at 0.0025 at N = 48, 64 and 96 (four
// digits alike: a resolved instability), so the onset lies in (0.002, 0.0025); N = 32 finds 0.0024.
TEST(Critical, UnstressedSlugIsLostByBuckling) {
  const CriticalResult r = FindCritical(0.0, 0.8, 32);
  EXPECT_EQ(r.transition, SlugLoss::kBuckling);
  EXPECT_GT(r.eps_c, 0.002);
  EXPECT_LT(r.eps_c, 0.0025);
}

}  // namespace
}  // namespace capfit
