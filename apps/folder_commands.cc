#include "apps/folder_commands.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "apps/exit_codes.h"
#include "data/manifest.h"
#include "data/measured_capsule_io.h"
#include "forward/presets.h"

CLI::App* AddSynthCommand(CLI::App* app, SynthArgs& synth) {
  CLI::App* synth_cmd = app->add_subcommand(
      "synth", "Synthetic capsule folder: model profiles as digitised files, manifest, truth.json");
  synth_cmd->add_option("--law", synth.law.law, "Membrane law: sk, mr, nh, es")
      ->check(CLI::IsMember({"sk", "mr", "nh", "es"}));
  synth_cmd->add_option("--C", synth.law.C, "Skalak C (K_s/G_s = 1 + 2C)");
  synth_cmd->add_option("--A", synth.law.A, "Evans-Skalak A (K_s/G_s = A)");
  synth_cmd->add_option("--psi", synth.law.psi, "Mooney-Rivlin Psi in [0, 1]");
  synth_cmd->add_option("--alpha", synth.law.alpha, "Pre-inflation alpha (0.03 is 3%)")->required();
  synth_cmd->add_option("--size", synth.law.size, "a/R")->required();
  synth_cmd
      ->add_option("--eps", synth.eps,
                   "Capillary numbers: list or start:stop:step (solved ascending)")
      ->required();
  synth_cmd->add_option("--bending", synth.law.bending, "Bending modulus B = B_s/(G_s R^2)");
  synth_cmd
      ->add_option("--preset", synth.law.preset, "Resolution preset: fast, standard, fine, extra")
      ->check(CLI::IsMember(capfit::PresetNames()));
  synth_cmd->add_option("--sigma", synth.options.sigma,
                        "Gaussian noise level, in R (the points' RMS distance from the curve)");
  synth_cmd
      ->add_option("--noise", synth.noise,
                   "normal: along the curve's normal; isotropic: independent in x and y")
      ->check(CLI::IsMember({"normal", "isotropic"}));
  CLI::Option* pixel_size =
      synth_cmd->add_option("--pixel-size", synth.pixel_size,
                            "Pixel size in R: scale 1/P px per R, points rounded to pixel centres");
  synth_cmd
      ->add_option("--pixels-per-R", synth.options.pixels_per_R,
                   "Scale in px per R (default 100), no rounding")
      ->excludes(pixel_size);
  synth_cmd->add_option("--outline", synth.outline, "full (both sides of the axis) or half")
      ->check(CLI::IsMember({"full", "half"}));
  synth_cmd
      ->add_option("--format", synth.format,
                   "Profile files: csv, wpd-csv, wpd-json; or rendered pictures (needs OpenCV): "
                   "png, tiff, video (an MJPG AVI per eps)")
      ->check(CLI::IsMember({"csv", "wpd-csv", "wpd-json", "png", "tiff", "video"}));
  // The pictures' appearance (data/capsule_image.h); lengths in px.
  capfit::CapsuleImageOptions& render = synth.options.image.render;
  synth_cmd->add_option("--line-width", render.line_width, "Width of the dark lines, px (2)");
  synth_cmd->add_option("--blur", render.blur_sigma, "Gaussian blur sigma, px (1.5)");
  synth_cmd->add_option("--image-noise", render.noise,
                        "Pixel noise std at the background, fraction of the contrast (0)");
  synth_cmd->add_option("--noise-model", synth.noise_model, "gaussian, or shot (variance ~ I)")
      ->check(CLI::IsMember({"gaussian", "shot"}));
  synth_cmd->add_option("--gradient-x", render.gradient_x,
                        "Illumination change across the width, relative (0)");
  synth_cmd->add_option("--gradient-y", render.gradient_y,
                        "Illumination change across the height, relative (0)");
  synth_cmd->add_option("--texture", render.texture,
                        "Background texture RMS, fraction of the contrast (0)");
  synth_cmd->add_option("--texture-scale", render.texture_scale, "Texture wavelength, px (40)");
  synth_cmd->add_option("--bits", render.bits, "Bit depth of png and tiff: 8 or 16 (8)")
      ->check(CLI::IsMember({8, 16}));
  synth_cmd->add_option("--frames", synth.options.image.frames, "Frames per video (5)");
  synth_cmd->add_option("--frame-step", synth.options.image.frame_step,
                        "The capsule's move between video frames, in R (0.2)");
  synth_cmd->add_option("--fps", synth.options.image.fps, "Video frame rate (25)");
  synth_cmd->add_option("--points", synth.options.points, "Points per half-profile (default 150)");
  synth_cmd->add_option("--seed", synth.options.seed, "Seed of the noise (std::mt19937_64)");
  synth_cmd
      ->add_option("--flow", synth.flow,
                   "eps: eps per profile; Q: flow rate and viscosity (G_s unknown)")
      ->check(CLI::IsMember({"eps", "Q"}));
  synth_cmd->add_flag("--shuffle", synth.options.shuffle, "Write the points in random order");
  synth_cmd->add_option("--out", synth.options.out, "Output folder (created if missing)")
      ->required();
  synth_cmd->add_option("--id", synth.options.id, "Capsule id (default: the folder's name)");

  return synth_cmd;
}

int RunSynth(SynthArgs& a) {
  capfit::SynthOptions& o = a.options;
  if (!ParseList(a.eps, &o.eps))
    return Fail("--eps: expected 'a,b,c' or 'start:stop:step'", kUsage);
  o.capsule.law = MakeLaw(a.law);
  o.capsule.alpha = a.law.alpha;
  o.capsule.size = a.law.size;
  o.capsule.bending = a.law.bending;
  o.preset = a.law.preset;
  o.outline = a.outline == "half" ? capfit::Outline::kHalf : capfit::Outline::kFull;
  capfit::ParseSynthFormat(a.format, &o.format);  // checked by CLI11
  capfit::ParseSynthNoise(a.noise, &o.noise);     // checked by CLI11
  o.flow = a.flow == "Q" ? capfit::SynthFlow::kFlowRate : capfit::SynthFlow::kEps;
  capfit::ParseImageNoiseModel(a.noise_model, &o.image.render.noise_model);  // checked by CLI11
  if (a.pixel_size > 0) {
    o.pixels_per_R = 1.0 / a.pixel_size;
    o.round_to_pixels = !capfit::IsImageFormat(o.format);  // a picture is pixels already
  }
  std::string error;
  if (!o.IsValid(&error)) return Fail(error, kUsage);
  const capfit::SynthResult r = capfit::Synthesize(o);
  for (const capfit::SynthProfile& p : r.profiles)
    std::fprintf(stderr, "eps %g: %s (%.1f s)%s%s\n", p.eps, capfit::ToString(p.solution.status),
                 p.solution.wall_seconds, p.file.empty() ? "" : " -> ", p.file.c_str());
  switch (r.status) {
    case capfit::SynthStatus::kOk:
      std::printf("%s\n", r.message.c_str());
      return kOk;
    case capfit::SynthStatus::kInvalidOptions:
      return Fail(r.message, kUsage);
    case capfit::SynthStatus::kNotConverged:
      return Fail(r.message, kNotConverged);
    case capfit::SynthStatus::kNoSteadyState:
      return Fail(r.message, kNoSteadyState);
    case capfit::SynthStatus::kIoError:
      return Fail(r.message, kIoError);
  }
  return kUsage;
}

int RunImport(const std::string& folder) {
  const capfit::CapsuleFolder f = capfit::LoadCapsuleFolder(folder);
  const capfit::CapsuleManifest& m = f.manifest;
  const char* unit = capfit::ToString(m.units);
  if (!m.id.empty()) {
    std::printf("capsule %s%s%s\n", m.id.c_str(), m.source.empty() ? "" : ": ", m.source.c_str());
    std::printf("units %s", unit);
    if (m.pixel_size.Given())
      std::printf(" (pixel %g %s)", m.pixel_size.value, m.pixel_size.unit.c_str());
    std::printf(", image y %s, flow %s\n", m.image_y_down ? "down" : "up",
                m.flow_direction > 0 ? "+x" : "-x");
    std::printf("tube R %g %s, axis y = %g %s", m.R, unit, m.axis, unit);
    if (!std::isnan(m.wall_y[0]))
      std::printf(" (walls at y = %g and %g)", m.wall_y[0], m.wall_y[1]);
    std::printf("\n");
    if (!std::isnan(m.Ks_over_Gs)) std::printf("Ks/Gs %g\n", m.Ks_over_Gs);
    if (!std::isnan(m.a)) std::printf("a %g %s\n", m.a, unit);
    if (!std::isnan(m.sigma)) std::printf("sigma %g %s\n", m.sigma, unit);
  }
  long contours = 0, points = 0;
  for (std::size_t i = 0; i < m.profiles.size(); ++i) {
    const capfit::ProfileEntry& p = m.profiles[i];
    const capfit::ProfileReadResult& r = f.profiles[i];
    std::string flow;
    auto add = [&flow](const char* format, auto... values) {
      char buffer[160];
      std::snprintf(buffer, sizeof buffer, format, values...);
      flow += buffer;
    };
    if (!std::isnan(p.eps)) add(", eps %g", p.eps);
    if (!std::isnan(p.Ca)) add(", Ca %g", p.Ca);
    if (p.Q.Given()) add(", Q %g %s (%.4g m^3/s)", p.Q.value, p.Q.unit.c_str(), p.Q.si);
    if (p.mu.Given()) add(", mu %g %s (%.4g Pa s)", p.mu.value, p.mu.unit.c_str(), p.mu.si);
    std::printf("profile[%zu] %s: outline %s%s", i + 1, p.file.c_str(), capfit::ToString(p.outline),
                flow.c_str());
    if (!r.ok) {
      std::printf("; not read (errors below)\n");
      continue;
    }
    std::printf("\n  format %s (%s), %zu contour%s\n", capfit::ToString(r.format), r.layout.c_str(),
                r.contours.size(), r.contours.size() == 1 ? "" : "s");
    for (const capfit::RawContour& c : r.contours) {
      const Eigen::Vector2d lo = c.points.rowwise().minCoeff(), hi = c.points.rowwise().maxCoeff();
      std::printf("  contour '%s': %ld points, x %g .. %g, y %g .. %g %s\n", c.name.c_str(),
                  static_cast<long>(c.points.cols()), lo.x(), hi.x(), lo.y(), hi.y(), unit);
      ++contours;
      points += c.points.cols();
    }
  }
  bool io = false;
  for (const capfit::ReadError& e : f.errors) {
    std::cerr << g_command << ": " << e.ToString() << "\n";
    io = io || e.io;
  }
  if (!f.ok) {
    std::fprintf(stderr, "%s: %zu error%s in %s\n", g_command.c_str(), f.errors.size(),
                 f.errors.size() == 1 ? "" : "s", folder.c_str());
    return io ? kIoError : kInvalidData;
  }
  // The folder is valid; now in tube units, as the fit will see it.
  capfit::MeasuredCapsule capsule;
  std::vector<capfit::ReadError> geometry, warnings;
  const bool valid = capfit::ToMeasuredCapsule(f, &capsule, &geometry, &warnings);
  for (const capfit::ReadError& w : warnings)
    std::cerr << g_command << ": warning: " << w.ToString() << "\n";
  if (!valid) {
    for (const capfit::ReadError& e : geometry)
      std::cerr << g_command << ": " << e.ToString() << "\n";
    return kInvalidData;
  }
  std::printf("a/R %.4f (%s), spread %.2g (std of the profiles' volume radii)\n", capsule.size,
              std::isnan(m.a) ? "from the mean volume" : "from the manifest's a",
              capsule.size_spread);
  std::printf("ok: %zu profiles, %ld contours, %ld points\n", m.profiles.size(), contours, points);
  return kOk;
}
