// Geometry of digitised capsule profiles: from raw contour points in file units to a half-profile
// in tube units, and the volume and equivalent radius it implies (Lefebvre & Barthes-Biesel 2007,
// section 5: "from each deformed profile we calculate the volume and use the mean of the
// calculated volumes to determine the radius a").
//
// Conventions (those of CapsuleSolution::nodes): lengths in tube radii R, the tube axis is r = 0,
// flow towards +x. A half-profile is an ordered polyline (x, r), r >= 0, in the meridian
// half-plane, from the front pole (downstream, largest x) round to the rear pole. A full outline
// has points on both sides of the axis (signed r); it is folded onto the half-plane.
//
// Frame: x = s_flow X/scale, r = (Y - Y_axis)/scale, or (Y_axis - Y)/scale when Y points down
// (image files), s_flow = +-1 the flow direction in the file. No x origin: the capsule's axial
// position in the picture is arbitrary, and the metrics (profile_metrics.h) optimise it.
//
// Ordering: points in arbitrary order are put in contour order first (contour_order.h).
//
// Fold: the outline is split at its two axis crossings into an upper half and a mirrored lower
// half, each resampled by arc length to the same number of points and matched by the normalised
// arc-length parameter; the half-profile is their mean, and their distance at matched points
// (RMS and maximum, in R) measures the outline's asymmetry about the axis. Pixel noise at a pole
// makes a dense contour cross the axis several times: a run of points on one side that never
// gets farther than noise_scale from the axis joins the side around it (header of SplitAtAxis in
// the source). The measured points of both halves, the lower one mirrored, are kept as they are
// (HalfProfileResult::samples): they, not the mean, are the fit's data.
//
// Resampling: x(s) and r(s) through every point by GSL natural cubic splines in the cumulative
// chord length s, sampled at n equal steps of s. An end on the axis is a pole of a symmetric
// meridian: the spline runs on through the profile mirrored about the axis, so that the natural
// end condition (x'' = 0, wrong at a pole) acts a profile away from it; the interpolation error
// is then O(h^4) up to the poles. Ends off the axis keep the natural condition (O(h^2) there).
//
// Volume of revolution of the meridian region bounded by the half-profile and the axis:
//   V = pi |closed integral of r^2 dx|       (Green's theorem for the region; Pappus)
// The axis segment and the drops from off-axis end points to the axis have r = 0 or dx = 0 and
// add nothing; the form holds where x is not monotone along the contour (parachutes). On the
// polyline, r is linear on each segment and the integral is exact:
//   integral over a segment = (x1 - x0)(r0^2 + r0 r1 + r1^2)/3,
// i.e. V is the exact volume of the stack of conical frusta; for points on a smooth curve with
// spacing h the error is O(h^2) (observed order 2.00, tests/inverse/profile_geometry_test.cc).
// Equivalent radius a = (3 V/(4 pi))^(1/3); a capsule's a from the mean volume of its profiles.
#ifndef CAPFIT_INVERSE_PROFILE_GEOMETRY_H_
#define CAPFIT_INVERSE_PROFILE_GEOMETRY_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "inverse/profile_status.h"

namespace capfit {

// Digitised coordinates (X, Y) in file units (pixels, micrometres) to tube units.
struct FrameTransform {
  double scale = 1.0;      // file units per tube radius R
  double axis_y = 0.0;     // Y of the tube axis, file units
  bool y_down = false;     // image convention: Y grows downwards
  int flow_direction = 1;  // +1: the flow goes towards +X in the file, -1: towards -X

  bool IsValid(std::string* error) const;
};

// Raw points (any order) to (x, r_signed) in R: r_signed > 0 on the upper side of the axis in the
// picture. An invalid transform leaves *out empty and returns kInvalidOptions.
ProfileStatus ToTubeFrame(const Eigen::Matrix2Xd& raw, const FrameTransform& frame,
                          Eigen::Matrix2Xd* out, std::string* message);

// Checks shared by every kernel: at least 3 points, not all the same, all finite, not all on the
// axis.
ProfileStatus CheckProfilePoints(const Eigen::Matrix2Xd& points, std::string* message);

// A full outline when the points reach below the axis by more than fraction * (largest r).
bool IsFullOutline(const Eigen::Matrix2Xd& points, double fraction);

// Front pole first: reversed when the first point has a smaller x than the last.
Eigen::Matrix2Xd OrientFrontFirst(const Eigen::Matrix2Xd& half_profile);

// The closed meridian polygon: the half-profile's points, then (x_last, 0) and (x_first, 0) for
// ends off the axis (the closing edge back to the first point is implied).
Eigen::Matrix2Xd MeridianPolygon(const Eigen::Matrix2Xd& half_profile);

// Is the meridian polygon (the half-profile, the drops of its ends to the axis and the axis
// segment) free of self-intersections? O(n^2) segment tests. scale > 0 ignores crossings at that
// scale and below (loops of noisy points): the profile is first thinned to points at least scale
// apart along it, its ends kept, and that polyline is tested.
bool IsSimpleMeridian(const Eigen::Matrix2Xd& half_profile, double scale = 0.0);

struct ResampledProfile {
  ProfileStatus status = ProfileStatus::kTooFewPoints;
  std::string message;
  Eigen::Matrix2Xd points;
};

// n >= 2 points at equal arc-length steps along the ordered polyline (end points kept; repeated
// consecutive points dropped first).
ResampledProfile ResampleByArcLength(const Eigen::Matrix2Xd& polyline, int n);

struct HalfProfileOptions {
  bool reorder = true;                 // order the points along the contour; false: keep their order
  double full_outline_fraction = 0.25; // see IsFullOutline; noise below the axis stays below this
  int resample_points = 0;             // > 0: resample the half-profile by arc length to this many
                                       // points; a fold uses it, else the larger half's count
  double gap_ratio = 4.0;              // an edge this many times longer than both its neighbours
                                       // is a gap (see HalfProfileResult::gap_length)
  double noise_scale = 0.0;            // a full outline's excursions across the axis that stay
                                       // within this distance of it are noise, in R (Fold above)

  bool IsValid(std::string* error) const;
};

struct HalfProfileResult {
  ProfileStatus status = ProfileStatus::kTooFewPoints;
  std::string message;
  Eigen::Matrix2Xd profile;  // front pole first, r >= 0, in R
  // The input's points at (x, |r|), in contour order: a half outline's are the profile itself
  // (before resampling), a full outline's are its upper half then its mirrored lower half, each
  // front pole first, without the interpolated axis crossings.
  Eigen::Matrix2Xd samples;
  bool folded = false;       // the input was a full outline
  double fold_rms = 0.0;     // RMS distance of the upper and mirrored lower halves, in R
  double fold_max = 0.0;     // their largest distance, in R
  // A missing piece of the contour shows as a gap: the longest edge of the ordered points (for a
  // full outline, its closing edge included) that is gap_ratio times longer than each of its
  // neighbouring edges, in R, and its end points (columns of the input); 0 and -1 when none.
  double gap_length = 0.0;
  int gap_from = -1, gap_to = -1;
};

// Points in tube units (ToTubeFrame), any order, half-profile or full outline, to an oriented
// half-profile. A half-profile's small negative r (digitisation noise at the poles) is set to 0.
HalfProfileResult MakeHalfProfile(const Eigen::Matrix2Xd& points,
                                  const HalfProfileOptions& options = {});

struct VolumeResult {
  ProfileStatus status = ProfileStatus::kTooFewPoints;
  std::string message;
  double volume = std::numeric_limits<double>::quiet_NaN();  // in R^3
  double radius = std::numeric_limits<double>::quiet_NaN();  // (3 V/(4 pi))^(1/3), in R
};

// Exact volume of revolution of the polyline's meridian region (header comment). A polygon that
// crosses itself is refused (kNotSimple), crossings at crossing_scale and below excepted
// (IsSimpleMeridian): a noisy profile's loops change the volume by their area, at the noise's
// scale.
VolumeResult MeridianVolume(const Eigen::Matrix2Xd& half_profile, double crossing_scale = 0.0);

struct CapsuleRadiusResult {
  ProfileStatus status = ProfileStatus::kTooFewPoints;
  std::string message;
  Eigen::VectorXd volumes;  // per profile, R^3
  Eigen::VectorXd radii;    // per profile, R
  double mean_volume = std::numeric_limits<double>::quiet_NaN();
  double radius = std::numeric_limits<double>::quiet_NaN();  // a from the mean volume
  double radius_std = 0.0;             // sample standard deviation of the per-profile radii
  double radius_relative_range = 0.0;  // (max - min of the per-profile radii)/radius
};

// One capsule seen in several profiles (its volume is conserved): a from the mean volume. Fails
// with the first failing profile's status, its index in the message.
CapsuleRadiusResult CapsuleRadius(const std::vector<Eigen::Matrix2Xd>& half_profiles,
                                  double crossing_scale = 0.0);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_PROFILE_GEOMETRY_H_
