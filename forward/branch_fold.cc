#include "forward/branch_fold.h"

#include <Eigen/Dense>

namespace capfit {

BranchFold FindFold(const std::vector<std::pair<double, double>>& branch) {
  BranchFold fold;
  const int n = static_cast<int>(branch.size());
  if (n >= 2)
    fold.slope = (branch[n - 1].second - branch[n - 2].second) /
                 (branch[n - 1].first - branch[n - 2].first);
  if (n < kFoldPoints) return fold;
  Eigen::MatrixXd A(kFoldPoints - 1, 2);
  Eigen::VectorXd y(kFoldPoints - 1);
  double previous = 0.0;
  for (int k = 0; k < kFoldPoints - 1; ++k) {
    const auto& [e0, L0] = branch[n - kFoldPoints + k];
    const auto& [e1, L1] = branch[n - kFoldPoints + k + 1];
    if (!(e1 > e0)) return fold;
    const double slope = (L1 - L0) / (e1 - e0);
    if (!(slope > previous)) return fold;
    previous = slope;
    A(k, 0) = 1.0;
    A(k, 1) = 0.5 * (e0 + e1);
    y[k] = 1.0 / (slope * slope);
  }
  const Eigen::Vector2d c = A.colPivHouseholderQr().solve(y);
  const double eps_last = branch.back().first;
  if (!(c[1] < 0.0) || previous < kFoldSlope) return fold;
  fold.eps = -c[0] / c[1];
  fold.found = fold.eps <= eps_last * (1.0 + kFoldReach);
  return fold;
}

}  // namespace capfit
