#include "data/background.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace capfit {

const char* ToString(BackgroundCorrection correction) {
  return correction == BackgroundCorrection::kDivide ? "divide" : "subtract";
}

const char* ToString(BackgroundStatus status) {
  switch (status) {
    case BackgroundStatus::kOk:
      return "ok";
    case BackgroundStatus::kInvalidOptions:
      return "invalid_options";
    case BackgroundStatus::kNoFrames:
      return "no_frames";
    case BackgroundStatus::kTooFewFrames:
      return "too_few_frames";
    case BackgroundStatus::kSizeMismatch:
      return "size_mismatch";
  }
  return "unknown";
}

bool BackgroundOptions::IsValid(std::string* error) const {
  if (min_frames < 1) {
    *error = "background min_frames: expected at least 1, found " + std::to_string(min_frames);
    return false;
  }
  return true;
}

std::string BackgroundResult::BriefReport() const {
  if (!ok()) return std::string(ToString(status)) + ": " + message;
  return "median of " + std::to_string(frames) + " frames, " + std::to_string(background.cols()) +
         " x " + std::to_string(background.rows()) + " px";
}

BackgroundResult MedianBackground(const std::vector<GreyImage>& frames,
                                  const BackgroundOptions& options) {
  BackgroundResult r;
  r.frames = static_cast<int>(frames.size());
  auto fail = [&r](BackgroundStatus status, const std::string& message) {
    r.status = status;
    r.message = message;
    return r;
  };
  if (std::string error; !options.IsValid(&error))
    return fail(BackgroundStatus::kInvalidOptions, error);
  if (frames.empty() || frames[0].value.size() == 0)
    return fail(BackgroundStatus::kNoFrames, "no frames: expected images of the tube");
  if (r.frames < options.min_frames)
    return fail(BackgroundStatus::kTooFewFrames,
                std::to_string(r.frames) + " frame" + (r.frames == 1 ? "" : "s") +
                    ": expected at least " + std::to_string(options.min_frames) +
                    " frames of a moving capsule for a median background, or a background "
                    "image");
  const Eigen::Index rows = frames[0].value.rows(), cols = frames[0].value.cols();
  for (std::size_t k = 1; k < frames.size(); ++k)
    if (frames[k].value.rows() != rows || frames[k].value.cols() != cols)
      return fail(BackgroundStatus::kSizeMismatch,
                  "frame " + std::to_string(k) + " is " + std::to_string(frames[k].value.cols()) +
                      " x " + std::to_string(frames[k].value.rows()) + " px: expected " +
                      std::to_string(cols) + " x " + std::to_string(rows) + " as frame 0");
  r.background.resize(rows, cols);
  std::vector<float> values(frames.size());
  const std::size_t middle = values.size() / 2;
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (std::size_t k = 0; k < frames.size(); ++k) values[k] = frames[k].value(i, j);
      std::nth_element(values.begin(), values.begin() + middle, values.end());
      float median = values[middle];
      if (values.size() % 2 == 0)  // the mean of the two middle values
        median = 0.5f * (median + *std::max_element(values.begin(), values.begin() + middle));
      r.background(i, j) = median;
    }
  }
  return r;
}

Eigen::ArrayXXf AxialMedianBackground(const Eigen::ArrayXXf& frame, double tilt, double x_ref,
                                      double axis_y, double bin_px) {
  const Eigen::Index rows = frame.rows(), cols = frame.cols();
  const double sin_t = std::sin(tilt), cos_t = std::cos(tilt);
  // Each pixel's band: its distance across the axis, in bins.
  Eigen::ArrayXXi band(rows, cols);
  int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double v = -(j + 0.5 - x_ref) * sin_t + (i + 0.5 - axis_y) * cos_t;
      band(i, j) = static_cast<int>(std::floor(v / bin_px));
      lo = std::min(lo, band(i, j));
      hi = std::max(hi, band(i, j));
    }
  std::vector<std::vector<float>> values(hi - lo + 1);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) values[band(i, j) - lo].push_back(frame(i, j));
  std::vector<float> median(values.size(), 0.0f);
  for (std::size_t b = 0; b < values.size(); ++b) {
    if (values[b].empty()) continue;
    const std::size_t m = values[b].size() / 2;
    std::nth_element(values[b].begin(), values[b].begin() + m, values[b].end());
    median[b] = values[b][m];
  }
  Eigen::ArrayXXf out(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) out(i, j) = median[band(i, j) - lo];
  return out;
}

Eigen::ArrayXXf RemoveBackground(const Eigen::ArrayXXf& frame, const Eigen::ArrayXXf& background,
                                 BackgroundCorrection correction) {
  if (correction == BackgroundCorrection::kDivide) return 1.0f - frame / background.max(1e-3f);
  return background - frame;
}

}  // namespace capfit
