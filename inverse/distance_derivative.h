#ifndef CAPFIT_INVERSE_DISTANCE_DERIVATIVE_H_
#define CAPFIT_INVERSE_DISTANCE_DERIVATIVE_H_

// The derivative of a fit's point residuals (inverse/profile_metrics.h, PointDistances) as the
// model curve moves, with the model's axial offset following its optimum: the chain rule from the
// forward solution's sensitivities (CapsuleSolver::Sensitivity) to the residuals of the fit
// (inverse/fit_residual.h).
//
// The residuals are r_k = d(s_k, c + o e_x), the distances of the samples s_k to the model
// polyline c shifted by the offset o, which minimises the arclength-weighted mean square distance
// of the profile's points p_j (ComputeProfileDistance, kRmsClosestPoint):
//   g(o, t) = sum_j w_j d_j d_j,o = 0,   d_j = d(p_j, c + t dc + o e_x),
// w_j the trapezoid weights. Along a motion c + t dc of the curve the offset moves by
//   do/dt = -g_t / g_o,   g_o = sum_j w_j (d_j,o^2 + d_j d_j,oo),   g_t = sum_j w_j (d_j,t d_j,o +
//   d_j d_j,ot),
// and dr_k/dt = r_k,t + r_k,o do/dt. The partial derivatives are central differences of the
// distances at a fixed offset, whose steps move the curve by 1e-7 R: the distance to a polyline
// is smooth away from the curve itself, its second derivative jumping where the nearest point
// passes a vertex, and their truncation and round-off stay near 1e-9 of the derivative.
// Internal to capfit_inverse.

#include <Eigen/Core>
#include <vector>

namespace capfit {
namespace fit_internal {

// The offset that makes g vanish, from Brent's `offset` (ComputeProfileDistance, to 1e-6 R): a
// minimiser by function values locates it to about sqrt(machine epsilon) at best, while the
// Jacobian below is that of the optimum itself, and a difference quotient of the residuals in a
// parameter step of 1e-4 would carry an offset error of 1e-6 R as 1e-2 R per unit. Newton's
// iteration on g(o) = 0, at most kOffsetIterations steps, each to the last 1e-13 R; Brent's
// offset when g_o is not positive there (no minimum to polish).
double OptimalOffset(const Eigen::Matrix2Xd& points, const Eigen::Matrix2Xd& curve, double offset);
inline constexpr int kOffsetIterations = 3;

// dr/dt for each sample (a row) and each motion (a column), in R per unit t: `points` fix the
// offset (the measured profile), the samples are the residuals' points
// (MeasuredProfile::Samples(), often the same), `curve` the model polyline, each of `motions` a
// derivative dc/dt of it (same size), `offset` the optimal shift at t = 0.
Eigen::MatrixXd DistanceDerivatives(const Eigen::Matrix2Xd& points, const Eigen::Matrix2Xd& samples,
                                    const Eigen::Matrix2Xd& curve,
                                    const std::vector<Eigen::Matrix2Xd>& motions, double offset);

}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_DISTANCE_DERIVATIVE_H_
