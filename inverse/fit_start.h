#ifndef CAPFIT_INVERSE_FIT_START_H_
#define CAPFIT_INVERSE_FIT_START_H_

// Where a law fit starts (inverse/fit.h): the best point of a shape atlas (inverse/atlas.h) over
// the free parameters, when one of the law is given. Internal to capfit_inverse.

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

}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_START_H_
