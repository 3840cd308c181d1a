#ifndef CAPFIT_INVERSE_FIT_LAYOUT_H_
#define CAPFIT_INVERSE_FIT_LAYOUT_H_

// The parameters of one law fit (inverse/fit.h): alpha, the law parameter, then the flow
// strength, as one shared G_s (eps_i = mu V_i / G_s, the paper's eps = mu Q / (pi R^2 G_s)) or
// one eps per profile, and which of them the optimisers move. Internal to capfit_inverse.

#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "forward/membrane_law.h"
#include "inverse/fit.h"
#include "inverse/measured_capsule.h"

namespace capfit {
namespace fit_internal {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kCurvePoints = 400;  // model polyline: chord sag below 1e-5 R at a/R ~ 1

inline double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// How the flow strength enters: known eps per profile, one G_s for the capsule, or free eps.
enum class FlowMode { kKnownEps, kSharedModulus, kFreeEps };

// The full parameter list of one law fit (alpha, law parameter, then G_s or one eps per profile)
// and which of them are free; the optimisers see only the free ones.
struct ParameterLayout {
  std::vector<std::string> names;
  std::vector<FitParameter> specs;
  std::vector<int> free;  // indices into names/specs
  int law_index = -1, modulus_index = -1, first_eps = -1;
  FlowMode flow = FlowMode::kKnownEps;

  std::vector<double> Full(const double* x) const {
    std::vector<double> all(specs.size());
    for (size_t i = 0; i < specs.size(); ++i) all[i] = specs[i].initial;
    for (size_t k = 0; k < free.size(); ++k) all[free[k]] = x[k];
    return all;
  }
  // Profile i's eps at the full parameter vector `all`: from the shared G_s, or its own.
  double Eps(const MeasuredCapsule& c, const std::vector<double>& all, size_t i) const {
    if (modulus_index >= 0) return c.profiles[i].mu_V / all[modulus_index];
    return all[first_eps + i];
  }
};

// The median of the profiles' mu V (each profile's eps times G_s).
double MedianMuV(const MeasuredCapsule& c);

ParameterLayout MakeLayout(const MeasuredCapsule& c, FitLaw law, const FitOptions& o);

}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_LAYOUT_H_
