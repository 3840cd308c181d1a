// The units and normalisations of every number capfit writes (stated once; docs/model.md repeats
// them for readers). Every output file carries kUnitsNote in its header or attributes.
#ifndef CAPFIT_DATA_UNITS_H_
#define CAPFIT_DATA_UNITS_H_

namespace capfit {

inline constexpr const char* kUnitsNote =
    "lengths in tube radii R; curvatures in 1/R; tensions in G_s; velocities in V = Q/(pi R^2) "
    "(U is U/V); pressure drop dp = Delta p * pi R^3 / (mu Q); tractions in mu V / R";

}  // namespace capfit

#endif  // CAPFIT_DATA_UNITS_H_
