#include "inverse/population.h"

#include <algorithm>
#include <cmath>

namespace capfit {

WeightedMean InverseVarianceMean(const std::vector<double>& values,
                                 const std::vector<double>& errors) {
  WeightedMean m;
  std::vector<double> x, w;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    // An error so small that its weight overflows is no better known than a zero one.
    const double weight = 1.0 / (errors[i] * errors[i]);
    if (std::isfinite(errors[i]) && std::isfinite(weight)) {
      x.push_back(values[i]);
      w.push_back(weight);
    } else {
      ++m.left_out;
    }
  }
  m.count = static_cast<int>(x.size());
  if (x.empty()) return m;
  double sum_w = 0.0, sum_wx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) sum_w += w[i], sum_wx += w[i] * x[i];
  m.mean = x.size() == 1 ? x[0] : sum_wx / sum_w;  // one value is its own mean, to the bit
  m.error = 1.0 / std::sqrt(sum_w);
  // About the mean, not sum w x^2 - m^2 sum w: no cancellation for close values.
  double sum_wd2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) sum_wd2 += w[i] * (x[i] - m.mean) * (x[i] - m.mean);
  m.spread = std::sqrt(sum_wd2 / sum_w);
  return m;
}

Population SummarizePopulation(const std::vector<const LawFit*>& best,
                               const std::vector<FitLaw>& candidates) {
  Population p;
  p.capsules = static_cast<int>(best.size());
  std::vector<FitLaw> laws;
  const auto add = [&](FitLaw law) {
    if (std::find(laws.begin(), laws.end(), law) == laws.end()) laws.push_back(law);
  };
  for (FitLaw law : candidates) add(law);
  for (const LawFit* b : best)
    if (b) add(b->law);
  for (FitLaw law : laws) {
    LawPopulation l;
    l.law = law;
    std::vector<double> alpha, alpha_error, gs, gs_error;
    for (const LawFit* b : best)
      if (b && b->law == law) {
        ++l.wins;
        alpha.push_back(b->alpha);
        alpha_error.push_back(b->alpha_error);
        gs.push_back(b->shear_modulus);
        gs_error.push_back(b->shear_modulus_error);
      }
    l.alpha = InverseVarianceMean(alpha, alpha_error);
    l.shear_modulus = InverseVarianceMean(gs, gs_error);
    p.laws.push_back(l);
  }
  p.unfitted = static_cast<int>(std::count(best.begin(), best.end(), nullptr));
  return p;
}

}  // namespace capfit
