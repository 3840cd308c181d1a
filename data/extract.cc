#include "data/extract.h"

#include <cmath>
#include <cstdio>

namespace capfit {

const char* ToString(ExtractStatus status) {
  switch (status) {
    case ExtractStatus::kOk:
      return "ok";
    case ExtractStatus::kInvalidOptions:
      return "invalid_options";
    case ExtractStatus::kNoFrames:
      return "no_frames";
    case ExtractStatus::kBackgroundFailed:
      return "background_failed";
    case ExtractStatus::kNoTube:
      return "no_tube";
    case ExtractStatus::kNoOutline:
      return "no_outline";
  }
  return "unknown";
}

const char* ToString(BackgroundSource source) {
  switch (source) {
    case BackgroundSource::kAuto:
      return "auto";
    case BackgroundSource::kFrameMedian:
      return "frames";
    case BackgroundSource::kAxialMedian:
      return "axial";
  }
  return "unknown";
}

bool ParseBackgroundSource(const std::string& name, BackgroundSource* source) {
  for (const BackgroundSource s :
       {BackgroundSource::kAuto, BackgroundSource::kFrameMedian, BackgroundSource::kAxialMedian})
    if (name == ToString(s)) {
      *source = s;
      return true;
    }
  return false;
}

bool ExtractOptions::IsValid(std::string* error) const {
  if (std::isnan(tube_radius_px) != std::isnan(axis_px)) {
    *error = "the tube: expected both its radius and its axis in px, or neither";
    return false;
  }
  if (!std::isnan(tube_radius_px) &&
      !(tube_radius_px > 0 && std::isfinite(tube_radius_px) && std::isfinite(axis_px))) {
    *error = "the tube: expected a positive radius and a finite axis in px";
    return false;
  }
  if (!(min_motion_px >= 0)) {
    *error = "min_motion_px: expected >= 0";
    return false;
  }
  return background.IsValid(error) && walls.IsValid(error) && outline.IsValid(error) &&
         steady.IsValid(error);
}

std::string ExtractResult::BriefReport() const {
  if (!ok()) return std::string(ToString(status)) + ": " + message;
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "%d of %zu frames with an outline, sigma %.3f px", accepted,
                frames.size(), sigma_px);
  return buffer;
}

ExtractResult ExtractCapsule(const std::vector<GreyImage>& frames,
                             const std::vector<std::string>& names, const ExtractOptions& options) {
  ExtractResult r;
  auto fail = [&r](ExtractStatus status, const std::string& message) {
    r.status = status;
    r.message = message;
    return r;
  };
  if (std::string error; !options.IsValid(&error))
    return fail(ExtractStatus::kInvalidOptions, error);
  if (frames.empty() || names.size() != frames.size())
    return fail(ExtractStatus::kNoFrames, "no frames: expected images of a capsule in the tube");
  r.rows = frames[0].rows();
  r.cols = frames[0].cols();

  for (std::size_t k = 0; k < frames.size(); ++k)
    if (frames[k].rows() != r.rows || frames[k].cols() != r.cols) {
      r.background_status = BackgroundStatus::kSizeMismatch;
      return fail(ExtractStatus::kBackgroundFailed,
                  names[k] + ": " + std::to_string(frames[k].cols()) + " x " +
                      std::to_string(frames[k].rows()) + " px: expected " + std::to_string(r.cols) +
                      " x " + std::to_string(r.rows) + " px as " + names[0]);
    }
  // The static background (given or the frames' median), or none for the axial median.
  Eigen::ArrayXXf background = options.background_image;
  BackgroundSource source = options.background_source;
  if (background.size() > 0) {
    if (background.rows() != r.rows || background.cols() != r.cols) {
      r.background_status = BackgroundStatus::kSizeMismatch;
      return fail(ExtractStatus::kBackgroundFailed,
                  "the background image is " + std::to_string(background.cols()) + " x " +
                      std::to_string(background.rows()) + " px: expected the frames' " +
                      std::to_string(r.cols) + " x " + std::to_string(r.rows) + " px");
    }
    r.background = "the given image";
  } else {
    if (source == BackgroundSource::kAuto)
      source = static_cast<int>(frames.size()) >= options.background.min_frames
                   ? BackgroundSource::kFrameMedian
                   : BackgroundSource::kAxialMedian;
    if (source == BackgroundSource::kFrameMedian) {
      BackgroundResult b = MedianBackground(frames, options.background);
      r.background_status = b.status;
      if (!b.ok()) return fail(ExtractStatus::kBackgroundFailed, b.message);
      background = std::move(b.background);
      r.background = "the frames' median (" + std::to_string(frames.size()) + " frames)";
    } else {
      r.background = "each frame's median along the axis";
    }
  }

  r.tube = std::isnan(options.tube_radius_px)
               ? FindTubeWalls(background.size() > 0 ? background : frames[0].value, options.walls)
               : GivenTube(options.tube_radius_px, options.axis_px);
  if (!r.tube.ok())
    return fail(ExtractStatus::kNoTube,
                (background.size() > 0 ? "the background: " : names[0] + ": ") + r.tube.message);
  if (!r.tube.measured) r.tube.x_ref = r.cols / 2.0;

  // A capsule that moves less than its length over the frames stays partly in their median;
  // chosen automatically, the median then gives way to the axial median when it shows an object
  // of its own against its axial median.
  if (options.background_source == BackgroundSource::kAuto &&
      source == BackgroundSource::kFrameMedian) {
    const Eigen::ArrayXXf own = RemoveBackground(
        background, AxialMedianBackground(background, r.tube.tilt, r.tube.x_ref, r.tube.axis_px),
        options.background.correction);
    if (ExtractOutline(own, options.outline).status != OutlineStatus::kNoObject) {
      background = Eigen::ArrayXXf();
      r.background =
          "each frame's median along the axis (the frames' median keeps part of the capsule)";
    }
  }

  for (std::size_t k = 0; k < frames.size(); ++k) {
    FrameOutline f;
    f.name = names[k];
    const Eigen::ArrayXXf& frame = frames[k].value;
    const Eigen::ArrayXXf darkness =
        background.size() > 0
            ? RemoveBackground(frame, background, options.background.correction)
            : RemoveBackground(
                  frame, AxialMedianBackground(frame, r.tube.tilt, r.tube.x_ref, r.tube.axis_px),
                  options.background.correction);
    f.outline = ExtractOutline(darkness, options.outline);
    if (f.outline.ok()) f.tube_points = r.tube.ToTubeFrame(f.outline.points);
    r.frames.push_back(std::move(f));
  }
  std::vector<Eigen::Matrix2Xd> accepted;
  std::vector<std::string> accepted_names;
  double sum_sigma2 = 0;
  for (const FrameOutline& f : r.frames) {
    if (!f.outline.ok()) continue;
    accepted.push_back(f.tube_points);
    accepted_names.push_back(f.name);
    sum_sigma2 += f.outline.sigma_px * f.outline.sigma_px;
  }
  r.accepted = static_cast<int>(accepted.size());
  if (accepted.empty())
    return fail(ExtractStatus::kNoOutline, "no frame has one whole capsule (" + r.frames[0].name +
                                               ": " + r.frames[0].outline.message + ")");
  r.sigma_px = std::sqrt(sum_sigma2 / r.accepted);
  r.steady = CheckSteady(accepted, accepted_names, r.sigma_px, options.steady);
  const double motion = accepted.back().row(0).mean() - accepted.front().row(0).mean();
  if (std::abs(motion) > options.min_motion_px) r.flow_direction = motion > 0 ? +1 : -1;
  return r;
}

}  // namespace capfit
