// The population of a batch of fitted capsules: how many capsules each law wins (it is their best
// law), and per law the inverse-variance weighted mean of alpha and of G_s over the capsules it
// wins. For values x_i with 1-sigma errors s_i and weights w_i = 1/s_i^2:
//   mean             m = sum w_i x_i / sum w_i
//   its error        e = 1/sqrt(sum w_i)    (the mean's standard error, were the x_i one value)
//   spread           s = sqrt( sum w_i (x_i - m)^2 / sum w_i )   (weighted standard deviation)
// The error says how well the data fix a common value, the spread how far the capsules scatter
// about it: a spread well above the error is a real scatter among the capsules. A value whose
// error is not finite or is zero (a parameter held fixed, an error not estimable) has no weight:
// it is left out of the mean and counted apart. G_s enters only where it is finite (fitted, with
// flow rate and viscosity given; NaN with per-profile eps).
// The best law of a capsule is the caller's (data/fit_io.h, BestLaw: the first converged law of
// the ranked list), so that the report and the command line agree on it.
#ifndef CAPFIT_INVERSE_POPULATION_H_
#define CAPFIT_INVERSE_POPULATION_H_

#include <limits>
#include <vector>

#include "inverse/fit.h"

namespace capfit {

struct WeightedMean {
  int count = 0;     // values in the mean
  int left_out = 0;  // finite values left out: their error not finite, zero or below 1e-154
  double mean = std::numeric_limits<double>::quiet_NaN();  // NaN when count is 0
  double error = std::numeric_limits<double>::quiet_NaN();
  double spread = std::numeric_limits<double>::quiet_NaN();  // 0 for one value
};

// The weighted mean of the finite values (errors[i] belongs to values[i]; equal sizes).
WeightedMean InverseVarianceMean(const std::vector<double>& values,
                                 const std::vector<double>& errors);

struct LawPopulation {
  FitLaw law = FitLaw::kSkalak;
  int wins = 0;                // capsules whose best law it is
  WeightedMean alpha;          // over those capsules (alpha as a fraction, not in %)
  WeightedMean shear_modulus;  // G_s in N/m, over those with a fitted G_s
};

struct Population {
  int capsules = 0;
  int unfitted = 0;                 // capsules without a converged law (no best law)
  std::vector<LawPopulation> laws;  // the candidates in their order, then other winners
};

// best[i]: capsule i's best law fit, nullptr when no law converged. `candidates` (the fitted
// laws, FitOptions::laws) are listed even when they win nothing; a winning law not among them
// (a capsule read back from an earlier run with other laws) is appended.
Population SummarizePopulation(const std::vector<const LawFit*>& best,
                               const std::vector<FitLaw>& candidates);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_POPULATION_H_
