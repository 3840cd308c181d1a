#include "inverse/synth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <system_error>
#include <variant>

#include "data/atomic_file.h"
#include "data/result_io.h"
#include "data/version.h"
#include "forward/presets.h"
#include "inverse/atlas.h"
#include "inverse/synth_images.h"

namespace capfit {
namespace {

void SetError(std::string* error, const std::string& text) {
  if (error) *error = text;
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

Eigen::Vector2d Mirrored(const Eigen::Vector2d& p) { return {p.x(), -p.y()}; }

// Unit normals of a half-profile with both ends on the axis (central differences; the mirror
// image continues the curve through each pole, where the normal is along x).
Eigen::Matrix2Xd Normals(const Eigen::Matrix2Xd& h) {
  const Eigen::Index n = h.cols();
  Eigen::Matrix2Xd normals(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector2d before = k > 0 ? Eigen::Vector2d(h.col(k - 1)) : Mirrored(h.col(1));
    const Eigen::Vector2d after = k + 1 < n ? Eigen::Vector2d(h.col(k + 1)) : Mirrored(h.col(n - 2));
    const Eigen::Vector2d t = after - before;
    normals.col(k) = Eigen::Vector2d(-t.y(), t.x()).normalized();
  }
  return normals;
}

// The sampled, perturbed outline in pixels (header comment), in contour order unless shuffled.
Eigen::Matrix2Xd PixelOutline(const CapsuleSolution& s, const SynthOptions& o, std::uint64_t seed) {
  const Eigen::Matrix2Xd half = SampleModelProfile(s, o.points);
  const Eigen::Matrix2Xd half_normals = Normals(half);
  const Eigen::Index n = half.cols();
  const Eigen::Index total = o.outline == Outline::kFull ? 2 * n - 2 : n;
  Eigen::Matrix2Xd p(2, total), normals(2, total);
  p.leftCols(n) = half;
  normals.leftCols(n) = half_normals;
  for (Eigen::Index k = n; k < total; ++k) {  // the lower side, rear pole back to the front
    p.col(k) = Mirrored(half.col(2 * n - 2 - k));
    normals.col(k) = Mirrored(half_normals.col(2 * n - 2 - k));
  }
  std::mt19937_64 rng(seed);
  if (o.sigma > 0) {
    std::normal_distribution<double> noise(0.0, o.sigma);
    for (Eigen::Index k = 0; k < total; ++k) {
      if (o.noise == SynthNoise::kNormal) {
        p.col(k) += noise(rng) * normals.col(k);
      } else {
        const double dx = noise(rng);
        p.col(k) += Eigen::Vector2d(dx, noise(rng));
      }
    }
  }
  Eigen::Matrix2Xd px = SynthPixels(p, o.pixels_per_R);
  if (o.round_to_pixels) px = px.array().floor() + 0.5;
  if (o.shuffle) {
    std::vector<Eigen::Index> order(total);
    for (Eigen::Index k = 0; k < total; ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), rng);
    Eigen::Matrix2Xd shuffled(2, total);
    for (Eigen::Index k = 0; k < total; ++k) shuffled.col(k) = px.col(order[k]);
    px = shuffled;
  }
  return px;
}

std::string ProfileText(const Eigen::Matrix2Xd& px, SynthFormat format, bool round_to_pixels,
                        const std::string& note) {
  // Pixel centres are exact halves; otherwise 1e-6 px (1e-8 R at 100 px per R).
  const char* number = round_to_pixels ? "%.1f" : "%.6f";
  std::string text;
  auto row = [&](Eigen::Index k) {
    return Format(number, px(0, k)) + "," + Format(number, px(1, k)) + "\n";
  };
  switch (format) {
    case SynthFormat::kCsv:
      text = "# " + note + "\nx,y\n";
      for (Eigen::Index k = 0; k < px.cols(); ++k) text += row(k);
      return text;
    case SynthFormat::kWpdCsv:  // WebPlotDigitizer "export all datasets": no comment lines
      text = "capsule,\nX,Y\n";
      for (Eigen::Index k = 0; k < px.cols(); ++k) text += row(k);
      return text;
    case SynthFormat::kWpdJson: {
      nlohmann::json data = nlohmann::json::array();
      for (Eigen::Index k = 0; k < px.cols(); ++k) {
        const double x = std::round(px(0, k) * 1e6) / 1e6, y = std::round(px(1, k) * 1e6) / 1e6;
        data.push_back({{"x", x}, {"y", y}, {"value", {x, y}}});
      }
      nlohmann::json project = {
          {"version", {4, 2}},
          {"datasetColl", {{{"name", "capsule"}, {"axesName", "XY"}, {"data", data}}}}};
      return project.dump(1) + "\n";
    }
    case SynthFormat::kPng:
    case SynthFormat::kTiff:
    case SynthFormat::kVideo:
      break;  // pictures, not profile files (synth_images.h)
  }
  return text;
}

// {"C": 1}, {"A": 3} or {"psi": 0.5}; NH as the MR law it is, {"psi": 1}.
nlohmann::json LawParameterJson(const MembraneLaw& law) {
  const char* name = LawParameterName(FamilyOf(law));
  return {{*name ? name : "psi", LawParameter(law)}};
}

SynthStatus FromSolveStatus(SolveStatus s) {
  if (s == SolveStatus::kSteady) return SynthStatus::kOk;
  return s == SolveStatus::kNoSteadyState ? SynthStatus::kNoSteadyState
                                          : SynthStatus::kNotConverged;
}

bool Positive(double v) { return v > 0 && std::isfinite(v); }

}  // namespace

const char* ToString(SynthFormat format) {
  switch (format) {
    case SynthFormat::kCsv: return "csv";
    case SynthFormat::kWpdCsv: return "wpd-csv";
    case SynthFormat::kWpdJson: return "wpd-json";
    case SynthFormat::kPng: return "png";
    case SynthFormat::kTiff: return "tiff";
    case SynthFormat::kVideo: return "video";
  }
  return "csv";
}

bool ParseSynthFormat(std::string_view name, SynthFormat* format) {
  for (SynthFormat f : {SynthFormat::kCsv, SynthFormat::kWpdCsv, SynthFormat::kWpdJson,
                        SynthFormat::kPng, SynthFormat::kTiff, SynthFormat::kVideo})
    if (name == ToString(f)) {
      *format = f;
      return true;
    }
  return false;
}

bool IsImageFormat(SynthFormat format) {
  return format == SynthFormat::kPng || format == SynthFormat::kTiff ||
         format == SynthFormat::kVideo;
}

bool SynthImageOptions::IsValid(std::string* error) const {
  if (frames < 1 || frames > 1000) {
    SetError(error, "SynthImageOptions: frames: expected 1 to 1000 per video");
    return false;
  }
  if (!(frame_step >= 0) || frame_step > 10) {
    SetError(error, "SynthImageOptions: frame_step: expected 0 to 10 R between frames");
    return false;
  }
  if (!(fps > 0) || fps > 1000) {
    SetError(error, "SynthImageOptions: fps: expected (0, 1000] frames per second");
    return false;
  }
  return render.IsValid(error);
}

const char* ToString(SynthNoise noise) {
  return noise == SynthNoise::kNormal ? "normal" : "isotropic";
}

bool ParseSynthNoise(std::string_view name, SynthNoise* noise) {
  for (SynthNoise n : {SynthNoise::kNormal, SynthNoise::kIsotropic})
    if (name == ToString(n)) {
      *noise = n;
      return true;
    }
  return false;
}

const char* ToString(SynthFlow flow) { return flow == SynthFlow::kEps ? "eps" : "Q"; }

const char* ToString(SynthStatus status) {
  switch (status) {
    case SynthStatus::kOk: return "ok";
    case SynthStatus::kInvalidOptions: return "invalid_options";
    case SynthStatus::kNotConverged: return "not_converged";
    case SynthStatus::kNoSteadyState: return "no_steady_state";
    case SynthStatus::kIoError: return "io_error";
  }
  return "invalid_options";
}

bool SynthOptions::IsValid(std::string* error) const {
  const auto bad = [error](const std::string& what) {
    SetError(error, "SynthOptions: " + what);
    return false;
  };
  if (eps.empty()) return bad("eps: expected at least one capillary number");
  for (double e : eps)
    if (!Positive(e)) return bad("eps: expected positive capillary numbers, found " + Format("%g", e));
  CapsuleParameters p = capsule;
  for (double e : eps) {
    p.eps = e;
    if (!p.IsValid(error)) return false;
  }
  CapsuleSolverOptions solver;
  if (!ApplyPreset(preset, &solver, error)) return false;
  if (points < 8 || points > 100000) return bad("points: expected 8 to 100000 per half-profile");
  if (!(sigma >= 0) || !std::isfinite(sigma)) return bad("sigma: expected a noise level >= 0, in R");
  if (!Positive(pixels_per_R)) return bad("pixels_per_R: expected a positive scale");
  if (!Positive(tube_radius_um) || !Positive(viscosity_Pa_s) || !Positive(shear_modulus_N_per_m))
    return bad("the tube radius, viscosity and G_s must be positive");
  if (out.empty()) return bad("out: expected an output folder");
  if (id.find_first_of("\"\\\n\r\t") != std::string::npos)
    return bad("id: expected no quotes, backslashes or control characters");
  if (!IsImageFormat(format)) return true;
  const std::string name = std::string("format ") + ToString(format);
  if (!SynthImagesSupported())
    return bad(name + " needs OpenCV (capfit was built without CAPFIT_WITH_OPENCV)");
  // An image has its own noise, draws both halves, and is made of pixels already.
  if (sigma > 0) return bad(name + ": sigma is the profile files' point noise; images take "
                                   "image.render.noise");
  if (outline != Outline::kFull) return bad(name + ": an image shows the full outline");
  if (round_to_pixels || shuffle) return bad(name + ": no pixel rounding or shuffled points");
  if (format == SynthFormat::kVideo && image.render.bits != 8)
    return bad(name + ": MJPG video frames are 8 bit");
  if (pixels_per_R < 10 || pixels_per_R > 1000)
    return bad(name + ": pixels_per_R: expected 10 to 1000 px per R");
  return image.IsValid(error);
}

SynthResult SolveSynth(const SynthOptions& options) {
  SynthResult result;
  if (!options.IsValid(&result.message)) return result;
  CapsuleSolverOptions solver_options;
  ApplyPreset(options.preset, &solver_options, nullptr);
  CapsuleSolver solver(solver_options);  // one solver: it keeps what it learnt along the branch
  std::vector<double> eps = options.eps;
  std::sort(eps.begin(), eps.end());
  CapsuleSolution previous;
  result.status = SynthStatus::kOk;
  for (double e : eps) {
    CapsuleParameters p = options.capsule;
    p.eps = e;
    SynthProfile profile;
    profile.eps = e;
    profile.solution = solver.Solve(p, previous);
    const SynthStatus status = FromSolveStatus(profile.solution.status);
    if (status == SynthStatus::kOk) {
      previous = profile.solution;
    } else if (result.status == SynthStatus::kOk) {
      result.status = status;
      result.message = "eps " + Format("%g", e) + ": " + ToString(profile.solution.status) +
                       ": " + profile.solution.message + " (no profile written for it)";
    }
    result.profiles.push_back(std::move(profile));
  }
  return result;
}

SynthResult WriteSynthFolder(const SynthOptions& o, const SynthResult& solved) {
  SynthResult result = solved;
  if (!o.IsValid(&result.message)) {
    result.status = SynthStatus::kInvalidOptions;
    return result;
  }
  const auto fail = [&result](SynthStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    return result;
  };
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) return fail(SynthStatus::kIoError, o.out + ": cannot create the folder: " + ec.message());
  const std::string id =
      o.id.empty() ? std::filesystem::path(o.out).lexically_normal().filename().string() : o.id;
  const double radius_m = o.tube_radius_um * 1e-6;
  const double pixel_um = o.tube_radius_um / o.pixels_per_R;
  // Pixel rounding adds a uniform error of variance 1/12 px^2 along the normal.
  const double sigma_px =
      std::sqrt(std::pow(o.sigma * o.pixels_per_R, 2) + (o.round_to_pixels ? 1.0 / 12 : 0.0));
  const std::string law = LawLabel(o.capsule.law);
  const std::string note = std::string("capfit synth ") + ToolVersion() + ": " + law + ", units px (R = " +
                           Format("%g", o.pixels_per_R) + " px), image y down, flow +x";
  const bool image = IsImageFormat(o.format);
  const std::string extension = image ? SynthImageExtension(o.format)
                                : o.format == SynthFormat::kWpdJson ? ".json" : ".csv";
  const std::string manifest = image ? kSynthImageManifestName : kManifestName;

  std::string toml =
      std::string("# Synthetic capsule written by capfit synth ") + ToolVersion() +
      " (the model's truth is in truth.json,\n# which the fit never reads).\n"
      "# Units: lengths in px (pixel_size below); the tube radius R = " +
      Format("%g", o.pixels_per_R) + " px, its axis at y = " +
      Format("%g", kSynthAxisR * o.pixels_per_R) + " px;\n# image y down, flow towards +x.\n";
  if (image)
    toml += std::string("# The profiles are ") +
            (o.format == SynthFormat::kVideo ? "videos" : "images") +
            " (capsule.toml's schema, named " + manifest +
            " so that\n# capfit import and fit do not take them for profile files); the true "
            "outlines are in truth.json.\n";
  if (sigma_px > 0)
    toml += std::string("# sigma: the RMS distance of the points from the model curve, in px (") +
            (o.sigma > 0 ? "noise" : "") + (o.sigma > 0 && o.round_to_pixels ? " and " : "") +
            (o.round_to_pixels ? "pixel rounding" : "") + ").\n";
  toml += "id = \"" + id + "\"\nsource = \"capfit synth (synthetic, " + o.preset + " preset, seed " +
          std::to_string(o.seed) + ")\"\nunits = \"px\"\npixel_size = { value = " +
          Format("%.12g", pixel_um) + ", unit = \"um\" }\nimage_y_down = true\n"
          "flow_direction = \"+x\"\n";
  if (sigma_px > 0) toml += "sigma = " + Format("%.6g", sigma_px) + "\n";
  toml += "\n[tube]\nR = " + Format("%.12g", o.pixels_per_R) + "\naxis = " +
          Format("%.12g", kSynthAxisR * o.pixels_per_R) + "\n";

  nlohmann::json profiles = nlohmann::json::array();
  int written = 0;
  for (std::size_t k = 0; k < result.profiles.size(); ++k) {
    SynthProfile& p = result.profiles[k];
    if (p.solution.status != SolveStatus::kSteady) continue;
    char name[32];
    std::snprintf(name, sizeof name, "frame%02zu", k + 1);
    p.file = name + extension;
    nlohmann::json entry = {{"file", p.file}, {"eps", p.eps}};
    std::string error;
    if (image) {
      const SynthStatus status = WriteSynthImages(o, p.solution, static_cast<int>(k),
                                                  o.out + "/" + p.file, &entry, &error);
      if (status != SynthStatus::kOk) return fail(status, error);
    } else {
      const Eigen::Matrix2Xd px = PixelOutline(p.solution, o, o.seed + k);
      entry["points"] = px.cols();
      const std::string text = ProfileText(px, o.format, o.round_to_pixels, note);
      if (!WriteFileAtomically(o.out + "/" + p.file, text, &error))
        return fail(SynthStatus::kIoError, error);
    }
    toml += "\n[[profile]]\nfile = \"" + p.file + "\"\n";
    if (!image)
      toml += std::string("format = \"") +
              (o.format == SynthFormat::kCsv ? "delimited" : ToString(o.format)) + "\"\n";
    toml += std::string("outline = \"") + ToString(o.outline) + "\"\n";
    const double Q = p.eps * M_PI * radius_m * radius_m * o.shear_modulus_N_per_m / o.viscosity_Pa_s;
    if (o.flow == SynthFlow::kEps)
      toml += "eps = " + Format("%.12g", p.eps) + "\n";
    else
      toml += "Q = { value = " + Format("%.12g", Q * 1e9 * 60) + ", unit = \"uL/min\" }\n" +
              "mu = { value = " + Format("%.12g", o.viscosity_Pa_s) + ", unit = \"Pa s\" }\n";
    entry["model"] = ToJson(p.solution);
    if (o.flow == SynthFlow::kFlowRate) entry["Q_m3_per_s"] = Q;
    profiles.push_back(entry);
    ++written;
  }
  if (written == 0) return fail(result.status == SynthStatus::kOk ? SynthStatus::kInvalidOptions
                                                                  : result.status,
                                "no steady profile: nothing written (" + result.message + ")");

  nlohmann::json truth = {
      {"created_by", "capfit synth"},
      {"version", ToolVersion()},
      {"note", "the model's truth; the fit never reads this file"},
      {"law", LawName(o.capsule.law)},
      {"law_label", law},
      {"law_parameter", LawParameterJson(o.capsule.law)},
      {"Ks_over_Gs", AreaModulusRatio(o.capsule.law)},
      {"alpha", o.capsule.alpha},
      {"size", o.capsule.size},
      {"bending", o.capsule.bending},
      {"eps_requested", o.eps},
      {"preset", o.preset},
      {"seed", o.seed},
      {"sigma_R", o.sigma},
      {"noise", o.noise == SynthNoise::kNormal
                    ? "Gaussian, along the normal of the model curve"
                    : "Gaussian, independent in x and y (isotropic)"},
      {"points_per_half_profile", o.points},
      {"outline", ToString(o.outline)},
      {"format", ToString(o.format)},
      {"pixels_per_R", o.pixels_per_R},
      {"round_to_pixels", o.round_to_pixels},
      {"shuffled", o.shuffle},
      {"flow", ToString(o.flow)},
      {"pixel_frame", {{"X_px", "(x + " + Format("%g", kSynthXShiftR) + ") pixels_per_R"},
                       {"Y_px", "(" + Format("%g", kSynthAxisR) + " - r) pixels_per_R"}}},
      {"profiles", profiles},
      {"units", "lengths in tube radii R (sigma_R, size = a/R), pixels_per_R in px per R; eps = "
                "mu Q/(pi R^2 G_s); the models' descriptors in the units of capfit solve"}};
  if (image) truth["image"] = SynthImageTruth(o);
  if (o.flow == SynthFlow::kFlowRate) {
    truth["G_s_N_per_m"] = o.shear_modulus_N_per_m;
    truth["mu_Pa_s"] = o.viscosity_Pa_s;
    truth["R_m"] = radius_m;
  }
  std::string error;
  if (!WriteFileAtomically(o.out + "/" + manifest, toml, &error) ||
      !WriteFileAtomically(o.out + "/truth.json", truth.dump(2) + "\n", &error))
    return fail(SynthStatus::kIoError, error);
  if (result.status == SynthStatus::kOk)
    result.message = "wrote " + std::to_string(written) + " " +
                     (o.format == SynthFormat::kVideo ? "videos" : image ? "images" : "profiles") +
                     ", " + manifest + " and truth.json into " + o.out;
  return result;
}

SynthResult Synthesize(const SynthOptions& options) {
  const SynthResult solved = SolveSynth(options);
  if (solved.status == SynthStatus::kInvalidOptions) return solved;
  return WriteSynthFolder(options, solved);
}

}  // namespace capfit
