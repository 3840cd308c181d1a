// Whether successive frames of one capsule show one steady shape (capfit extract,
// docs/images.md). A capsule still entering the tube, or accelerating, changes shape from frame
// to frame; the model only describes the steady one. Method: each frame's outline, in the tube
// frame (data/tube_walls.h: the axis horizontal), is shifted along the axis so that its area
// centroid is at the reference frame's (the middle one); its RMS distance to the reference
// outline (each point to the closed polygon) is that frame's deviation, and the largest is the
// frames' shape spread. The frames are one steady shape when the spread is at most
// tolerance_px + sigma_multiple sigma (the edge noise makes two outlines of one shape differ by
// about sqrt(2) sigma). The message then also gives the length along the axis and the height of
// the first and the last frame, which say how the shape changes.
#ifndef CAPFIT_DATA_STEADY_CHECK_H_
#define CAPFIT_DATA_STEADY_CHECK_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace capfit {

struct SteadyOptions {
  double tolerance_px = 0.5;  // shape change allowed beyond the noise
  double sigma_multiple = 3;  // of the edge noise sigma, added to the tolerance
  bool IsValid(std::string* error) const;
};

enum class SteadyStatus { kSteady, kNotSteady, kTooFewFrames, kInvalidOptions };
const char* ToString(SteadyStatus status);  // "steady", "not_steady", "too_few_frames", ...

struct SteadyResult {
  SteadyStatus status = SteadyStatus::kSteady;
  std::string message;            // what was compared; why not steady
  double spread_px = 0;           // the largest deviation from the reference frame
  double limit_px = 0;            // the spread allowed
  int reference = 0;              // index of the reference frame
  std::vector<double> deviation;  // per frame, px (0 for the reference)
  std::vector<double> length_px;  // per frame: extent along the axis
  std::vector<double> height_px;  // per frame: extent across the axis
  bool steady() const { return status == SteadyStatus::kSteady; }
  std::string BriefReport() const;
};

// `outlines` in the tube frame, closed, in frame order; `names` name them in the message;
// `sigma_px` is the edge noise.
SteadyResult CheckSteady(const std::vector<Eigen::Matrix2Xd>& outlines,
                         const std::vector<std::string>& names, double sigma_px,
                         const SteadyOptions& options = {});

}  // namespace capfit

#endif  // CAPFIT_DATA_STEADY_CHECK_H_
