#include "data/measured_capsule_io.h"

#include <cmath>

#include "inverse/profile_geometry.h"

namespace capfit {
namespace {

// All contours of one file as one point set, in file order.
Eigen::Matrix2Xd MergedPoints(const ProfileReadResult& read) {
  Eigen::Index total = 0;
  for (const RawContour& c : read.contours) total += c.points.cols();
  Eigen::Matrix2Xd all(2, total);
  Eigen::Index at = 0;
  for (const RawContour& c : read.contours) {
    all.middleCols(at, c.points.cols()) = c.points;
    at += c.points.cols();
  }
  return all;
}

}  // namespace

bool ToMeasuredCapsule(const CapsuleFolder& folder, MeasuredCapsule* out,
                       std::vector<ReadError>* errors) {
  *out = MeasuredCapsule{};
  errors->clear();
  if (!folder.ok) {
    *errors = folder.errors;
    return false;
  }
  const CapsuleManifest& m = folder.manifest;
  out->id = m.id;
  out->source = m.source;
  out->Ks_over_Gs = m.Ks_over_Gs;
  out->sigma = m.sigma / m.R;
  const FrameTransform frame{m.R, m.axis, m.image_y_down, m.flow_direction};
  const double radius_m = m.RadiusInMetres();
  std::vector<Eigen::Matrix2Xd> halves;
  for (std::size_t i = 0; i < m.profiles.size(); ++i) {
    const ProfileEntry& entry = m.profiles[i];
    const std::string where = "profile[" + std::to_string(i + 1) + "] (" + m.file + ":" +
                              std::to_string(entry.line) + "): ";
    Eigen::Matrix2Xd tube;
    std::string message;
    if (ToTubeFrame(MergedPoints(folder.profiles[i]), frame, &tube, &message) !=
        ProfileStatus::kOk) {
      errors->push_back({entry.path, 0, where + message, false});
      continue;
    }
    // A half outline may be digitised on either side of the axis.
    if (entry.outline == Outline::kHalf && tube.row(1).sum() < 0) tube.row(1) *= -1.0;
    const HalfProfileResult half = MakeHalfProfile(tube);
    if (half.status != ProfileStatus::kOk) {
      errors->push_back({entry.path, 0, where + half.message, false});
      continue;
    }
    if (half.folded != (entry.outline == Outline::kFull)) {
      errors->push_back(
          {entry.path, 0,
           where + "outline = \"" + ToString(entry.outline) + "\", but the points " +
               (half.folded ? "reach well below the tube axis (a full outline)"
                            : "stay on one side of the tube axis (a half outline)") +
               ": check outline and the tube axis",
           false});
      continue;
    }
    MeasuredProfile p;
    p.name = entry.file;
    p.points = half.profile;
    p.fold_rms = half.fold_rms;
    if (!std::isnan(entry.eps)) p.eps = entry.eps;
    if (!std::isnan(entry.Ca)) p.eps = entry.Ca * m.Ks_over_Gs;  // Ca = eps G_s/K_s
    if (entry.Q.Given() && entry.mu.Given())
      p.mu_V = entry.mu.si * entry.Q.si / (M_PI * radius_m * radius_m);
    halves.push_back(p.points);
    out->profiles.push_back(std::move(p));
  }
  if (!errors->empty()) return false;
  const CapsuleRadiusResult radius = CapsuleRadius(halves);
  if (radius.status != ProfileStatus::kOk) {
    errors->push_back({m.file, 0, "capsule radius from the profiles' volumes: " + radius.message,
                       false});
    return false;
  }
  out->size = std::isnan(m.a) ? radius.radius : m.a / m.R;
  out->size_spread = radius.radius_std;
  return true;
}

bool LoadMeasuredCapsule(const std::string& folder, MeasuredCapsule* out,
                         std::vector<ReadError>* errors) {
  return ToMeasuredCapsule(LoadCapsuleFolder(folder), out, errors);
}

}  // namespace capfit
