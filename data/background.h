// The static background of a capsule video and its removal (capfit extract, docs/images.md).
// The background is the per-pixel median of the frames: a capsule moving along the tube darkens
// any one pixel in a minority of the frames, so the median keeps the tube walls, the
// illumination and the dirt on the optics and drops the capsule. That needs a capsule that moves
// by more than its length over the frames; for one frame, or a capsule that moves less, the
// axial median is each frame's own background: the median along the line through each pixel
// parallel to the tube's axis, which keeps the walls and any illumination change across the tube
// and drops the capsule (it covers a minority of every such line), but not an illumination
// change along the tube. A background image recorded without a capsule may be given instead.
// Removing the background leaves the capsule's darkness, positive
// where the frame is darker than the background: the difference (kSubtract, for an even
// illumination) or the relative loss of light 1 - frame/background (kDivide, for an uneven one).
#ifndef CAPFIT_DATA_BACKGROUND_H_
#define CAPFIT_DATA_BACKGROUND_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "data/image.h"

namespace capfit {

enum class BackgroundCorrection { kSubtract, kDivide };
const char* ToString(BackgroundCorrection correction);  // "subtract", "divide"

struct BackgroundOptions {
  BackgroundCorrection correction = BackgroundCorrection::kSubtract;
  // Fewer frames cannot outvote a capsule at any pixel: a median of two is their mean.
  int min_frames = 3;
  bool IsValid(std::string* error) const;
};

enum class BackgroundStatus { kOk, kInvalidOptions, kNoFrames, kTooFewFrames, kSizeMismatch };
const char* ToString(BackgroundStatus status);  // "ok", "invalid_options", ...

struct BackgroundResult {
  BackgroundStatus status = BackgroundStatus::kOk;
  std::string message;         // empty when ok
  Eigen::ArrayXXf background;  // rows x columns, in [0, 1]
  int frames = 0;              // how many frames the median was taken over
  bool ok() const { return status == BackgroundStatus::kOk; }
  std::string BriefReport() const;
};

// The per-pixel median of `frames` (all of one size).
BackgroundResult MedianBackground(const std::vector<GreyImage>& frames,
                                  const BackgroundOptions& options);

// The median of `frame` along lines parallel to the axis through (x_ref, axis_y) at angle `tilt`
// (data/tube_walls.h), in bands bin_px wide across the axis: a band is narrow enough for the
// walls' blurred profile to be sampled finely, and holds about cols bin_px pixels.
Eigen::ArrayXXf AxialMedianBackground(const Eigen::ArrayXXf& frame, double tilt, double x_ref,
                                      double axis_y, double bin_px = 0.1);

// The darkness of `frame` against `background` (of the same size): positive where darker.
// kDivide treats background values below 1/1000 of full scale as 1/1000 (a black pixel of the
// background has no light to lose).
Eigen::ArrayXXf RemoveBackground(const Eigen::ArrayXXf& frame, const Eigen::ArrayXXf& background,
                                 BackgroundCorrection correction);

}  // namespace capfit

#endif  // CAPFIT_DATA_BACKGROUND_H_
