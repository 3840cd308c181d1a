// Convergence orders of the boundary-element discretisation (discontinuous elements with p Gauss
// collocation nodes, Lagrange density of degree p - 1). Interpolation alone gives order p; the
// measured orders are higher (collocation at Gauss points superconverges): about 3 for p = 2 and
// 5 for p = 3 (docs/numerics.md). The assertions leave half an order of margin.
#include "forward/convergence.h"

#include <gtest/gtest.h>

namespace capfit {
namespace {

void ExpectOrderAtLeast(const std::vector<ConvergencePoint>& pts, double order, int skip) {
  const std::vector<double> orders = ObservedOrders(pts);
  for (std::size_t i = skip; i < orders.size(); ++i)
    EXPECT_GT(orders[i], order) << "refinement " << i << ": error " << pts[i].error << " -> "
                                << pts[i + 1].error;
}

// Exact reference: Happel & Brenner's drag factor at l = 0.5.
TEST(Convergence, SphericalContainerQuadraticElements) {
  ExpectOrderAtLeast(SphericalContainerConvergence({4, 8, 16, 32}, 2), 2.5, 0);
}

TEST(Convergence, SphericalContainerCubicElements) {
  ExpectOrderAtLeast(SphericalContainerConvergence({4, 8, 16}, 3), 4.5, 0);
}

// Free sphere a/R = 0.8 in the tube, reference: a 4x finer mesh of the refined boundary.
TEST(Convergence, TubeSphereRefinement) {
  ExpectOrderAtLeast(TubeSphereConvergence({6, 12, 24}), 4.5, 0);
}

TEST(Convergence, TubeWallRefinement) {
  ExpectOrderAtLeast(TubeWallConvergence({0.4, 0.2, 0.1}), 4.5, 0);
}

}  // namespace
}  // namespace capfit
