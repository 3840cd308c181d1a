// The first-order shape predictor of a fit's warm solves (inverse/shape_predictor.h). Reference:
// the steady shapes themselves, solved at the predicted parameters. A first-order predictor
// built from forward differences misses the steady shape by O(delta^2) (plus the O(h delta) of
// the differences), where the nearest shape alone misses it by O(delta): halving delta divides
// the first error by about 4 and the second by about 2.
#include "inverse/shape_predictor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "forward/presets.h"

namespace capfit {
namespace {

CapsuleParameters Skalak(double alpha, double C, double eps) {
  CapsuleParameters p;
  p.law = SkalakLaw{C};
  p.alpha = alpha;
  p.size = 0.8;
  p.eps = eps;
  return p;
}

// Largest node distance between two shapes on the same nodes.
double NodeDistance(const CapsuleSolution& a, const CapsuleSolution& b) {
  return (a.nodes - b.nodes).cwiseAbs().maxCoeff();
}

TEST(ShapePredictor, IsSecondOrderAlongAForwardDifferenceSensitivity) {
  CapsuleSolverOptions so;
  ASSERT_TRUE(ApplyPreset("fast", &so, nullptr));
  so.resolution.adapt_nodes = false;  // one node map, so that nodes compare one to one
  CapsuleSolver solver(so);
  const double alpha = 0.03, C = 1.0, eps = 0.08, h = 1e-4;  // Ceres's relative step
  const CapsuleSolution base = solver.Solve(Skalak(alpha, C, eps));
  ASSERT_EQ(base.status, SolveStatus::kSteady) << base.message;
  ShapePredictor predictor;
  predictor.Add(base);
  for (const CapsuleParameters& q :
       {Skalak(alpha * (1 + h), C, eps), Skalak(alpha, C * (1 + h), eps),
        Skalak(alpha, C, eps * (1 + h))}) {
    const CapsuleSolution s = solver.Solve(q, base);
    ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
    predictor.Add(s);
  }
  double predicted_error[2], nearest_error[2];
  for (int k = 0; k < 2; ++k) {
    const double delta = 0.04 / (1 << k);  // relative, in each parameter
    const CapsuleParameters p = Skalak(alpha * (1 + delta), C * (1 - delta), eps * (1 + delta));
    const ShapeStart start = predictor.StartFor(p);
    ASSERT_TRUE(start.moved);
    EXPECT_EQ(start.predicted.eps, p.eps);
    const CapsuleSolution truth = solver.Solve(p, base);
    ASSERT_EQ(truth.status, SolveStatus::kSteady) << truth.message;
    predicted_error[k] = NodeDistance(start.predicted, truth);
    nearest_error[k] = NodeDistance(start.nearest, truth);
    // Newton from the predicted shape converges in fewer iterations than from the nearest.
    const CapsuleSolution from_prediction = solver.Solve(p, start.predicted);
    ASSERT_EQ(from_prediction.status, SolveStatus::kSteady) << from_prediction.message;
    EXPECT_LT(from_prediction.iterations, truth.iterations);
    EXPECT_LT(NodeDistance(from_prediction, truth), 1e-6);
  }
  // Measured: predicted 9.7e-5 and 2.4e-5 R (ratio 4.03), nearest 7.7e-3 and 3.8e-3 R (2.01).
  EXPECT_GT(predicted_error[0] / predicted_error[1], 3.2);
  EXPECT_LT(nearest_error[0] / nearest_error[1], 2.5);
  EXPECT_LT(predicted_error[1], 0.05 * nearest_error[1]);
}

// Shapes on other nodes do not enter the sensitivity; with no neighbour the start is the nearest
// shape itself; with none kept it is empty.
TEST(ShapePredictor, UsesOnlyNeighboursOnTheSameNodes) {
  ShapePredictor predictor;
  EXPECT_EQ(predictor.StartFor(Skalak(0.03, 1.0, 0.1)).nearest.status, SolveStatus::kNotConverged);
  CapsuleSolution a;
  a.status = SolveStatus::kSteady;
  a.parameters = Skalak(0.03, 1.0, 0.1);
  a.nodes = Eigen::Matrix2Xd::Zero(2, 5);
  CapsuleSolution b = a;
  b.parameters.alpha = 0.03 * (1 + 1e-4);
  b.nodes.array() += 1e-6;
  b.map.strength = 0.5;  // another node map
  predictor.Add(a);
  predictor.Add(b);
  ShapeStart start = predictor.StartFor(Skalak(0.031, 1.0, 0.1));
  EXPECT_FALSE(start.moved);
  b.map = a.map;
  predictor.Add(b);
  start = predictor.StartFor(Skalak(0.031, 1.0, 0.1));
  ASSERT_TRUE(start.moved);
  // Nearest is b (alpha 0.030003); the move is along alpha, 1e-6 per 3e-6 in alpha.
  EXPECT_NEAR(start.predicted.nodes(0, 0) - start.nearest.nodes(0, 0),
              1e-6 / 3e-6 * (0.031 - 0.030003), 1e-9);
  // A failed solution is not kept.
  CapsuleSolution failed = a;
  failed.status = SolveStatus::kNotConverged;
  ShapePredictor other;
  other.Add(failed);
  EXPECT_TRUE(other.empty());
}

}  // namespace
}  // namespace capfit
