// A measured capsule as the fit sees it: its digitised half-profiles in tube units (lengths in
// R, the axis at r = 0, flow towards +x, each profile ordered from the front pole to the rear
// pole as forward/capsule.h orders its nodes), each with its flow condition, and the capsule's
// radius recovered from the profiles' volumes (the reference paper, section 5). Plain data: the
// readers and the manifest (data/) fill it; the fit (fit.h) reads it.
#ifndef CAPFIT_INVERSE_MEASURED_CAPSULE_H_
#define CAPFIT_INVERSE_MEASURED_CAPSULE_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace capfit {

struct MeasuredProfile {
  std::string name;         // the profile file, as the manifest names it
  Eigen::Matrix2Xd points;  // half-profile (x, r) in R, front pole first
  // A full outline's measured points at (x, |r|) in R: its upper half, then its mirrored lower
  // half, each front pole first; empty for a half outline, whose points are `points`. The fit's
  // point residuals are these (Samples()); `points`, a full outline's two halves averaged, gives
  // the descriptors, the model's offset and the area metric, which need one ordered polyline.
  Eigen::Matrix2Xd samples;
  // Flow condition: a known capillary number mu V/G_s, or the mean velocity V = Q/(pi R^2) in m/s
  // times the viscosity mu in Pa s (then eps = mu V / G_s with G_s fitted); NaN when not given.
  double eps = std::numeric_limits<double>::quiet_NaN();
  double mu_V = std::numeric_limits<double>::quiet_NaN();  // mu Q/(pi R^2), in N/m
  double fold_rms = 0.0;    // disagreement of the two halves of a full outline, in R
  // The size of the loops of `points` that are the noise's (the loader's noise scale, in R): they
  // are not self-crossings (IsSimpleMeridian, ProfileDistanceOptions::crossing_scale).
  double crossing_scale = 0.0;

  const Eigen::Matrix2Xd& Samples() const { return samples.cols() > 0 ? samples : points; }
};

struct MeasuredCapsule {
  std::string id, source;
  std::vector<MeasuredProfile> profiles;
  double size = std::numeric_limits<double>::quiet_NaN();         // a/R from the mean volume
  double size_spread = std::numeric_limits<double>::quiet_NaN();  // std of the per-profile a/R
  double sigma = std::numeric_limits<double>::quiet_NaN();        // digitisation error in R
  double Ks_over_Gs = std::numeric_limits<double>::quiet_NaN();   // if the manifest gives it
};

}  // namespace capfit

#endif  // CAPFIT_INVERSE_MEASURED_CAPSULE_H_
