// From a capsule folder (capsule.toml and its profile files, docs/formats.md) to the fit's view of
// the capsule (inverse/measured_capsule.h): every profile in tube units, folded to a half-profile
// ordered front pole first, with its flow condition as eps or mu V, and the capsule's a/R from the
// mean volume of its profiles (the reference paper, section 5).
//
// Per profile file: the points of all its contours are taken as pieces of one outline (a
// WebPlotDigitizer project may split an outline into datasets), mapped to tube units with the
// manifest's frame (scale R, axis, image y orientation, flow direction; profile_geometry.h),
// ordered along the contour and, for outline = "full", folded onto the half-plane (the fold's RMS
// asymmetry is kept); a half outline drawn below the axis is mirrored onto it. An outline that does not match the manifest's `outline` is an error.
//
// Flow conditions: eps is taken as given; Ca is the capillary number built on K_s instead of G_s
// (Risso et al. 2006, as the reference paper uses it: Ca = eps G_s/K_s, so Ca = eps/3 for
// K_s = 3 G_s), hence eps = Ca K_s/G_s; Q with mu gives mu V = mu Q/(pi R^2) in N/m with R in
// metres, and eps = mu V/G_s with G_s left to the fit.
//
// Size: a/R from the mean volume of the profiles (CapsuleRadius); when the manifest gives the
// capsule's radius `a`, a/R is taken from it instead, and size_spread is still the standard
// deviation of the per-profile volume radii (a check of the digitisation). sigma in R.
//
// Checks (docs/formats.md, "From the folder to tube units"), each an error naming the profile
// file, the line of the offending point where there is one, and the manifest entry: a point
// beyond the tube wall (|r| > 1.01 R); a gap in the ordered contour (an edge longer than 0.1 R
// and 4 times both its neighbours: a missing piece, e.g. a contour of the front only); a half
// outline whose ends are not both within 0.1 R of the axis (a partial contour); a half-profile
// that comes back within 0.1 R of the axis between its poles (a figure of eight, two capsules)
// or whose meridian intersects itself; a/R > 1 (the model's capsule must fit in the tube).
// With the manifest's sigma the tolerances grow by 3 sigma. Exact repeats of a point are dropped with a warning (they are
// harmless, but would weigh twice in a fit).
#ifndef CAPFIT_DATA_MEASURED_CAPSULE_IO_H_
#define CAPFIT_DATA_MEASURED_CAPSULE_IO_H_

#include <string>
#include <vector>

#include "data/manifest.h"
#include "inverse/measured_capsule.h"

namespace capfit {

// Loads the capsule folder into *out. Returns false with every problem in *errors: the folder's
// (manifest and profile files, as LoadCapsuleFolder reports them), then per profile the geometry
// that could not be made a half-profile (the error names the profile file and its manifest
// entry). An error with io = true means a file could not be read at all. *warnings (when given)
// gets what was corrected without failing (repeated points dropped).
bool LoadMeasuredCapsule(const std::string& folder, MeasuredCapsule* out,
                         std::vector<ReadError>* errors,
                         std::vector<ReadError>* warnings = nullptr);

// The same from a folder already loaded (LoadCapsuleFolder), e.g. to print it as well.
bool ToMeasuredCapsule(const CapsuleFolder& folder, MeasuredCapsule* out,
                       std::vector<ReadError>* errors, std::vector<ReadError>* warnings = nullptr);

}  // namespace capfit

#endif  // CAPFIT_DATA_MEASURED_CAPSULE_IO_H_
