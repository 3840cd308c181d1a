#include "data/measured_capsule_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <utility>

#include "inverse/profile_geometry.h"

namespace capfit {
namespace {

// Tolerances of the checks below, in R, to which 3 sigma is added when the manifest gives sigma.
constexpr double kWallSlack = 0.01;  // a point may lie this far beyond the wall
constexpr double kPoleGap = 0.1;     // a half outline's ends may lie this far from the axis
constexpr double kLargestGap = 0.1;  // a gap (HalfProfileResult::gap_length) shorter is harmless
// Loops and axis crossings of a contour within this distance are the pixel noise of a dense
// outline, not crossings of the capsule's contour; at least this many pixels when the file is in
// pixels (an edge detector's noise is about 0.5 px, its spacing 1 to 1.5 px).
constexpr double kNoiseScale = 0.03;
constexpr double kNoisePixels = 3.0;

// All contours of one file as one point set, in file order, with each point's source line.
struct FilePoints {
  Eigen::Matrix2Xd xy;
  std::vector<int> lines;  // 0 where the format has none (JSON)
};

FilePoints MergedPoints(const ProfileReadResult& read) {
  Eigen::Index total = 0;
  for (const RawContour& c : read.contours) total += c.points.cols();
  FilePoints all{Eigen::Matrix2Xd(2, total), {}};
  Eigen::Index at = 0;
  for (const RawContour& c : read.contours) {
    all.xy.middleCols(at, c.points.cols()) = c.points;
    all.lines.insert(all.lines.end(), c.lines.begin(), c.lines.end());
    at += c.points.cols();
  }
  return all;
}

std::string OnLine(int line) { return line > 0 ? " on line " + std::to_string(line) : ""; }

std::string Point(const Eigen::Vector2d& p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%g, %g)", p.x(), p.y());
  return buf;
}

// Drops every exact repeat of an earlier point (a polygon's closing point, a point clicked
// twice): harmless, but it would weigh twice in a fit. Returns a warning, or "" when none.
std::string DropRepeats(FilePoints* p) {
  const Eigen::Index n = p->xy.cols();
  std::vector<Eigen::Index> by_value(n);
  std::iota(by_value.begin(), by_value.end(), 0);
  const auto less = [&](Eigen::Index a, Eigen::Index b) {
    return std::make_pair(p->xy(0, a), p->xy(1, a)) < std::make_pair(p->xy(0, b), p->xy(1, b));
  };
  std::stable_sort(by_value.begin(), by_value.end(), less);
  std::vector<Eigen::Index> repeats_of(n, -1);  // the first point with the same value
  for (Eigen::Index k = 1; k < n; ++k)
    if (p->xy.col(by_value[k]) == p->xy.col(by_value[k - 1]))
      repeats_of[by_value[k]] =
          repeats_of[by_value[k - 1]] >= 0 ? repeats_of[by_value[k - 1]] : by_value[k - 1];
  FilePoints kept;
  std::vector<Eigen::Index> keep;
  Eigen::Index first_repeat = -1;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (repeats_of[i] < 0)
      keep.push_back(i);
    else if (first_repeat < 0)
      first_repeat = i;
  }
  if (first_repeat < 0) return "";
  kept.xy.resize(2, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    kept.xy.col(k) = p->xy.col(keep[k]);
    kept.lines.push_back(p->lines[keep[k]]);
  }
  const std::size_t dropped = n - keep.size();
  std::string what = std::to_string(dropped) + " repeated point" + (dropped == 1 ? "" : "s") +
                     " dropped (the first, " + Point(p->xy.col(first_repeat));
  const int line = p->lines[first_repeat], original = p->lines[repeats_of[first_repeat]];
  what += line > 0 ? " on line " + std::to_string(line) + ", repeats line " +
                         std::to_string(original)
                   : ", is point " + std::to_string(first_repeat + 1) + " and repeats point " +
                         std::to_string(repeats_of[first_repeat] + 1);
  *p = std::move(kept);
  return what + ")";
}

// The input column nearest to q (the half-profile keeps the input's points unless folded).
Eigen::Index NearestColumn(const Eigen::Matrix2Xd& points, const Eigen::Vector2d& q) {
  Eigen::Index k = 0;
  (points.colwise() - q).colwise().squaredNorm().minCoeff(&k);
  return k;
}

// Where a half-profile, having risen above `high` from the axis, comes back below `low` and
// rises above `high` again (its lowest point there); -1 when it does not.
Eigen::Index AxisPinch(const Eigen::Matrix2Xd& half, double low, double high) {
  bool risen = false;
  Eigen::Index dip = -1;
  for (Eigen::Index k = 0; k < half.cols(); ++k) {
    const double r = half(1, k);
    if (r > high) {
      if (dip >= 0) return dip;
      risen = true;
    } else if (risen && r < low && (dip < 0 || r < half(1, dip))) {
      dip = k;
    }
  }
  return -1;
}

}  // namespace

bool ToMeasuredCapsule(const CapsuleFolder& folder, MeasuredCapsule* out,
                       std::vector<ReadError>* errors, std::vector<ReadError>* warnings) {
  *out = MeasuredCapsule{};
  errors->clear();
  if (warnings) warnings->clear();
  if (!folder.ok) {
    *errors = folder.errors;
    return false;
  }
  const CapsuleManifest& m = folder.manifest;
  out->id = m.id;
  out->source = m.source;
  out->Ks_over_Gs = m.Ks_over_Gs;
  out->sigma = m.sigma / m.R;
  const double slack = std::isnan(out->sigma) ? 0.0 : 3.0 * out->sigma;
  const double noise_scale =
      std::max(kNoiseScale, m.units == LengthUnit::kPixel ? kNoisePixels / m.R : 0.0) + slack;
  HalfProfileOptions fold;
  fold.noise_scale = noise_scale;
  const FrameTransform frame{m.R, m.axis, m.image_y_down, m.flow_direction};
  const double radius_m = m.RadiusInMetres();
  const char* unit = ToString(m.units);
  std::vector<Eigen::Matrix2Xd> halves;
  for (std::size_t i = 0; i < m.profiles.size(); ++i) {
    const ProfileEntry& entry = m.profiles[i];
    const std::string where = "profile[" + std::to_string(i + 1) + "] (" + m.file + ":" +
                              std::to_string(entry.line) + "): ";
    const auto fail = [&](int line, const std::string& what) {
      errors->push_back({entry.path, line, where + what, false});
    };
    FilePoints raw = MergedPoints(folder.profiles[i]);
    const std::string repeats = DropRepeats(&raw);
    if (!repeats.empty() && warnings) warnings->push_back({entry.path, 0, where + repeats, false});
    Eigen::Matrix2Xd tube;
    std::string message;
    if (ToTubeFrame(raw.xy, frame, &tube, &message) != ProfileStatus::kOk) {
      fail(0, message);
      continue;
    }
    Eigen::Index outside = 0;
    const double farthest = tube.row(1).cwiseAbs().maxCoeff(&outside);
    if (farthest > 1.0 + kWallSlack + slack) {
      char what[200];
      std::snprintf(what, sizeof what,
                    "point %s lies %.3g R from the tube axis, beyond the wall: expected every "
                    "point within R = %g %s of the axis y = %g %s (check tube)",
                    Point(raw.xy.col(outside)).c_str(), farthest, m.R, unit, m.axis, unit);
      fail(raw.lines[outside], what);
      continue;
    }
    // A half outline may be digitised on either side of the axis.
    if (entry.outline == Outline::kHalf && tube.row(1).sum() < 0) tube.row(1) *= -1.0;
    const HalfProfileResult half = MakeHalfProfile(tube, fold);
    if (half.status != ProfileStatus::kOk) {
      fail(0, half.message);
      continue;
    }
    if (half.folded != (entry.outline == Outline::kFull)) {
      fail(0, "outline = \"" + std::string(ToString(entry.outline)) + "\", but the points " +
                  (half.folded ? "reach well below the tube axis (a full outline)"
                               : "stay on one side of the tube axis (a half outline)") +
                  ": check outline and the tube axis");
      continue;
    }
    // A partial contour (only the front, say) must not pass for a whole capsule: its ends off
    // the axis, or for a full outline the closing edge across the missing part, give it away.
    if (half.gap_length > kLargestGap + slack) {
      char what[240];
      std::snprintf(what, sizeof what,
                    "the contour has a gap of %.3g R between %s%s and %s%s, several times the "
                    "spacing on either side: expected a complete outline (a partial contour?)",
                    half.gap_length, Point(raw.xy.col(half.gap_from)).c_str(),
                    OnLine(raw.lines[half.gap_from]).c_str(),
                    Point(raw.xy.col(half.gap_to)).c_str(), OnLine(raw.lines[half.gap_to]).c_str());
      fail(raw.lines[half.gap_from], what);
      continue;
    }
    if (!half.folded) {
      const Eigen::Index last = half.profile.cols() - 1;
      const Eigen::Index end = half.profile(1, 0) >= half.profile(1, last) ? 0 : last;
      if (half.profile(1, end) > kPoleGap + slack) {
        const Eigen::Index k = NearestColumn(tube, half.profile.col(end));
        char what[240];
        std::snprintf(what, sizeof what,
                      "the half outline's %s end %s lies %.3g R from the tube axis: expected a "
                      "contour from the front pole to the rear pole, both on the axis (a partial "
                      "contour?)",
                      end == 0 ? "front" : "rear", Point(raw.xy.col(k)).c_str(),
                      half.profile(1, end));
        fail(raw.lines[k], what);
        continue;
      }
    }
    // One capsule meets the axis at its poles only: a contour that comes back to it in between
    // is a figure of eight (points on a contour that crosses itself) or two capsules.
    const Eigen::Index pinch = AxisPinch(half.profile, kPoleGap + slack, 2 * (kPoleGap + slack));
    if (pinch >= 0) {
      const Eigen::Index k = NearestColumn(tube, half.profile.col(pinch));
      fail(raw.lines[k],
           "the contour crosses itself or comes back to the tube axis between its poles, near " +
               Point(raw.xy.col(k)) +
               ": expected the outline of one capsule, on the axis at its two poles only");
      continue;
    }
    if (!IsSimpleMeridian(half.profile, noise_scale)) {
      fail(0, "the contour crosses itself (its half-profile, closed along the axis, is not a "
              "simple curve beyond the noise's scale): expected the outline of one capsule");
      continue;
    }
    MeasuredProfile p;
    p.name = entry.file;
    p.points = half.profile;
    if (half.folded) p.samples = half.samples;
    p.fold_rms = half.fold_rms;
    p.crossing_scale = noise_scale;
    if (!std::isnan(entry.eps)) p.eps = entry.eps;
    if (!std::isnan(entry.Ca)) p.eps = entry.Ca * m.Ks_over_Gs;  // Ca = eps G_s/K_s
    if (entry.Q.Given() && entry.mu.Given())
      p.mu_V = entry.mu.si * entry.Q.si / (M_PI * radius_m * radius_m);
    halves.push_back(p.points);
    out->profiles.push_back(std::move(p));
  }
  if (!errors->empty()) return false;
  const CapsuleRadiusResult radius = CapsuleRadius(halves, noise_scale);
  if (radius.status != ProfileStatus::kOk) {
    errors->push_back({m.file, 0, "capsule radius from the profiles' volumes: " + radius.message,
                       false});
    return false;
  }
  out->size = std::isnan(m.a) ? radius.radius : m.a / m.R;
  out->size_spread = radius.radius_std;
  // The model's capsule fits in the tube (CapsuleParameters::IsValid): a/R in (0, 1].
  if (out->size > 1.0) {
    char what[200];
    if (std::isnan(m.a))
      std::snprintf(what, sizeof what,
                    "a/R = %.3g from the profiles' volumes: expected at most 1, a capsule that "
                    "fits in the tube (check tube.R)",
                    out->size);
    else
      std::snprintf(what, sizeof what,
                    "a: %g %s is larger than the tube radius R = %g %s: expected a capsule that "
                    "fits in the tube (a <= R)",
                    m.a, unit, m.R, unit);
    errors->push_back({m.file, 0, what, false});
    return false;
  }
  return true;
}

bool LoadMeasuredCapsule(const std::string& folder, MeasuredCapsule* out,
                         std::vector<ReadError>* errors, std::vector<ReadError>* warnings) {
  return ToMeasuredCapsule(LoadCapsuleFolder(folder), out, errors, warnings);
}

}  // namespace capfit
