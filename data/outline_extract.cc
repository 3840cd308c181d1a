#include "data/outline_extract.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <Eigen/Cholesky>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "data/extract_cv.h"
#include "data/extract_line_centre.h"
#include "data/extract_util.h"

namespace capfit {
namespace {

using extract_internal::Format;
using extract_internal::Median;

// The closed polygon `points` resampled at equal arc length, about `spacing` apart.
Eigen::Matrix2Xd ResampleClosed(const Eigen::Matrix2Xd& points, double spacing) {
  const Eigen::Index n = points.cols();
  std::vector<double> s(n + 1, 0.0);
  for (Eigen::Index k = 0; k < n; ++k)
    s[k + 1] = s[k] + (points.col((k + 1) % n) - points.col(k)).norm();
  const int m = std::max(8, static_cast<int>(std::lround(s[n] / spacing)));
  Eigen::Matrix2Xd out(2, m);
  Eigen::Index k = 0;
  for (int q = 0; q < m; ++q) {
    const double target = s[n] * q / m;
    while (k + 1 < n && s[k + 1] < target) ++k;
    const double length = s[k + 1] - s[k];
    const double w = length > 0 ? (target - s[k]) / length : 0.0;
    out.col(q) = (1 - w) * points.col(k) + w * points.col((k + 1) % n);
  }
  return out;
}

// The Gaussian weights w_-h .. w_h (sigma in points), summing to 1.
std::vector<double> GaussianWeights(double sigma_points) {
  const int h = std::max(1, static_cast<int>(std::ceil(3 * sigma_points)));
  std::vector<double> w(2 * h + 1);
  double sum = 0;
  for (int q = -h; q <= h; ++q)
    sum += w[q + h] = std::exp(-0.5 * q * q / (sigma_points * sigma_points));
  for (double& v : w) v /= sum;
  return w;
}

Eigen::Matrix2Xd SmoothClosed(const Eigen::Matrix2Xd& points, const std::vector<double>& w) {
  const int n = static_cast<int>(points.cols()), h = static_cast<int>(w.size() / 2);
  Eigen::Matrix2Xd out = Eigen::Matrix2Xd::Zero(2, n);
  for (int k = 0; k < n; ++k)
    for (int q = -h; q <= h; ++q) out.col(k) += w[q + h] * points.col(((k + q) % n + n) % n);
  return out;
}

// Unit normals of a smooth closed curve from its central differences.
Eigen::Matrix2Xd Normals(const Eigen::Matrix2Xd& curve) {
  const Eigen::Index n = curve.cols();
  Eigen::Matrix2Xd normals(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector2d t = curve.col((k + 1) % n) - curve.col((k + n - 1) % n);
    normals.col(k) = Eigen::Vector2d(-t.y(), t.x()).normalized();
  }
  return normals;
}

// Each point's distance along its normal (`normals`) from the least-squares quadratic, in the
// frame of its tangent, through the points k + q stride, q = -h .. h (itself included), over the
// square root of the part of independent noise such a residual keeps (1 - H_kk, H the fit's hat
// matrix): noise measured about a curve that follows curvature, as a smoothing does not (a
// Gaussian of 3 px cuts a parachute's rim, radius about 7 px at R = 100 px, by kappa s^2/2 =
// 0.6 px, and an ellipse's ends by 0.07 px; a quadratic over +-3 px is off that rim by
// u^4/(8 rho^3) = 0.02 px).
std::vector<double> LocalQuadraticResiduals(const Eigen::Matrix2Xd& points,
                                            const Eigen::Matrix2Xd& normals, int h, int stride) {
  const int n = static_cast<int>(points.cols());
  std::vector<double> z(n);
  Eigen::MatrixXd X(2 * h + 1, 3);
  Eigen::VectorXd v(2 * h + 1);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d normal = normals.col(k), tangent(normal.y(), -normal.x());
    for (int q = -h; q <= h; ++q) {
      const Eigen::Vector2d d = points.col(((k + q * stride) % n + n) % n) - points.col(k);
      const double u = d.dot(tangent);
      X.row(q + h) << 1.0, u, u * u;
      v[q + h] = d.dot(normal);
    }
    const Eigen::Matrix3d XtX = X.transpose() * X;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(XtX);
    const Eigen::Vector3d coefficients = ldlt.solve(X.transpose() * v);
    const double hat = ldlt.solve(Eigen::Vector3d::UnitX())[0];  // H_kk at u = 0
    z[k] = -coefficients[0] / std::sqrt(std::max(1.0 - hat, 1e-6));
  }
  return z;
}

// The points of `curve` moved onto the line centre along `normals`; those without one dropped
// and counted in *missing.
Eigen::Matrix2Xd Refine(const Eigen::ArrayXXf& darkness, const Eigen::Matrix2Xd& curve,
                        const Eigen::Matrix2Xd& normals, double half_length,
                        const OutlineOptions& o, double min_peak, int* missing) {
  const Eigen::ArrayXXf samples = SampleAlong(darkness, curve, normals, half_length, o.step_px);
  Eigen::Matrix2Xd out(2, curve.cols());
  int m = 0;
  for (Eigen::Index k = 0; k < curve.cols(); ++k) {
    const LineCentre c =
        FindLineCentre(samples.row(k).transpose(), half_length, o.step_px, min_peak);
    if (c.found) out.col(m++) = curve.col(k) + c.offset * normals.col(k);
  }
  *missing = static_cast<int>(curve.cols()) - m;
  return out.leftCols(m);
}

}  // namespace

const char* ToString(OutlineStatus status) {
  switch (status) {
    case OutlineStatus::kOk:
      return "ok";
    case OutlineStatus::kInvalidOptions:
      return "invalid_options";
    case OutlineStatus::kEmptyImage:
      return "empty_image";
    case OutlineStatus::kNoObject:
      return "no_object";
    case OutlineStatus::kSeveralObjects:
      return "several_objects";
    case OutlineStatus::kTouchesBorder:
      return "touches_border";
    case OutlineStatus::kRefinementFailed:
      return "refinement_failed";
  }
  return "unknown";
}

bool OutlineOptions::IsValid(std::string* error) const {
  if (!(detect_blur_px > 0) || !(noise_multiple > 0) ||
      !(peak_fraction >= 0 && peak_fraction < 1) || !(min_area_px > 0) ||
      !(min_object_fraction >= 0 && min_object_fraction < 1) || border_margin_px < 0 ||
      !(spacing_px > 0) || !(refine_blur_px >= 0) || !(step_px > 0 && step_px <= 0.5) ||
      !(refine_half_length_px >= 4 * step_px) ||
      !(search_half_length_px >= refine_half_length_px) || !(smooth_px > 0) ||
      !(noise_half_width_px >= 2 * spacing_px) || !(noise_spacing_px >= spacing_px) ||
      !(outlier_sigmas > 0) || !(max_dropped_fraction >= 0 && max_dropped_fraction < 1)) {
    *error =
        "outline options: expected positive blur, noise_multiple, min_area_px, spacing_px, "
        "smooth_px and outlier_sigmas, peak_fraction, min_object_fraction and "
        "max_dropped_fraction in [0, 1), "
        "step_px in (0, 0.5], search_half_length_px >= refine_half_length_px >= 4 step_px, "
        "noise_half_width_px >= 2 spacing_px, noise_spacing_px >= spacing_px, "
        "border_margin_px >= 0";
    return false;
  }
  return true;
}

std::string OutlineResult::BriefReport() const {
  if (!ok()) return std::string(ToString(status)) + ": " + message;
  return Format("%.0f points, sigma %.3f px (%.0f dropped), area %.0f px^2", points.cols(),
                sigma_px, dropped, area_px) +
         Format(", centroid (%.2f, %.2f) px", centroid.x(), centroid.y());
}

OutlineResult ExtractOutline(const Eigen::ArrayXXf& darkness, const OutlineOptions& o) {
  OutlineResult r;
  auto fail = [&r](OutlineStatus status, const std::string& message) {
    r.status = status;
    r.message = message;
    return r;
  };
  if (std::string error; !o.IsValid(&error)) return fail(OutlineStatus::kInvalidOptions, error);
  const int rows = static_cast<int>(darkness.rows()), cols = static_cast<int>(darkness.cols());
  if (rows < 8 || cols < 8)
    return fail(OutlineStatus::kEmptyImage,
                Format("image of %.0f x %.0f px: expected at least 8 x 8 px", cols, rows));

  // 1. Detection.
  const cv::Mat image = ToMat(darkness);
  cv::Mat blurred;
  cv::GaussianBlur(image, blurred, cv::Size(0, 0), o.detect_blur_px);
  std::vector<double> values(blurred.begin<float>(), blurred.end<float>());
  const double level = Median(values);
  for (double& v : values) v = std::abs(v - level);
  const double noise = 1.4826 * Median(values);
  double max_value = 0;
  cv::minMaxLoc(blurred, nullptr, &max_value);
  r.threshold = level + std::max(o.noise_multiple * noise, o.peak_fraction * (max_value - level));
  cv::Mat mask;
  cv::threshold(blurred, mask, r.threshold, 255, cv::THRESH_BINARY);
  mask.convertTo(mask, CV_8U);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<double> areas(contours.size());
  double largest = 0;
  for (std::size_t k = 0; k < contours.size(); ++k)
    largest = std::max(largest, areas[k] = cv::contourArea(contours[k]));
  std::vector<const std::vector<cv::Point>*> objects;
  std::string listed;
  for (std::size_t k = 0; k < contours.size(); ++k) {
    if (areas[k] < o.min_area_px) continue;
    if (areas[k] < o.min_object_fraction * largest) {
      ++r.ignored;
      continue;
    }
    objects.push_back(&contours[k]);
    if (objects.size() > 4) continue;  // enough to say where they are
    const cv::Rect box = cv::boundingRect(contours[k]);
    if (!listed.empty()) listed += ", ";
    listed += Format("%.0f px^2 at (%.0f, %.0f)", areas[k], box.x + box.width / 2.0,
                     box.y + box.height / 2.0);
  }
  r.objects = static_cast<int>(objects.size());
  if (objects.empty())
    return fail(OutlineStatus::kNoObject,
                Format("no object: nothing darker than the background by %.3g (%.1f noise "
                       "levels) over %g px^2; the darkest is %.3g",
                       r.threshold - level, (r.threshold - level) / std::max(noise, 1e-12),
                       o.min_area_px, max_value - level));
  if (objects.size() > 1)
    return fail(OutlineStatus::kSeveralObjects, std::to_string(objects.size()) + " objects (" +
                                                    listed +
                                                    "): expected one capsule in the frame");
  const cv::Rect box = cv::boundingRect(*objects[0]);
  if (box.x <= o.border_margin_px || box.y <= o.border_margin_px ||
      box.x + box.width >= cols - o.border_margin_px ||
      box.y + box.height >= rows - o.border_margin_px)
    return fail(OutlineStatus::kTouchesBorder,
                Format("the capsule (x %.0f .. %.0f, y %.0f .. %.0f px) touches the image's "
                       "edge: expected it whole inside the frame",
                       box.x, box.x + box.width, box.y, box.y + box.height));

  // 2. Refinement, from the pixel contour (pixel centres at +1/2).
  Eigen::Matrix2Xd contour(2, objects[0]->size());
  for (std::size_t k = 0; k < objects[0]->size(); ++k)
    contour.col(k) << (*objects[0])[k].x + 0.5, (*objects[0])[k].y + 0.5;
  Eigen::ArrayXXf refine_image = darkness;
  if (o.refine_blur_px > 0) {
    cv::Mat smooth;
    cv::GaussianBlur(image, smooth, cv::Size(0, 0), o.refine_blur_px);
    refine_image = FromMat(smooth);
  }
  refine_image -= static_cast<float>(level);
  const double min_peak = r.threshold - level;
  const std::vector<double> w = GaussianWeights(o.smooth_px / o.spacing_px);
  Eigen::Matrix2Xd curve = SmoothClosed(ResampleClosed(contour, o.spacing_px), w);
  int missing = 0;
  Eigen::Matrix2Xd points =
      Refine(refine_image, curve, Normals(curve), o.search_half_length_px, o, min_peak, &missing);
  if (points.cols() >= 8) {
    curve = SmoothClosed(ResampleClosed(points, o.spacing_px), w);
    points = Refine(refine_image, curve, Normals(curve), o.refine_half_length_px, o, min_peak,
                    &missing);
  }
  const Eigen::Index expected = curve.cols();  // the normals of the last pass
  auto too_few = [&](Eigen::Index kept) {
    return kept < 8 || kept < (1 - o.max_dropped_fraction) * expected;
  };
  if (too_few(points.cols()))
    return fail(OutlineStatus::kRefinementFailed,
                Format("a dark line along %.0f of the contour's %.0f normals: expected the "
                       "capsule's edge as a dark line all round",
                       points.cols(), expected));

  // 3. Noise about local quadratics through each point's neighbours, and outliers. The edge
  // positions of neighbouring points share pixels (the blur is wider than their spacing), so a
  // quadratic through the nearest points follows part of their noise: sigma is measured about
  // quadratics through points noise_spacing_px apart, whose errors are independent, and over
  // twice that on either side, which a sharp rim (a minority of the points) does not move the
  // median of; an outlier is a point far from the quadratic through its nearest neighbours, on
  // the scale of their residuals, so that a rim's points are not outliers.
  const Eigen::Matrix2Xd normals = Normals(SmoothClosed(points, w));
  const auto robust_scale = [](const std::vector<double>& z) {
    std::vector<double> absolute(z.size());
    for (std::size_t k = 0; k < z.size(); ++k) absolute[k] = std::abs(z[k]);
    return 1.4826 * Median(absolute);
  };
  const int stride = std::max(1, static_cast<int>(std::lround(o.noise_spacing_px / o.spacing_px)));
  r.sigma_px = robust_scale(LocalQuadraticResiduals(points, normals, 2, stride));
  const std::vector<double> local = LocalQuadraticResiduals(
      points, normals, std::max(2, static_cast<int>(std::lround(o.noise_half_width_px / o.spacing_px))),
      1);
  const double limit = o.outlier_sigmas * std::max(robust_scale(local), 0.005);
  Eigen::Matrix2Xd kept(2, points.cols());
  int m = 0;
  for (Eigen::Index k = 0; k < points.cols(); ++k)
    if (std::abs(local[k]) <= limit) kept.col(m++) = points.col(k);
  r.points = kept.leftCols(m);
  r.dropped = static_cast<int>(points.cols() - m) + missing;
  if (too_few(m))
    return fail(OutlineStatus::kRefinementFailed,
                Format("%.0f of %.0f edge points lie beyond %g sigma of a smooth curve: "
                       "expected the capsule's edge as one smooth dark line",
                       points.cols() - m, points.cols(), o.outlier_sigmas));
  // Area and centroid (shoelace).
  double area = 0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector2d a = r.points.col(k), b = r.points.col((k + 1) % m);
    const double cross = a.x() * b.y() - b.x() * a.y();
    area += cross / 2;
    moment += cross * (a + b) / 6;
  }
  r.area_px = std::abs(area);
  r.centroid = moment / area;
  return r;
}

}  // namespace capfit
