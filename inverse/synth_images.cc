#include "inverse/synth_images.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "inverse/atlas.h"
#ifdef CAPFIT_WITH_OPENCV
#include "data/image_io.h"
#endif

namespace capfit {
namespace {

// The picture's size, in R: the frame of SynthPixels with both walls inside.
constexpr double kWidthR = 6.0, kHeightR = 3.0;
// The outline's points are at most this far apart, in px: a chord of 0.25 px leaves a curve of
// radius 10 px by 0.25^2 / (8 * 10) < 0.001 px.
constexpr double kOutlineSpacingPx = 0.25;

int FrameCount(const SynthOptions& o) {
  return o.format == SynthFormat::kVideo ? o.image.frames : 1;
}

double XOffsetPx(const SynthOptions& o, int f) { return f * o.image.frame_step * o.pixels_per_R; }

std::vector<double> Row(const Eigen::Matrix2Xd& m, int row) {
  std::vector<double> v(m.cols());
  for (Eigen::Index k = 0; k < m.cols(); ++k) v[k] = std::round(m(row, k) * 1e4) / 1e4;
  return v;
}

}  // namespace

bool SynthImagesSupported() {
#ifdef CAPFIT_WITH_OPENCV
  return true;
#else
  return false;
#endif
}

const char* SynthImageExtension(SynthFormat format) {
  return format == SynthFormat::kVideo ? ".avi" : format == SynthFormat::kTiff ? ".tif" : ".png";
}

CapsuleImageOptions SynthFrameOptions(const SynthOptions& o, int k, int f) {
  CapsuleImageOptions r = o.image.render;
  const double P = o.pixels_per_R;
  r.width =
      static_cast<int>(std::ceil((kWidthR + (FrameCount(o) - 1) * o.image.frame_step) * P - 1e-9));
  r.height = static_cast<int>(std::ceil(kHeightR * P - 1e-9));
  r.axis_y = kSynthAxisR * P;
  r.tube_radius = P;
  r.seed = o.seed + 1000 * static_cast<std::uint64_t>(k) + f;
  return r;
}

Eigen::Matrix2Xd SynthTrueOutline(const CapsuleSolution& solution, const SynthOptions& o) {
  const Eigen::Matrix2Xd coarse = SampleModelProfile(solution, o.points);
  double length = 0;
  for (Eigen::Index k = 1; k < coarse.cols(); ++k)
    length += (coarse.col(k) - coarse.col(k - 1)).norm();
  const int n =
      std::clamp(static_cast<int>(std::ceil(length * o.pixels_per_R / kOutlineSpacingPx)) + 1,
                 o.points, 100000);
  const Eigen::Matrix2Xd half = SampleModelProfile(solution, n);
  Eigen::Matrix2Xd full(2, 2 * n - 2);
  for (Eigen::Index k = 0; k < full.cols(); ++k) {
    const bool upper = k < n;  // then the lower side, from the rear pole back to the front
    const Eigen::Index source = upper ? k : 2 * n - 2 - k;
    full.col(k) << half(0, source), upper ? half(1, source) : -half(1, source);
  }
  return SynthPixels(full, o.pixels_per_R);
}

SynthStatus WriteSynthImages(const SynthOptions& o, const CapsuleSolution& solution, int k,
                             const std::string& path, nlohmann::json* entry, std::string* error) {
  const Eigen::Matrix2Xd outline = SynthTrueOutline(solution, o);
  (*entry)["points"] = outline.cols();
  (*entry)["outline_px"] = {{"x", Row(outline, 0)}, {"y", Row(outline, 1)}};
  nlohmann::json frames = nlohmann::json::array();
  std::vector<GreyImage> images;
  const std::string name = path.substr(path.find_last_of('/') + 1);
  for (int f = 0; f < FrameCount(o); ++f) {
    const CapsuleImageOptions r = SynthFrameOptions(o, k, f);
    Eigen::Matrix2Xd moved = outline;
    moved.row(0).array() += XOffsetPx(o, f);
    // A capsule cut by the picture's edge would not be a capsule to extract.
    const double margin = 0.5 * r.line_width + 3 * r.blur_sigma + 1;
    const Eigen::Vector2d lo = moved.rowwise().minCoeff(), hi = moved.rowwise().maxCoeff();
    if (lo.x() < margin || hi.x() > r.width - margin) {
      *error = path + ": the capsule (x " + std::to_string(lo.x()) + " to " +
               std::to_string(hi.x()) + " px) does not fit in the picture's " +
               std::to_string(r.width) + " px";
      return SynthStatus::kInvalidOptions;
    }
    images.push_back(RenderCapsuleImage({moved}, r));
    frames.push_back(
        {{"name", o.format == SynthFormat::kVideo ? name + "#" + std::to_string(f) : name},
         {"x_offset_px", XOffsetPx(o, f)},
         {"seed", r.seed}});
  }
  (*entry)["frames"] = frames;
#ifdef CAPFIT_WITH_OPENCV
  VideoWriteOptions video;
  video.fps = o.image.fps;
  const ImageWriteFailure failure = o.format == SynthFormat::kVideo
                                        ? WriteVideo(path, images, video, error)
                                        : WriteImage(path, images[0], ImageWriteOptions{}, error);
  return failure == ImageWriteFailure::kNone ? SynthStatus::kOk : SynthStatus::kIoError;
#else
  *error = path + ": images need OpenCV (capfit was built without CAPFIT_WITH_OPENCV)";
  return SynthStatus::kInvalidOptions;
#endif
}

nlohmann::json SynthImageTruth(const SynthOptions& o) {
  const CapsuleImageOptions r = SynthFrameOptions(o, 0, 0);
  return {{"format", ToString(o.format)},
          {"width_px", r.width},
          {"height_px", r.height},
          {"bits", o.format == SynthFormat::kVideo ? 8 : r.bits},
          {"pixels_per_R", o.pixels_per_R},
          {"tube_radius_px", r.tube_radius},
          {"axis_y_px", r.axis_y},
          {"wall_y_px", {r.axis_y - r.tube_radius, r.axis_y + r.tube_radius}},
          {"line_width_px", r.line_width},
          {"blur_sigma_px", r.blur_sigma},
          {"background", r.background},
          {"line_level", r.line_level},
          {"contrast", r.contrast()},
          {"gradient_x", r.gradient_x},
          {"gradient_y", r.gradient_y},
          {"texture", r.texture},
          {"texture_scale_px", r.texture_scale},
          {"noise", r.noise},
          {"noise_model", ToString(r.noise_model)},
          {"supersampling", r.supersampling},
          {"frames", FrameCount(o)},
          {"frame_step_R", o.format == SynthFormat::kVideo ? o.image.frame_step : 0.0},
          {"fps", o.format == SynthFormat::kVideo ? o.image.fps : 0.0},
          {"true_curve",
           "the centre line of each dark line: the walls at y = wall_y_px, the capsule's edge at "
           "each profile's outline_px (a closed polyline, points <= 0.25 px apart) moved by each "
           "frame's x_offset_px; pixel (i, j) covers x in [j, j+1], y in [i, i+1], y down"},
          {"pixel_frame",
           {{"X_px", "(x + 3 + f frame_step_R) pixels_per_R for frame f"},
            {"Y_px", "(1.5 - r) pixels_per_R, and (1.5 + r) pixels_per_R below the axis"}}}};
}

}  // namespace capfit
