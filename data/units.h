// The units and normalisations of every number capfit writes (stated once; docs/model.md repeats
// them for readers). Every output file carries kUnitsNote in its header or attributes.
#ifndef CAPFIT_DATA_UNITS_H_
#define CAPFIT_DATA_UNITS_H_

namespace capfit {

inline constexpr const char* kUnitsNote =
    "lengths in tube radii R; curvatures in 1/R; tensions in G_s; velocities in V = Q/(pi R^2) "
    "(U is U/V); pressure drop dp = Delta p * pi R^3 / (mu Q); tractions in mu V / R";

// The fit's own quantities (inverse/fit.h), stated next to kUnitsNote in the fit's files.
inline constexpr const char* kFitUnitsNote =
    "fit: distances, offsets, rms in R; rss in R^2; cost = 1/2 sum (d/sigma)^2 (sigma in R); "
    "alpha, eps = mu V/G_s, C, A, psi and Ks_over_Gs dimensionless; G_s in N/m; errors 1-sigma";

}  // namespace capfit

#endif  // CAPFIT_DATA_UNITS_H_
