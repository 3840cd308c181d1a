// The image formats of capfit synth (inverse/synth.h): the picture's geometry, the true outline
// of a steady capsule in px, its frames rendered (data/capsule_image.h) and written as PNG, TIFF
// or an MJPG AVI (data/image_io.h, when built with OpenCV), and the truth.json fields that say
// where the true curves are. Internal to synth.cc.
#ifndef CAPFIT_INVERSE_SYNTH_IMAGES_H_
#define CAPFIT_INVERSE_SYNTH_IMAGES_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "inverse/synth.h"

namespace capfit {

// ".png", ".tif" or ".avi".
const char* SynthImageExtension(SynthFormat format);

// SynthOptions::image.render with the picture's geometry and the seed of profile k, frame f.
CapsuleImageOptions SynthFrameOptions(const SynthOptions& o, int k, int f);

// The closed outline (2 points - 2, front pole first, upper side then lower) of a steady
// solution in px as in frame 0, its points at most 0.25 px apart.
Eigen::Matrix2Xd SynthTrueOutline(const CapsuleSolution& solution, const SynthOptions& o);

// The pixel frame of synth's profile files and pictures (synth.h): the model's x origin is at the
// capsule's mid-length (the solver's gauge), shifted by kSynthXShiftR to keep the whole capsule
// at positive X, and the axis kSynthAxisR down leaves the lower wall inside the picture.
inline constexpr double kSynthXShiftR = 3.0, kSynthAxisR = 1.5;

// Model points (x, r) in R, r < 0 below the axis, as pixels of that frame (image y down).
inline Eigen::Matrix2Xd SynthPixels(const Eigen::Matrix2Xd& model, double pixels_per_R) {
  Eigen::Matrix2Xd px(2, model.cols());
  px.row(0) = pixels_per_R * (model.row(0).array() + kSynthXShiftR).matrix();
  px.row(1) = pixels_per_R * (kSynthAxisR - model.row(1).array()).matrix();
  return px;
}

// The manifest of an image folder: capsule.toml's schema under another name.
inline constexpr const char* kSynthImageManifestName = "images.toml";

// Renders profile k's picture (or video) and writes it to `path`; adds to *entry its true
// outline (outline_px, points) and its frames (name, x_offset_px, seed). kOk; kInvalidOptions
// when the capsule does not fit in the picture; kIoError when the file cannot be written.
SynthStatus WriteSynthImages(const SynthOptions& o, const CapsuleSolution& solution, int k,
                             const std::string& path, nlohmann::json* entry, std::string* error);

// truth.json's "image": the geometry, appearance and where the true curves are.
nlohmann::json SynthImageTruth(const SynthOptions& o);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_SYNTH_IMAGES_H_
