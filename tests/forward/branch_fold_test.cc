#include "forward/branch_fold.h"

#include <gtest/gtest.h>

#include <cmath>

namespace capfit {
namespace {

// The saddle-node normal form Lx = 2 - 0.5 sqrt(eps* - eps), eps* = 0.15, sampled as a halving
// continuation approaches it (distances 0.01 / 2^k). For geometric spacing the secant slopes
// satisfy 1/s^2 = const * (eps* - midpoint) exactly, so eps* is recovered to rounding (1e-12).
TEST(BranchFold, FindsTheFoldOfTheNormalForm) {
  const double eps_star = 0.15;
  std::vector<std::pair<double, double>> branch;
  for (int k = 0; k <= 6; ++k) {
    const double d = 0.01 / std::pow(2.0, k);
    branch.emplace_back(eps_star - d, 2.0 - 0.5 * std::sqrt(d));
  }
  const BranchFold fold = FindFold(branch);
  EXPECT_TRUE(fold.found);
  EXPECT_NEAR(fold.eps, eps_star, 1e-12);
  EXPECT_GT(fold.slope, kFoldSlope);
}

// A healthy branch bending up (Lx = 1.6 + 2 eps + 40 eps^2, slope 14 at eps = 0.15) that the
// continuation left for another reason: its 1/slope^2 line reaches zero far beyond the last point.
TEST(BranchFold, BranchBendingUpIsNoFold) {
  std::vector<std::pair<double, double>> branch;
  for (int k = 0; k <= 5; ++k) {
    const double eps = 0.1 + 0.01 * k;
    branch.emplace_back(eps, 1.6 + 2.0 * eps + 40.0 * eps * eps);
  }
  const BranchFold fold = FindFold(branch);
  EXPECT_FALSE(fold.found) << "eps* = " << fold.eps;
  EXPECT_GT(fold.slope, kFoldSlope);  // rejected by the reach, not by the slope
}

// Falling or flat slopes, and too short a branch, say nothing.
TEST(BranchFold, NeedsRisingSteepSlopesOnEnoughPoints) {
  const double eps_star = 0.15;
  std::vector<std::pair<double, double>> fold_branch;
  for (int k = 0; k < kFoldPoints - 1; ++k) {
    const double d = 0.01 / std::pow(2.0, k);
    fold_branch.emplace_back(eps_star - d, 2.0 - 0.5 * std::sqrt(d));
  }
  EXPECT_FALSE(FindFold(fold_branch).found);  // one point short
  std::vector<std::pair<double, double>> flat;
  for (int k = 0; k <= 5; ++k) flat.emplace_back(0.1 + 0.001 * k, 1.6 + 0.5 * std::sqrt(0.001 * k + 1e-4));
  EXPECT_FALSE(FindFold(flat).found);  // slopes fall
}

}  // namespace
}  // namespace capfit
