// The test of a fit's final point (inverse/fit_minimum.h) on linear least squares, r(x) = A x - b,
// whose Jacobian is A exactly and whose Gauss-Newton step lands on the minimum: the analytic
// minimiser x* = A^+ b, its cost, and the step's length in standard errors, |A (x* - x)| / s, are
// the values compared with (to round-off: 1e-12 relative).
#include "inverse/fit_minimum.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <vector>

namespace capfit {
namespace fit_internal {
namespace {

struct Linear {
  Eigen::MatrixXd A{{1.0, 0.5}, {0.0, 2.0}, {1.0, -1.0}, {0.5, 0.25}};
  Eigen::VectorXd b{{1.0, 2.0, -0.5, 0.3}};
  Eigen::VectorXd Residual(const std::vector<double>& x) const {
    return A * Eigen::Vector2d(x[0], x[1]) - b;
  }
  double Cost(const std::vector<double>& x) const { return 0.5 * Residual(x).squaredNorm(); }
  Eigen::Vector2d Minimiser() const { return A.colPivHouseholderQr().solve(b); }
};

const std::vector<double> kLower{-10.0, -10.0}, kUpper{10.0, 10.0};

// Feasible everywhere, or only where x0 <= edge (beyond: the given failure).
CostAt Evaluator(const Linear& p, double edge = INFINITY,
                 EvaluationFailure beyond = EvaluationFailure::kUnderResolved,
                 int* calls = nullptr) {
  return [=, &p](const std::vector<double>& y, double* cost, EvaluationFailure* failure) {
    if (calls) ++*calls;
    if (y[0] > edge) {
      *failure = beyond;
      return false;
    }
    *cost = p.Cost(y);
    return true;
  };
}

TEST(FitMinimum, TheMinimumIsStationary) {
  const Linear p;
  const Eigen::Vector2d m = p.Minimiser();
  const std::vector<double> x{m[0], m[1]};
  int calls = 0;
  const MinimumTest t =
      TestMinimum(p.A, p.Residual(x), x, kLower, kUpper, 1.0, Evaluator(p, INFINITY, {}, &calls));
  EXPECT_EQ(t.verdict, MinimumVerdict::kStationary) << t.message;
  EXPECT_LT(t.distance, 1e-12);
  EXPECT_EQ(calls, 0);  // no evaluation needed
}

// From x = x* - (3, 0) the step is x* - x, |A (3, 0)| / s long; with s^2 = 4 that is half of it.
TEST(FitMinimum, AShortStopDescendsToTheMinimiser) {
  const Linear p;
  const Eigen::Vector2d m = p.Minimiser();
  const std::vector<double> x{m[0] - 3.0, m[1]};
  const MinimumTest t = TestMinimum(p.A, p.Residual(x), x, kLower, kUpper, 4.0, Evaluator(p));
  ASSERT_EQ(t.verdict, MinimumVerdict::kDescends) << t.message;
  const double expected = (p.A.col(0) * 3.0).norm() / 2.0;
  EXPECT_NEAR(t.distance, expected, 1e-12 * expected);
  ASSERT_EQ(t.trial.size(), 2u);
  EXPECT_NEAR(t.trial[0], m[0], 1e-12);
  EXPECT_NEAR(t.trial[1], m[1], 1e-12);
  EXPECT_NEAR(t.trial_cost, p.Cost({m[0], m[1]}), 1e-12);
}

// The minimiser lies beyond x0 = edge, where the evaluations fail; the test stops at the edge with
// the evaluator's reason, at a point tried beyond it, and says kEdge. With a variance 1e8 times
// larger the whole step is within one standard error: stationary.
TEST(FitMinimum, FailuresTowardsTheMinimumAreTheEdge) {
  const Linear p;
  const Eigen::Vector2d m = p.Minimiser();
  const double edge = m[0] - 2.0;
  const std::vector<double> x{edge - 1e-3, m[1]};
  const MinimumTest t = TestMinimum(p.A, p.Residual(x), x, kLower, kUpper, 1e-4,
                                    Evaluator(p, edge, EvaluationFailure::kUnstable));
  ASSERT_EQ(t.verdict, MinimumVerdict::kEdge) << t.message;
  EXPECT_EQ(t.failure, EvaluationFailure::kUnstable);
  EXPECT_GT(t.trial[0], edge);
  EXPECT_NE(t.message.find("unstable"), std::string::npos) << t.message;
  // The same point with a variance 1e8 times larger: the step is within one standard error.
  const MinimumTest wide = TestMinimum(p.A, p.Residual(x), x, kLower, kUpper, 1e4,
                                       Evaluator(p, edge, EvaluationFailure::kUnstable));
  EXPECT_EQ(wide.verdict, MinimumVerdict::kStationary) << wide.message;
}

// A time limit while testing decides nothing.
TEST(FitMinimum, ATimeLimitIsUndecided) {
  const Linear p;
  const Eigen::Vector2d m = p.Minimiser();
  const std::vector<double> x{m[0] - 3.0, m[1]};
  const MinimumTest t = TestMinimum(p.A, p.Residual(x), x, kLower, kUpper, 1e-4,
                                    Evaluator(p, -INFINITY, EvaluationFailure::kTimeLimit));
  EXPECT_EQ(t.verdict, MinimumVerdict::kUndecided) << t.message;
  EXPECT_EQ(t.failure, EvaluationFailure::kTimeLimit);
}

// The minimiser lies below x0's lower bound: at the bound, with the gradient pointing out of the
// box, x0 is held and the step is taken in x1 alone, to the constrained minimiser
// x1 = (a1 . (b - a0 x0)) / |a1|^2.
TEST(FitMinimum, ABoundHoldsAParameterThatWouldLeaveIt) {
  const Linear p;
  const Eigen::Vector2d m = p.Minimiser();
  const double bound = m[0] + 1.0;
  const std::vector<double> lower{bound, -10.0};
  const double x1 = p.A.col(1).dot(p.b - p.A.col(0) * bound) / p.A.col(1).squaredNorm();
  const std::vector<double> at{bound, x1};
  const MinimumTest t = TestMinimum(p.A, p.Residual(at), at, lower, kUpper, 1e-6, Evaluator(p));
  EXPECT_EQ(t.verdict, MinimumVerdict::kStationary) << t.message;
  EXPECT_LT(t.distance, 1e-6);
  // Off the constrained minimiser in x1, it descends there, x0 staying at its bound.
  const std::vector<double> off{bound, x1 + 0.5};
  const MinimumTest d = TestMinimum(p.A, p.Residual(off), off, lower, kUpper, 1e-6, Evaluator(p));
  ASSERT_EQ(d.verdict, MinimumVerdict::kDescends) << d.message;
  EXPECT_EQ(d.trial[0], bound);
  EXPECT_NEAR(d.trial[1], x1, 1e-12);
}

}  // namespace
}  // namespace fit_internal
}  // namespace capfit
