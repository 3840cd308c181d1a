// Detection of a fold (turning point) of a solution branch Lx(eps) from the points a natural-
// parameter continuation converged on before it stalled (forward/capsule.cc's no_steady_state
// verdict). Near a fold at eps*, Lx ~ Lx* - c sqrt(eps* - eps) (the saddle-node normal form):
// the slope dLx/deps grows like (eps* - eps)^(-1/2), so 1/slope^2 falls linearly to zero at eps*.
// The line is fitted to the secant slopes of the last kFoldPoints points. A fold is found when
// those slopes rise, the last is already steep (kFoldSlope), and 1/slope^2 extrapolates to zero
// within kFoldReach (relative) of the last point's eps. A branch merely bending up, or a
// continuation that stalled for another reason, extrapolates to a zero far ahead, or to none.
// Unlike a threshold on the last slope alone, eps* is a property of the branch, not of the steps.
#ifndef CAPFIT_FORWARD_BRANCH_FOLD_H_
#define CAPFIT_FORWARD_BRANCH_FOLD_H_

#include <utility>
#include <vector>

namespace capfit {

struct BranchFold {
  bool found = false;
  double eps = 0.0;    // eps*, when the fit has a zero ahead
  double slope = 0.0;  // last secant slope dLx/deps (0 with fewer than two points)
};

inline constexpr int kFoldPoints = 5;
inline constexpr double kFoldReach = 0.02;
// R per unit eps. With 5, a Mooney-Rivlin capsule (Psi 0.5, alpha 3%, a/R 0.77, eps 0.375,
// standard preset) that stalled at eps = 0.304 with secants rising to 5.8 was called a fold,
// which nothing else supported; a physics verdict needs a clearly steep branch.
inline constexpr double kFoldSlope = 10.0;

// `branch`: (eps, Lx) in the order converged, eps increasing.
BranchFold FindFold(const std::vector<std::pair<double, double>>& branch);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_BRANCH_FOLD_H_
