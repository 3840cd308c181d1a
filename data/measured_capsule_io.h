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
// entry). An error with io = true means a file could not be read at all.
bool LoadMeasuredCapsule(const std::string& folder, MeasuredCapsule* out,
                         std::vector<ReadError>* errors);

// The same from a folder already loaded (LoadCapsuleFolder), e.g. to print it as well.
bool ToMeasuredCapsule(const CapsuleFolder& folder, MeasuredCapsule* out,
                       std::vector<ReadError>* errors);

}  // namespace capfit

#endif  // CAPFIT_DATA_MEASURED_CAPSULE_IO_H_
