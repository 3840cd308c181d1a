// Synthetic capsule folders: the model's steady profiles written the way a digitised experiment
// would be, so that the loader (measured_capsule_io.h) and the fit can be tested against a known
// truth. One capsule (law, alpha, a/R, bending) is solved at each capillary number, ascending, with
// continuation (each solve starts from the previous steady shape); each steady profile is sampled,
// perturbed and written as one profile file in pixels, with a capsule.toml manifest that
// LoadMeasuredCapsule reads back and a truth.json that the fit never reads.
//
// Sampling: SampleModelProfile (inverse/atlas.h) to `points` points from the front pole to the
// rear pole; a full outline
// adds the mirror image (2 points - 2 in all, one closed contour). Noise (std::mt19937_64 seeded
// with `seed`): kNormal, independent Gaussian displacements N(0, sigma^2) along the local normal of
// the model curve; kIsotropic, independent N(0, sigma^2) in x and in y, as an edge detector's or a
// careful hand digitisation's pixel noise. Either way sigma is the RMS distance of the points from
// the curve (the tangential part of isotropic noise moves a point along it, to first order). Pixels: X = (x + 3 R)
// pixels_per_R, Y = axis - r pixels_per_R with the axis at 1.5 pixels_per_R (image y down, flow
// towards +X); with round_to_pixels each coordinate is moved to its pixel's centre (floor + 1/2).
//
// Flow: kEps writes eps per profile; kFlowRate writes Q and mu for a physical tube radius,
// viscosity and G_s with eps = mu Q/(pi R^2 G_s), so that G_s becomes a fit parameter.
//
// Images (kPng, kTiff, kVideo; need OpenCV, SynthImagesSupported): instead of a profile file,
// each steady eps gives a rendered picture of the capsule in the tube (data/capsule_image.h) in
// the same pixel frame, width 6 pixels_per_R and height 3 pixels_per_R; a video holds `frames`
// frames of the same steady shape moved by frame_step R along the flow from one to the next
// (frame f: X = (x + 3 R + f frame_step) pixels_per_R, the width grown to keep it inside). The
// outline is sampled every 0.25 px or finer; truth.json gives it exactly (inverse/synth_images.h)
// and the manifest, in capsule.toml's schema, is named images.toml, since its files are images.
#ifndef CAPFIT_INVERSE_SYNTH_H_
#define CAPFIT_INVERSE_SYNTH_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "data/capsule_image.h"
#include "data/manifest.h"
#include "forward/capsule.h"

namespace capfit {

enum class SynthFormat { kCsv, kWpdCsv, kWpdJson, kPng, kTiff, kVideo };
const char* ToString(SynthFormat format);  // "csv", "wpd-csv", "wpd-json", "png", "tiff", "video"
bool ParseSynthFormat(std::string_view name, SynthFormat* format);
bool IsImageFormat(SynthFormat format);  // kPng, kTiff, kVideo
bool SynthImagesSupported();             // built with OpenCV (CAPFIT_WITH_OPENCV)

enum class SynthNoise { kNormal, kIsotropic };
const char* ToString(SynthNoise noise);  // "normal", "isotropic"
bool ParseSynthNoise(std::string_view name, SynthNoise* noise);

enum class SynthFlow { kEps, kFlowRate };
const char* ToString(SynthFlow flow);  // "eps", "Q"

// The pictures of the image formats. render's geometry (width, height, axis_y, tube_radius) is
// set from pixels_per_R and the frames; its seed is replaced by SynthOptions::seed + 1000 k + f
// for profile k (from 0) and frame f.
struct SynthImageOptions {
  CapsuleImageOptions render;
  int frames = 5;           // per video
  double frame_step = 0.2;  // in R, the capsule's move from one video frame to the next
  double fps = 25.0;

  bool IsValid(std::string* error) const;
};

struct SynthOptions {
  CapsuleParameters capsule;  // law, alpha, size, bending; capsule.eps is ignored
  std::vector<double> eps;    // capillary numbers, solved in ascending order
  std::string preset = "standard";
  int points = 150;           // per half-profile, front pole to rear pole
  Outline outline = Outline::kFull;
  double sigma = 0.0;         // noise level, in R (header comment)
  SynthNoise noise = SynthNoise::kNormal;
  double pixels_per_R = 100.0;
  bool round_to_pixels = false;
  SynthFormat format = SynthFormat::kCsv;
  SynthImageOptions image;    // with an image format only
  SynthFlow flow = SynthFlow::kEps;
  bool shuffle = false;       // write the points in random order instead of contour order
  std::uint64_t seed = 1;
  // Physical scales written with kFlowRate (a 100 um capillary, a viscous oil, an alginate-like
  // membrane: Q of a few uL/min, a Reynolds number far below 1).
  double tube_radius_um = 50.0;
  double viscosity_Pa_s = 1.0;
  double shear_modulus_N_per_m = 0.05;
  std::string out;  // folder, created if missing
  std::string id;   // capsule id; empty: the folder's name

  bool IsValid(std::string* error) const;
};

enum class SynthStatus { kOk, kInvalidOptions, kNotConverged, kNoSteadyState, kIoError };
const char* ToString(SynthStatus status);

struct SynthProfile {
  double eps = 0.0;
  CapsuleSolution solution;  // the solve at eps; its nodes when steady
  std::string file;          // the profile file written, relative to the folder; empty if none
};

struct SynthResult {
  SynthStatus status = SynthStatus::kInvalidOptions;
  std::string message;                 // the first failure, or what was written
  std::vector<SynthProfile> profiles;  // one per eps, ascending
};

// The solves alone (no files): kOk when every eps is steady, else the first failure's status;
// later eps continue from the last steady shape.
SynthResult SolveSynth(const SynthOptions& options);

// Writes the folder for the steady profiles of `solved` (SolveSynth with the same capsule and eps):
// profile files, capsule.toml and truth.json, each atomically. Keeps solved's status when it was
// not kOk; kIoError when a file cannot be written; kInvalidOptions when nothing is steady.
SynthResult WriteSynthFolder(const SynthOptions& options, const SynthResult& solved);

// SolveSynth, then WriteSynthFolder.
SynthResult Synthesize(const SynthOptions& options);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_SYNTH_H_
