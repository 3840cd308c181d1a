#ifndef CAPFIT_INVERSE_FIT_BACKENDS_H_
#define CAPFIT_INVERSE_FIT_BACKENDS_H_

// The optimisers of a law fit on one FitResidual: Ceres's Levenberg-Marquardt with forward
// differences or the sensitivities' Jacobian, NLopt's DIRECT-L then BOBYQA, and the covariance of
// the parameters from the Jacobian at the optimum. Internal to capfit_inverse.

#include <ceres/problem.h>

#include <Eigen/Core>
#include <exception>
#include <memory>
#include <nlopt.hpp>
#include <string>
#include <vector>

#include "inverse/fit_residual.h"

namespace capfit {
namespace fit_internal {

// The least-squares problem of `residual` in the free parameters *x, within their bounds, with
// the Jacobian `jacobian` says.
std::unique_ptr<ceres::Problem> MakeCeresProblem(FitResidual* residual, const ParameterLayout& L,
                                                 FitJacobian jacobian, std::vector<double>* x);

// The Jacobian of the problem's residuals at its parameters (the fit's x), as the problem makes
// it (sensitivities or forward differences). False when it cannot be evaluated (a forward solve
// fails at a perturbed point, a sensitivity cannot be formed, or the fit was halted meanwhile):
// Ceres 2.1's covariance goes on with an empty Jacobian then and reads past it, hence this rather
// than ceres::Covariance.
bool ParameterJacobian(ceres::Problem* problem, Eigen::MatrixXd* jacobian);

// The covariance (J^T J)^+ of the fit's parameters from the Jacobian J of its residuals: the
// pseudo-inverse through the thin SVD J = U S V^T, V S^-2 V^T, dropping the singular values below
// kSingularCutoff of the largest (a reciprocal condition number of J^T J below 1e-14), as
// ceres::Covariance does with DENSE_SVD and null_space_rank = -1.
Eigen::MatrixXd ParameterCovariance(const Eigen::MatrixXd& J);
inline constexpr double kSingularCutoff = 1e-7;
// How many of the descending singular values s are kept: those at least kSingularCutoff s[0].
Eigen::Index KeptSingularValues(const Eigen::VectorXd& s);

// Ceres from the problem's parameters (the fit's x); true when its solution is usable. Adds its
// iterations and its time in Jacobians to *work.
bool RunCeres(ceres::Problem* problem, const FitOptions& o, const HaltCheck& halt,
              std::string* message, FitWork* work);

// opt.optimize from *x, with NLopt 2.7.1's exceptions turned back into its result codes: its C++
// API throws after it has updated *x and *value in place, on roundoff_limited (whose point is
// usually still useful) and on forced_stop among others, and that point is kept. `error` is the
// objective's stored exception (its callback force-stops rather than throw across NLopt's C
// code): rethrown here. Only out of memory propagates otherwise.
nlopt::result OptimizeKeepingPoint(nlopt::opt& opt, const std::exception_ptr& error,
                                   std::vector<double>* x, double* value);

// What a stage's NLopt result means for the fit. The positive codes are NLopt's stopping criteria
// met (stopval, ftol, xtol, maxeval, maxtime): the point is a result. roundoff_limited stopped
// on round-off after improving the point: a result too, kept and named in the message.
// forced_stop is the fit's halt (time limit, stop request) or the objective's stored exception,
// reported by the caller; failure, invalid_args and out_of_memory give no result.
struct NloptStageOutcome {
  bool usable = false;  // the stage's point is a result
  const char* name = "";  // NLopt's name of the result, for the fit's message
};
NloptStageOutcome ClassifyNloptResult(nlopt::result result);

// The global stage runs on `coarse` (the fast preset: its shapes are within 1e-3 R of the
// standard ones, docs/accuracy.md, far below what separates the global stage's samples), the
// local one on `residual`.
bool RunNlopt(FitResidual* residual, FitResidual* coarse, const MeasuredCapsule& capsule,
              const ParameterLayout& L, const FitOptions& o, const HaltCheck& halt,
              std::vector<double>* x, std::string* message);

}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_BACKENDS_H_
