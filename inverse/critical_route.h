// Pre-inflation from the slug-to-parachute transition (the reference paper's Table 1 method),
// beside the full fit: when a capsule's profiles, in order of flow strength, turn from a convex
// rear (Cr > 0) to a concave one (Cr < 0), the critical capillary number lies between the last
// slug's eps and the first parachute's, eps_slug < eps_c < eps_parachute. eps_c increases with
// alpha (pre-inflation delays the parachute), so tabulating eps_c(alpha) with the forward model
// (forward/critical.h) for the capsule's size and law, and inverting it by linear interpolation,
// bounds alpha:  alpha(eps_slug) < alpha < alpha(eps_parachute).
// Cr of a measured profile is the rear-pole fit of profile_metrics.h; a noisy profile near the
// transition can have the wrong sign, so the result is a bracket, not a point estimate.
#ifndef CAPFIT_INVERSE_CRITICAL_ROUTE_H_
#define CAPFIT_INVERSE_CRITICAL_ROUTE_H_

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "forward/membrane_law.h"
#include "inverse/measured_capsule.h"

namespace capfit {

struct CriticalRouteOptions {
  std::vector<double> alphas = {0.01, 0.025, 0.05, 0.1, 0.15};  // the eps_c(alpha) table
  std::string preset = "fast";
  std::function<bool()> stop;  // CapsuleSolverOptions::stop of its solves; when true: kFailed
  bool IsValid(std::string* error) const;
};

struct CriticalRouteResult {
  enum class Status { kEstimated, kNoTransition, kFailed };
  Status status = Status::kNoTransition;
  std::string message;
  double eps_slug = std::numeric_limits<double>::quiet_NaN();       // largest eps with Cr > 0
  double eps_parachute = std::numeric_limits<double>::quiet_NaN();  // smallest with Cr < 0
  // The alpha bracket. Where the measured eps lie outside the table, the bounds it still gives:
  // 0 below it, its last alpha as a lower bound above it, and NaN (unbounded) for an upper bound
  // above it.
  double alpha_low = std::numeric_limits<double>::quiet_NaN();
  double alpha_high = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd alphas, eps_c;  // the table actually computed
  std::string preset;             // the resolution its solves used (CriticalRouteOptions::preset)
  double wall_seconds = 0.0;
};
const char* ToString(CriticalRouteResult::Status status);  // "estimated", "no_transition", "failed"
bool ParseCriticalRouteStatus(const std::string& name, CriticalRouteResult::Status* status);

// eps[i] is the flow strength of capsule.profiles[i] (given, or from the fit).
CriticalRouteResult EstimateAlphaFromTransition(const MeasuredCapsule& capsule,
                                                const std::vector<double>& eps,
                                                const MembraneLaw& law,
                                                const CriticalRouteOptions& options = {});

}  // namespace capfit

#endif  // CAPFIT_INVERSE_CRITICAL_ROUTE_H_
