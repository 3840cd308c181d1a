// One capsule's closed outline in one frame at sub-pixel accuracy (capfit extract,
// docs/images.md). The capsule's membrane is seen as a dark line of some width (blurred by the
// optics); its outline is the centre of that line. Method, on the frame's darkness (the frame
// with its background removed, data/background.h):
//  1. detection: the darkness blurred by detect_blur_px is thresholded at its median plus
//     max(noise_multiple robust noise levels, peak_fraction of the maximum); OpenCV's external
//     contours of the mask with an area of at least min_area_px and min_object_fraction of the
//     largest are the objects. No object, two or more, or one within border_margin_px of the
//     image's edge (cut off) are typed skips;
//  2. refinement: the object's pixel contour (the line's outer edge), resampled every spacing_px
//     and smoothed, gives normals; along each, the line centre of data/extract_line_centre.h
//     (bicubic samples of the darkness blurred by refine_blur_px, a parabola through the samples
//     above half the maximum) within search_half_length_px moves the point onto the line. A
//     second pass from the refined curve's own normals, within refine_half_length_px, takes out
//     the first contour's roughness;
//  3. noise: the refined points' normal residuals about least-squares quadratics through their
//     neighbours (which follow an ellipse's ends and a parachute's sharp rim, where a smoothing
//     would cut them), each divided by the square root of the part of independent noise it
//     keeps, as 1.4826 MAD: sigma, the edge positions' noise, about quadratics through points
//     noise_spacing_px apart (neighbouring edge positions share pixels, the blur being wider than
//     their spacing, and a quadratic through the nearest ones would follow part of their noise);
//     points beyond outlier_sigmas of the nearest points' own scale, within noise_half_width_px,
//     are dropped. sigma is that of one point, not of independent samples.
// Points are in pixels of the original image (x right, y down; pixel (i, j)'s centre at
// (j + 1/2, i + 1/2)), in contour order.
#ifndef CAPFIT_DATA_OUTLINE_EXTRACT_H_
#define CAPFIT_DATA_OUTLINE_EXTRACT_H_

#include <Eigen/Core>
#include <string>

namespace capfit {

struct OutlineOptions {
  double detect_blur_px = 1.0;  // Gaussian sigma before thresholding
  double noise_multiple = 6.0;  // threshold: at least this many robust noise levels ...
  double peak_fraction = 0.25;  // ... and this fraction of the maximum darkness
  double min_area_px = 50.0;    // smaller dark regions are noise (px^2 inside their contour)
  // Regions smaller than this fraction of the largest are debris, labels or a wall's gap, not a
  // second capsule (a capsule only entering the frame is among them: it does not overlap).
  double min_object_fraction = 0.05;
  int border_margin_px = 1;     // an object this close to the image's edge is cut off
  double spacing_px = 1.0;      // between outline points, along the curve
  double refine_blur_px = 0.7;  // Gaussian sigma of the darkness the line centre is found in
  // Half-lengths of the searches along the normals: the first from the pixel contour (the line's
  // outer edge, so up to a line width off its centre), the second from the first's smoothed
  // curve; each must hold the line's whole profile above half its maximum.
  double search_half_length_px = 10.0;
  double refine_half_length_px = 6.0;
  double step_px = 0.25;              // sample spacing along the normals
  double smooth_px = 3.0;             // Gaussian sigma (arc length) of the refined curve
  // Half-width (arc length) of the local quadratic a point is an outlier from: short enough to
  // follow a parachute's rim (radius ~7 px at R = 100 px).
  double noise_half_width_px = 3.0;
  // Spacing (arc length) of the points sigma is measured with: their edge errors independent
  // (about twice the blur), data/outline_extract.cc.
  double noise_spacing_px = 3.0;
  double outlier_sigmas = 4.0;        // points farther from their local quadratic are dropped
  double max_dropped_fraction = 0.2;  // more dropped points: the outline is not a line
  bool IsValid(std::string* error) const;
};

enum class OutlineStatus {
  kOk,
  kInvalidOptions,
  kEmptyImage,        // fewer than 8 rows or columns
  kNoObject,          // nothing darker than the threshold over min_area_px
  kSeveralObjects,    // two or more objects
  kTouchesBorder,     // the object reaches the image's edge: cut off
  kRefinementFailed,  // no dark line along too many of the contour's normals
};
const char* ToString(OutlineStatus status);  // "ok", "invalid_options", "empty_image", ...

struct OutlineResult {
  OutlineStatus status = OutlineStatus::kOk;
  std::string message;      // empty when ok
  Eigen::Matrix2Xd points;  // the closed outline (not repeating its first point), px
  double sigma_px = 0;      // edge position noise
  int dropped = 0;          // points without a line centre or beyond outlier_sigmas
  double threshold = 0;     // of the detection, in darkness
  double area_px = 0;       // enclosed by the outline
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // of the enclosed area
  int objects = 0;                                     // detected
  int ignored = 0;  // dark regions over min_area_px but under min_object_fraction of the largest
  bool ok() const { return status == OutlineStatus::kOk; }
  std::string BriefReport() const;
};

// The capsule's outline in `darkness` (positive where darker than the background).
OutlineResult ExtractOutline(const Eigen::ArrayXXf& darkness, const OutlineOptions& options = {});

}  // namespace capfit

#endif  // CAPFIT_DATA_OUTLINE_EXTRACT_H_
