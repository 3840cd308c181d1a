// Outcome of a profile operation (profile_geometry.h, profile_metrics.h). A number or a profile is
// a result only with kOk; every other status comes with a message saying which input was at fault.
#ifndef CAPFIT_INVERSE_PROFILE_STATUS_H_
#define CAPFIT_INVERSE_PROFILE_STATUS_H_

namespace capfit {

enum class ProfileStatus {
  kOk,
  kInvalidOptions,  // an options or frame struct failed its IsValid check
  kTooFewPoints,    // fewer than 3 (distinct) points, or too few near a pole for the curvature fit
  kNonFinite,       // a NaN or infinite coordinate
  kOnAxis,          // every point on the axis: no meridian region
  kNotSimple,       // the meridian polygon (profile closed along the axis) intersects itself
  kBadOutline,      // a full outline that does not cross the axis exactly twice
  kNotConverged,    // the offset search ended at its range or iteration limit
};

inline const char* ToString(ProfileStatus s) {
  switch (s) {
    case ProfileStatus::kOk: return "ok";
    case ProfileStatus::kInvalidOptions: return "invalid_options";
    case ProfileStatus::kTooFewPoints: return "too_few_points";
    case ProfileStatus::kNonFinite: return "non_finite";
    case ProfileStatus::kOnAxis: return "on_axis";
    case ProfileStatus::kNotSimple: return "not_simple";
    case ProfileStatus::kBadOutline: return "bad_outline";
    case ProfileStatus::kNotConverged: return "not_converged";
  }
  return "not_converged";
}

}  // namespace capfit

#endif  // CAPFIT_INVERSE_PROFILE_STATUS_H_
