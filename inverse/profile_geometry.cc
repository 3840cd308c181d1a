#include "inverse/profile_geometry.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

#include "forward/gsl_errors.h"
#include "inverse/contour_order.h"
#include "inverse/segments.h"

namespace capfit {
namespace {

void SetMessage(std::string* message, const std::string& text) {
  if (message) *message = text;
}

// The axis crossing on the segment from `inside` (r != 0) to `outside`: `outside` itself when it
// is on the axis, else the linear interpolation to r = 0 (set exactly: ResampleByArcLength treats
// an end at r = 0 as a pole).
Eigen::Vector2d AxisCap(const Eigen::Vector2d& inside, const Eigen::Vector2d& outside) {
  if (outside.y() == 0.0) return outside;
  const double t = inside.y() / (inside.y() - outside.y());
  return {inside.x() + t * (outside.x() - inside.x()), 0.0};
}

struct Fold {
  ProfileStatus status = ProfileStatus::kBadOutline;
  std::string message;
  Eigen::Matrix2Xd upper, lower;  // both front pole first, lower mirrored to r >= 0
};

// Splits a closed ordered outline (signed r) at its two axis crossings. Noise at a pole makes the
// contour cross the axis back and forth there: a run of points on one side whose largest |r| is
// below noise_scale is such an excursion, and joins the side around it (smallest runs first);
// any other run beyond the two sides is a real crossing and fails. Every point keeps its side's
// sign after the fold, r -> |r|: an excursion's points lie within noise of the axis either way.
Fold SplitAtAxis(const Eigen::Matrix2Xd& ring, double noise_scale) {
  Fold f;
  const int m = static_cast<int>(ring.cols());
  const auto sign = [&](int i) {
    const double r = ring(1, ((i % m) + m) % m);
    return r > 0 ? 1 : (r < 0 ? -1 : 0);
  };
  // Runs of one sign in ring order, over the points off the axis (an on-axis point inside a run
  // stays in it; one between runs only caps them).
  struct Run {
    int sign, first, last;  // ring indices, first <= last, unwrapped across index 0 (first < 0,
                            // or last >= m)
    double height;          // largest |r|
  };
  std::vector<int> off;
  for (int i = 0; i < m; ++i)
    if (sign(i) != 0) off.push_back(i);
  std::vector<Run> runs;
  for (int i : off) {
    if (!runs.empty() && runs.back().sign == sign(i)) {
      runs.back().last = i;
      runs.back().height = std::max(runs.back().height, std::abs(ring(1, i)));
    } else {
      runs.push_back({sign(i), i, i, std::abs(ring(1, i))});
    }
  }
  if (runs.size() > 1 && runs.front().sign == runs.back().sign) {  // the run across index 0
    runs.front().first = runs.back().first - m;
    runs.front().height = std::max(runs.front().height, runs.back().height);
    runs.pop_back();
  }
  const int changes = runs.size() > 1 ? static_cast<int>(runs.size()) : 0;
  while (runs.size() > 2) {
    const size_t n = runs.size();
    const size_t k = static_cast<size_t>(
        std::min_element(runs.begin(), runs.end(),
                         [](const Run& a, const Run& b) { return a.height < b.height; }) -
        runs.begin());
    if (runs[k].height >= noise_scale) break;
    // The excursion and the next run join the one before (all three then on its side); past the
    // list's end the next run's indices go on beyond m.
    const size_t before = (k + n - 1) % n, after = (k + 1) % n;
    Run& joined = runs[before];
    joined.last = runs[after].last + (after < before ? m : 0);
    joined.height = std::max({joined.height, runs[k].height, runs[after].height});
    runs.erase(runs.begin() + std::max(k, after));
    runs.erase(runs.begin() + std::min(k, after));
  }
  if (runs.size() != 2) {
    f.message = "a full outline must cross the axis exactly twice; this one changes side " +
                std::to_string(changes) +
                " times beyond the noise (a contour crossing the axis, or a misplaced axis)";
    return f;
  }
  // Each side: its run's points at |r|, capped by the axis crossings towards the neighbouring
  // points of the other side.
  const auto side = [&](const Run& run) {
    const auto at = [&](int i) { return Eigen::Vector2d(ring.col(((i % m) + m) % m)); };
    Eigen::Matrix2Xd out(2, run.last - run.first + 3);
    out.col(0) = AxisCap(at(run.first), at(run.first - 1));
    for (int i = run.first; i <= run.last; ++i)
      out.col(i - run.first + 1) = Eigen::Vector2d(at(i).x(), std::abs(at(i).y()));
    out.col(run.last - run.first + 2) = AxisCap(at(run.last), at(run.last + 1));
    return out;
  };
  const Run& upper = runs[0].sign > 0 ? runs[0] : runs[1];
  const Run& lower = runs[0].sign > 0 ? runs[1] : runs[0];
  f.upper = OrientFrontFirst(side(upper));
  f.lower = OrientFrontFirst(side(lower));
  f.status = ProfileStatus::kOk;
  return f;
}

// The gap of the ordered points (HalfProfileResult::gap_length); repeated points are skipped.
void FindGap(const Eigen::Matrix2Xd& points, const std::vector<int>& order, bool closed,
             double ratio, HalfProfileResult* out) {
  std::vector<int> v;  // the order without consecutive repeats
  for (int i : order)
    if (v.empty() || points.col(i) != points.col(v.back())) v.push_back(i);
  if (closed)
    while (v.size() > 1 && points.col(v.back()) == points.col(v.front())) v.pop_back();
  const int m = static_cast<int>(v.size());
  const int edges = closed ? m : m - 1;
  if (edges < 2) return;
  const auto length = [&](int k) {
    return (points.col(v[((k % m) + m) % m]) - points.col(v[(((k + 1) % m) + m) % m])).norm();
  };
  for (int k = 0; k < edges; ++k) {
    double neighbours = 0.0;
    if (closed || k > 0) neighbours = std::max(neighbours, length(k - 1));
    if (closed || k + 1 < edges) neighbours = std::max(neighbours, length(k + 1));
    const double e = length(k);
    if (e > ratio * neighbours && e > out->gap_length) {
      out->gap_length = e;
      out->gap_from = v[k];
      out->gap_to = v[(k + 1) % m];
    }
  }
}

}  // namespace

bool FrameTransform::IsValid(std::string* error) const {
  if (!(scale > 0) || !std::isfinite(scale)) {
    SetMessage(error, "FrameTransform: scale (file units per R) must be positive and finite");
    return false;
  }
  if (!std::isfinite(axis_y)) {
    SetMessage(error, "FrameTransform: axis_y must be finite");
    return false;
  }
  if (flow_direction != 1 && flow_direction != -1) {
    SetMessage(error, "FrameTransform: flow_direction must be +1 or -1");
    return false;
  }
  return true;
}

ProfileStatus ToTubeFrame(const Eigen::Matrix2Xd& raw, const FrameTransform& frame,
                          Eigen::Matrix2Xd* out, std::string* message) {
  out->resize(2, 0);
  if (!frame.IsValid(message)) return ProfileStatus::kInvalidOptions;
  const double up = frame.y_down ? -1.0 : 1.0;
  out->resize(2, raw.cols());
  out->row(0) = frame.flow_direction / frame.scale * raw.row(0);
  out->row(1) = up / frame.scale * (raw.row(1).array() - frame.axis_y).matrix();
  SetMessage(message, "");
  return ProfileStatus::kOk;
}

ProfileStatus CheckProfilePoints(const Eigen::Matrix2Xd& points, std::string* message) {
  if (points.cols() < 3) {
    SetMessage(message, "a profile needs at least 3 points, got " + std::to_string(points.cols()));
    return ProfileStatus::kTooFewPoints;
  }
  if (!points.allFinite()) {
    SetMessage(message, "the profile has a NaN or infinite coordinate");
    return ProfileStatus::kNonFinite;
  }
  if ((points.colwise() - points.col(0)).colwise().norm().maxCoeff() == 0.0) {
    SetMessage(message, "every point of the profile is the same point");
    return ProfileStatus::kTooFewPoints;
  }
  if (points.row(1).cwiseAbs().maxCoeff() == 0.0) {
    SetMessage(message, "every point of the profile is on the axis");
    return ProfileStatus::kOnAxis;
  }
  SetMessage(message, "");
  return ProfileStatus::kOk;
}

bool IsFullOutline(const Eigen::Matrix2Xd& points, double fraction) {
  return points.cols() > 0 && points.row(1).minCoeff() < -fraction * points.row(1).maxCoeff();
}

Eigen::Matrix2Xd OrientFrontFirst(const Eigen::Matrix2Xd& half_profile) {
  const Eigen::Index n = half_profile.cols();
  if (n >= 2 && half_profile(0, 0) < half_profile(0, n - 1)) return half_profile.rowwise().reverse();
  return half_profile;
}

Eigen::Matrix2Xd MeridianPolygon(const Eigen::Matrix2Xd& half_profile) {
  const Eigen::Index n = half_profile.cols();
  if (n == 0) return half_profile;
  std::vector<Eigen::Vector2d> v;
  for (Eigen::Index i = 0; i < n; ++i) v.push_back(half_profile.col(i));
  if (half_profile(1, n - 1) != 0.0) v.emplace_back(half_profile(0, n - 1), 0.0);
  if (half_profile(1, 0) != 0.0) v.emplace_back(half_profile(0, 0), 0.0);
  Eigen::Matrix2Xd out(2, v.size());
  for (size_t k = 0; k < v.size(); ++k) out.col(k) = v[k];
  return out;
}

bool IsSimpleMeridian(const Eigen::Matrix2Xd& half_profile, double scale) {
  // Repeated consecutive points are zero-length edges, not intersections; with scale > 0, so is
  // every point within scale of the last one kept (the profile's ends are kept).
  const Eigen::Index n = half_profile.cols();
  Eigen::Matrix2Xd thinned = half_profile;
  if (scale > 0 && n > 2) {
    Eigen::Index kept = 1;
    for (Eigen::Index i = 1; i + 1 < n; ++i)
      if ((half_profile.col(i) - thinned.col(kept - 1)).norm() >= scale)
        thinned.col(kept++) = half_profile.col(i);
    if (kept > 1 && (half_profile.col(n - 1) - thinned.col(kept - 1)).norm() < scale) --kept;
    thinned.col(kept++) = half_profile.col(n - 1);
    // (Not conservativeResize: GCC 12 warns of a use after realloc inside Eigen's.)
    thinned = thinned.leftCols(kept).eval();
  }
  const Eigen::Matrix2Xd all = MeridianPolygon(thinned);
  std::vector<Eigen::Vector2d> v;
  for (Eigen::Index i = 0; i < all.cols(); ++i)
    if (v.empty() || all.col(i) != v.back()) v.push_back(all.col(i));
  while (v.size() > 1 && v.back() == v.front()) v.pop_back();
  const int m = static_cast<int>(v.size());
  if (m < 3) return false;
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      if (j == i + 1 || (i == 0 && j == m - 1)) {
        // Adjacent edges share a vertex; they intersect further only when they fold back.
        const int a = (j == i + 1) ? i : j, b = (a + 1) % m, c = (a + 2) % m;
        if (segments::Orientation(v[a], v[b], v[c]) == 0 &&
            (v[c] - v[b]).dot(v[a] - v[b]) > 0)
          return false;
        continue;
      }
      if (segments::Intersect(v[i], v[(i + 1) % m], v[j], v[(j + 1) % m])) return false;
    }
  }
  return true;
}

ResampledProfile ResampleByArcLength(const Eigen::Matrix2Xd& polyline, int n) {
  SilenceGslErrors();
  ResampledProfile out;
  if (n < 2) {
    out.status = ProfileStatus::kInvalidOptions;
    out.message = "resampling needs at least 2 output points, got " + std::to_string(n);
    return out;
  }
  if (!polyline.allFinite()) {
    out.status = ProfileStatus::kNonFinite;
    out.message = "the profile has a NaN or infinite coordinate";
    return out;
  }
  std::vector<Eigen::Vector2d> distinct;
  for (Eigen::Index i = 0; i < polyline.cols(); ++i)
    if (distinct.empty() || polyline.col(i) != distinct.back()) distinct.push_back(polyline.col(i));
  const int count = static_cast<int>(distinct.size());
  if (count < 3) {
    out.message = "resampling needs at least 3 distinct points, got " + std::to_string(count);
    return out;
  }
  // An end on the axis is a pole, about which the meridian is symmetric: the whole profile
  // mirrored through the axis continues the curve there, so the spline's natural end conditions
  // act a profile away and the pole is interpolated like an interior point.
  const int before = distinct.front().y() == 0.0 ? count - 1 : 0;
  const int after = distinct.back().y() == 0.0 ? count - 1 : 0;
  const auto mirrored = [](const Eigen::Vector2d& p) { return Eigen::Vector2d(p.x(), -p.y()); };
  std::vector<Eigen::Vector2d> curve;
  for (int k = before; k >= 1; --k) curve.push_back(mirrored(distinct[k]));
  curve.insert(curve.end(), distinct.begin(), distinct.end());
  for (int k = 1; k <= after; ++k) curve.push_back(mirrored(distinct[count - 1 - k]));
  const size_t m = curve.size();
  std::vector<double> s(m, 0.0), x(m), r(m);
  for (size_t i = 0; i < m; ++i) {
    if (i > 0) s[i] = s[i - 1] + (curve[i] - curve[i - 1]).norm();
    x[i] = curve[i].x();
    r[i] = curve[i].y();
  }
  const double s_first = s[before], s_last = s[before + count - 1];
  using Spline = std::unique_ptr<gsl_spline, decltype(&gsl_spline_free)>;
  using Accel = std::unique_ptr<gsl_interp_accel, decltype(&gsl_interp_accel_free)>;
  Spline sx(gsl_spline_alloc(gsl_interp_cspline, m), gsl_spline_free);
  Spline sr(gsl_spline_alloc(gsl_interp_cspline, m), gsl_spline_free);
  Accel acc(gsl_interp_accel_alloc(), gsl_interp_accel_free);
  if (!sx || !sr || !acc || gsl_spline_init(sx.get(), s.data(), x.data(), m) != GSL_SUCCESS ||
      gsl_spline_init(sr.get(), s.data(), r.data(), m) != GSL_SUCCESS) {
    out.status = ProfileStatus::kNonFinite;
    out.message = "GSL could not build the arc-length splines";
    return out;
  }
  out.points.resize(2, n);
  for (int k = 0; k < n; ++k) {
    const double sk = (k == n - 1) ? s_last : s_first + (s_last - s_first) * k / (n - 1);
    out.points(0, k) = gsl_spline_eval(sx.get(), sk, acc.get());
    out.points(1, k) = gsl_spline_eval(sr.get(), sk, acc.get());
  }
  out.status = ProfileStatus::kOk;
  return out;
}

bool HalfProfileOptions::IsValid(std::string* error) const {
  if (!(full_outline_fraction > 0) || !std::isfinite(full_outline_fraction)) {
    SetMessage(error, "HalfProfileOptions: full_outline_fraction must be positive and finite");
    return false;
  }
  if (resample_points < 0 || resample_points == 1) {
    SetMessage(error, "HalfProfileOptions: resample_points must be 0 (keep) or at least 2");
    return false;
  }
  if (!(noise_scale >= 0) || !std::isfinite(noise_scale)) {
    SetMessage(error, "HalfProfileOptions: noise_scale must be finite and >= 0");
    return false;
  }
  if (!(gap_ratio > 1) || !std::isfinite(gap_ratio)) {
    SetMessage(error, "HalfProfileOptions: gap_ratio must be finite and > 1");
    return false;
  }
  return true;
}

HalfProfileResult MakeHalfProfile(const Eigen::Matrix2Xd& points,
                                  const HalfProfileOptions& options) {
  HalfProfileResult out;
  if (!options.IsValid(&out.message)) {
    out.status = ProfileStatus::kInvalidOptions;
    return out;
  }
  out.status = CheckProfilePoints(points, &out.message);
  if (out.status != ProfileStatus::kOk) return out;
  out.folded = IsFullOutline(points, options.full_outline_fraction);
  std::vector<int> order(points.cols());
  if (options.reorder)
    order = ContourOrder(points, out.folded, options.noise_scale);
  else
    std::iota(order.begin(), order.end(), 0);
  const Eigen::Matrix2Xd ordered = points(Eigen::all, order);
  FindGap(points, order, out.folded, options.gap_ratio, &out);
  if (!out.folded) {
    Eigen::Matrix2Xd half = OrientFrontFirst(ordered);
    half.row(1) = half.row(1).cwiseMax(0.0);
    out.samples = half;
    if (options.resample_points == 0) {
      out.profile = half;
      return out;
    }
    ResampledProfile rs = ResampleByArcLength(half, options.resample_points);
    out.status = rs.status;
    out.message = rs.message;
    out.profile = rs.points;
    return out;
  }
  const Fold fold = SplitAtAxis(ordered, options.noise_scale);
  if (fold.status != ProfileStatus::kOk) {
    out.status = fold.status;
    out.message = fold.message;
    return out;
  }
  const int n = options.resample_points > 0
                    ? options.resample_points
                    : static_cast<int>(std::max(fold.upper.cols(), fold.lower.cols()));
  const ResampledProfile upper = ResampleByArcLength(fold.upper, n);
  const ResampledProfile lower = ResampleByArcLength(fold.lower, n);
  for (const ResampledProfile* half : {&upper, &lower}) {
    if (half->status != ProfileStatus::kOk) {
      out.status = half->status;
      out.message = (half == &upper ? "upper half: " : "lower half: ") + half->message;
      return out;
    }
  }
  out.profile = 0.5 * (upper.points + lower.points);
  out.samples.resize(2, fold.upper.cols() + fold.lower.cols() - 4);  // without the axis caps
  out.samples << fold.upper.middleCols(1, fold.upper.cols() - 2),
      fold.lower.middleCols(1, fold.lower.cols() - 2);
  const Eigen::VectorXd gap = (upper.points - lower.points).colwise().norm();
  out.fold_rms = std::sqrt(gap.squaredNorm() / n);
  out.fold_max = gap.maxCoeff();
  return out;
}

VolumeResult MeridianVolume(const Eigen::Matrix2Xd& half_profile, double crossing_scale) {
  VolumeResult out;
  out.status = CheckProfilePoints(half_profile, &out.message);
  if (out.status != ProfileStatus::kOk) return out;
  if (!IsSimpleMeridian(half_profile, crossing_scale)) {
    out.status = ProfileStatus::kNotSimple;
    out.message = "the meridian polygon intersects itself: its volume is undefined";
    return out;
  }
  // Only the profile's segments: the closing drops and the axis have dx = 0 or r = 0.
  double integral = 0.0;
  for (Eigen::Index i = 0; i + 1 < half_profile.cols(); ++i) {
    const double r0 = half_profile(1, i), r1 = half_profile(1, i + 1);
    integral += (half_profile(0, i + 1) - half_profile(0, i)) * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
  }
  out.volume = M_PI * std::abs(integral);
  out.radius = std::cbrt(3.0 * out.volume / (4.0 * M_PI));
  return out;
}

CapsuleRadiusResult CapsuleRadius(const std::vector<Eigen::Matrix2Xd>& half_profiles,
                                  double crossing_scale) {
  CapsuleRadiusResult out;
  const int n = static_cast<int>(half_profiles.size());
  if (n == 0) {
    out.message = "no profiles";
    return out;
  }
  out.volumes.resize(n);
  out.radii.resize(n);
  for (int i = 0; i < n; ++i) {
    const VolumeResult v = MeridianVolume(half_profiles[i], crossing_scale);
    if (v.status != ProfileStatus::kOk) {
      out.status = v.status;
      out.message = "profile " + std::to_string(i) + ": " + v.message;
      return out;
    }
    out.volumes[i] = v.volume;
    out.radii[i] = v.radius;
  }
  out.status = ProfileStatus::kOk;
  out.mean_volume = out.volumes.mean();
  out.radius = std::cbrt(3.0 * out.mean_volume / (4.0 * M_PI));
  if (n > 1) {
    out.radius_std = std::sqrt((out.radii.array() - out.radii.mean()).square().sum() / (n - 1));
    out.radius_relative_range = (out.radii.maxCoeff() - out.radii.minCoeff()) / out.radius;
  }
  return out;
}

}  // namespace capfit
