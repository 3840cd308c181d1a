#ifndef CAPFIT_INVERSE_FIT_START_H_
#define CAPFIT_INVERSE_FIT_START_H_

// Where a law fit starts (inverse/fit.h): the best point of a shape atlas (inverse/atlas.h) over
// the free parameters, when one of the law is given, and the other starts tried when that point
// has no steady shape at some profile (FitOptions::starts). Internal to capfit_inverse.

#include <string>
#include <vector>

#include "inverse/fit_layout.h"

namespace capfit {
namespace fit_internal {

// The atlas's global stage (FitOptions::atlases): the cost of the interpolated atlas shapes on
// a lattice over the free parameters (the atlas's nodes and cell mid-points on the alpha and
// law-parameter axes; G_s from the median profile's mu V over the eps nodes and mid-points),
// within their bounds. True with *x the best point; false when the atlas cannot be used, *note
// saying why either way.
bool AtlasStart(const MeasuredCapsule& c, FitLaw law, const ParameterLayout& L, const FitOptions& o,
                double sigma, std::vector<double>* x, std::string* note);

// Up to `count` other starts for a law fit whose start x (free parameters) has no steady shape
// at some profile. Each moves some of the free parameters to a value where the membrane is
// stiffer, so that its steady branch reaches further in eps: the law parameter to its
// strain-hardening end (Sk C = 5, ES A = 10, MR psi = 0), alpha to 8% or to its upper bound
// (pre-stress), a shared G_s to three times the start's (each profile's eps a third). Each value
// is clamped to its bounds; the starts that move least come first (the sum of the levels moved,
// alpha's upper bound counting two), none equals x, and the stiffest of them all (every move at
// its last level) is always the last.
std::vector<std::vector<double>> OtherStarts(FitLaw law, const ParameterLayout& L,
                                             const std::vector<double>& x, int count);

// "psi 0.5, alpha 0.03": the free parameters of x other than eps (those the start search moves).
std::string DescribeStart(const ParameterLayout& L, const std::vector<double>& x);

}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_START_H_
