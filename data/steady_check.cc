#include "data/steady_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "data/extract_util.h"

namespace capfit {
namespace {

using extract_internal::Format;

double CentroidX(const Eigen::Matrix2Xd& p) {
  double area = 0, moment = 0;
  for (Eigen::Index k = 0; k < p.cols(); ++k) {
    const Eigen::Vector2d a = p.col(k), b = p.col((k + 1) % p.cols());
    const double cross = a.x() * b.y() - b.x() * a.y();
    area += cross / 2;
    moment += cross * (a.x() + b.x()) / 6;
  }
  return moment / area;
}

double DistanceToPolygon(const Eigen::Vector2d& q, const Eigen::Matrix2Xd& polygon) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < polygon.cols(); ++k) {
    const Eigen::Vector2d a = polygon.col(k), b = polygon.col((k + 1) % polygon.cols());
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    best = std::min(best, (a + t * ab - q).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace

const char* ToString(SteadyStatus status) {
  switch (status) {
    case SteadyStatus::kSteady:
      return "steady";
    case SteadyStatus::kNotSteady:
      return "not_steady";
    case SteadyStatus::kTooFewFrames:
      return "too_few_frames";
    case SteadyStatus::kInvalidOptions:
      return "invalid_options";
  }
  return "unknown";
}

bool SteadyOptions::IsValid(std::string* error) const {
  if (!(tolerance_px >= 0) || !(sigma_multiple >= 0)) {
    *error = "steady check options: expected tolerance_px >= 0 and sigma_multiple >= 0";
    return false;
  }
  return true;
}

std::string SteadyResult::BriefReport() const {
  return std::string(ToString(status)) + ": " + message;
}

SteadyResult CheckSteady(const std::vector<Eigen::Matrix2Xd>& outlines,
                         const std::vector<std::string>& names, double sigma_px,
                         const SteadyOptions& options) {
  SteadyResult r;
  if (std::string error; !options.IsValid(&error)) {
    r.status = SteadyStatus::kInvalidOptions;
    r.message = error;
    return r;
  }
  const int n = static_cast<int>(outlines.size());
  for (const Eigen::Matrix2Xd& p : outlines) {
    r.length_px.push_back(p.row(0).maxCoeff() - p.row(0).minCoeff());
    r.height_px.push_back(p.row(1).maxCoeff() - p.row(1).minCoeff());
  }
  if (n < 2) {
    r.status = SteadyStatus::kTooFewFrames;
    r.message = std::to_string(n) + " outline" + (n == 1 ? "" : "s") +
                ": at least 2 frames are needed to compare shapes";
    return r;
  }
  r.reference = n / 2;
  r.limit_px = options.tolerance_px + options.sigma_multiple * sigma_px;
  const Eigen::Matrix2Xd& reference = outlines[r.reference];
  const double x_ref = CentroidX(reference);
  r.deviation.assign(n, 0.0);
  int worst = r.reference;
  for (int f = 0; f < n; ++f) {
    if (f == r.reference) continue;
    Eigen::Matrix2Xd p = outlines[f];
    p.row(0).array() += x_ref - CentroidX(p);
    double sum = 0;
    for (Eigen::Index k = 0; k < p.cols(); ++k)
      sum += std::pow(DistanceToPolygon(p.col(k), reference), 2);
    r.deviation[f] = std::sqrt(sum / p.cols());
    if (r.deviation[f] > r.spread_px) {
      r.spread_px = r.deviation[f];
      worst = f;
    }
  }
  auto name = [&names](int f) {
    return f < static_cast<int>(names.size()) ? names[f] : "frame " + std::to_string(f);
  };
  const std::string frames = std::to_string(n) + " frames (" + name(0) + " .. " + name(n - 1) + ")";
  const std::string spread = Format("spread %.3f px (the largest RMS distance to ", r.spread_px) +
                             name(r.reference) + "'s outline, centroids aligned along the axis)";
  if (r.spread_px <= r.limit_px) {
    r.message =
        frames + " are one steady shape: " + spread + Format(", at most %.3f px", r.limit_px);
    return r;
  }
  r.status = SteadyStatus::kNotSteady;
  r.message = frames + " are not one steady shape: " + spread +
              Format(", more than %.3f px, worst ", r.limit_px) + name(worst) +
              Format(
                  "; length along the axis %.1f to %.1f px, height %.1f to %.1f px from the "
                  "first frame to the last (still entering the tube, or accelerating?)",
                  r.length_px.front(), r.length_px.back(), r.height_px.front(), r.height_px.back());
  return r;
}

}  // namespace capfit
