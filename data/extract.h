// capfit extract's pipeline on frames already read (docs/images.md): a capsule's outlines from
// the frames of one video, in the tube frame, ready for a capsule folder (data/extract_folder.h).
// The background (data/background.h: a given image, the frames' median, or each frame's axial
// median) is removed from every frame; the tube walls (data/tube_walls.h) are found in the
// static background (given or median), where no capsule hides them, else in the first frame
// (the robust line fits drop the columns where the capsule comes near a wall), or taken as
// given; each frame's outline (data/outline_extract.h) is extracted or
// the frame skipped with its typed reason, and rotated into the tube frame; the accepted frames
// are checked for one steady shape (data/steady_check.h) and their edge noise pooled into one
// sigma (the root mean square of the frames' sigmas). The flow direction is the sign of the
// capsule's motion along the axis from the first accepted frame to the last, when it moves by
// more than min_motion_px.
#ifndef CAPFIT_DATA_EXTRACT_H_
#define CAPFIT_DATA_EXTRACT_H_

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "data/background.h"
#include "data/image.h"
#include "data/outline_extract.h"
#include "data/steady_check.h"
#include "data/tube_walls.h"

namespace capfit {

// Where the background comes from when no image is given: kAuto is the frames' median with at
// least background.min_frames frames, else the axial median; and the axial median after all
// when the frames' median shows an object against its own axial median (a capsule that moves
// less than its length over the frames stays partly in their median).
enum class BackgroundSource { kAuto, kFrameMedian, kAxialMedian };
const char* ToString(BackgroundSource source);  // "auto", "frames", "axial"
bool ParseBackgroundSource(const std::string& name, BackgroundSource* source);

struct ExtractOptions {
  BackgroundOptions background;
  BackgroundSource background_source = BackgroundSource::kAuto;
  Eigen::ArrayXXf background_image;  // given: used for every frame
  // The tube, when known: both, or neither (then found in the background).
  double tube_radius_px = std::numeric_limits<double>::quiet_NaN();
  double axis_px = std::numeric_limits<double>::quiet_NaN();
  TubeWallOptions walls;
  OutlineOptions outline;
  SteadyOptions steady;
  double min_motion_px = 2.0;
  bool IsValid(std::string* error) const;
};

enum class ExtractStatus {
  kOk,
  kInvalidOptions,
  kNoFrames,
  kBackgroundFailed,  // too few frames for a median, frames or background of another size
  kNoTube,            // the walls were not found (any TubeWallStatus but kOk)
  kNoOutline,         // every frame skipped
};
const char* ToString(ExtractStatus status);  // "ok", "invalid_options", "no_frames", ...

struct FrameOutline {
  std::string name;
  OutlineResult outline;         // points in the image frame; status says why a frame is skipped
  Eigen::Matrix2Xd tube_points;  // the outline in the tube frame (when ok)
};

struct ExtractResult {
  ExtractStatus status = ExtractStatus::kOk;
  std::string message;  // empty when ok
  BackgroundStatus background_status = BackgroundStatus::kOk;
  std::string background;  // what was used: "the frames' median (5 frames)", ...
  TubeWalls tube;
  std::vector<FrameOutline> frames;  // one per input frame, in order
  int accepted = 0;
  double sigma_px = 0;  // pooled over the accepted frames
  SteadyResult steady;
  int flow_direction = 0;  // +1 / -1 along the image's x, 0 when the capsule did not move
  int rows = 0, cols = 0;
  bool ok() const { return status == ExtractStatus::kOk; }
  std::string BriefReport() const;
};

// `names` name the frames in messages (one per frame).
ExtractResult ExtractCapsule(const std::vector<GreyImage>& frames,
                             const std::vector<std::string>& names, const ExtractOptions& options);

}  // namespace capfit

#endif  // CAPFIT_DATA_EXTRACT_H_
