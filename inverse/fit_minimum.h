#ifndef CAPFIT_INVERSE_FIT_MINIMUM_H_
#define CAPFIT_INVERSE_FIT_MINIMUM_H_

// Whether the point where a least-squares fit ended is a minimum of its cost 1/2 |r|^2, or the
// edge of the parameters at which the forward solves succeed. A fit's optimiser treats a failed
// forward solve as an infeasible point and shortens its step; where the cost still falls beyond
// such points, Ceres shrinks its trust region until its parameter tolerance is met and reports
// convergence at a point that is no minimum (MR on data/examples/sk_c1_a095 at the fast preset:
// 67 of 116 evaluations under-resolved; docs/results.md, "Where a fit ends").
//
// The test is the Gauss-Newton step from the final point x, projected on the bounds: with the
// Jacobian J of the residuals r at x, the parameters at a bound whose gradient J^T r points out of
// the box held, and delta = -J_F^+ r on the others (the pseudo-inverse with the covariance's
// cut-off, fit_backends.h). Its length in standard errors is
//   d = sqrt(delta^T J^T J delta / s^2),
// the distance to the minimum of the cost's quadratic model in the metric of an error ellipsoid.
// s^2 is the larger of the reported covariance's scale (1 with sigma known) and the residual
// variance 2 cost / (n - k) (TestScale): a law that does not fit the data is determined by its
// misfit rather than by sigma, and d^2 is then the AIC the step is predicted to gain,
// n ln(cost / (cost - decrease)) to first order.
//   d <= kStationaryDistance: stationary, the minimum is within its own error of x.
//   Else the points x + t delta are evaluated, t from the largest step within the bounds down by
//   halves while t d > kStationaryDistance:
//     a lower cost: kDescends (the optimiser stopped short; the fit goes on from there);
//     else, if a solve failed at one of them: kEdge (the cost falls towards parameters where the
//       forward solves do not succeed, within two standard errors of x);
//     else (the cost rises along the step, where the quadratic model does not hold): stationary.
//   A time limit or a stop while testing: kUndecided.
// Internal to capfit_inverse.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "inverse/fit.h"
#include "inverse/fit_layout.h"
#include "inverse/fit_residual.h"

namespace capfit {
namespace fit_internal {

enum class MinimumVerdict { kStationary, kDescends, kEdge, kUndecided };

struct MinimumTest {
  MinimumVerdict verdict = MinimumVerdict::kUndecided;
  double distance = std::numeric_limits<double>::quiet_NaN();  // d, in standard errors
  std::vector<double> trial;  // kDescends: the better point; kEdge: the nearest failed one
  double trial_cost = std::numeric_limits<double>::quiet_NaN();  // kDescends
  EvaluationFailure failure = EvaluationFailure::kNotConverged;  // kEdge, kUndecided: why
  std::string message;  // what was found, for the fit's message
};

inline constexpr double kStationaryDistance = 1.0;
// How often a fit goes on from a kDescends point before it is reported not_converged.
inline constexpr int kMinimumRestarts = 2;

// One residual evaluation for the test: true with *cost = 1/2 |r(y)|^2, or false with *failure.
using CostAt =
    std::function<bool(const std::vector<double>& y, double* cost, EvaluationFailure* failure)>;

// J: the Jacobian of r at x (one column per free parameter); lower, upper: the bounds;
// variance_scale: s^2 above.
MinimumTest TestMinimum(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                        const std::vector<double>& x, const std::vector<double>& lower,
                        const std::vector<double>& upper, double variance_scale,
                        const CostAt& cost_at);

// The test at the fit's final free parameters x, with its residual's evaluations (which move its
// warm starts: the caller has taken the profiles at x before) and the layout's bounds.
MinimumTest TestMinimum(FitResidual* residual, const ParameterLayout& L,
                        const std::vector<double>& x, const std::vector<double>& r,
                        const Eigen::MatrixXd& J, double variance_scale);

// The scale of the reported covariance: 1 with the capsule's sigma known, else the residual
// variance 2 cost / (n - k) of the residuals r (in units of the sigma = 1 R used then), k free
// parameters.
double VarianceScale(const MeasuredCapsule& capsule, const Eigen::VectorXd& r, int k);
// s^2 of the test: the larger of VarianceScale and the residual variance.
double TestScale(const MeasuredCapsule& capsule, const Eigen::VectorXd& r, int k);

}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_MINIMUM_H_
