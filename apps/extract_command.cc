#include "apps/extract_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "apps/command_args.h"
#include "apps/exit_codes.h"

#if CAPFIT_WITH_OPENCV
#include "data/extract.h"
#include "data/extract_folder.h"
#include "data/extract_sidecar.h"
#include "data/image_io.h"
#endif

CLI::App* AddExtractCommand(CLI::App* app, ExtractArgs& a) {
  CLI::App* cmd = app->add_subcommand(
      "extract",
      "Capsule outlines from a video's frames (image files or a video) as a capsule folder "
      "(needs OpenCV; docs/images.md)");
  cmd->add_option("frames", a.frames, "Image files (PNG, TIFF, BMP) or a video, in frame order")
      ->required();
  cmd->add_option("--out", a.out,
                  "The capsule folder to write (created if missing; an existing one is written "
                  "over, unless --append)")
      ->required();
  cmd->add_flag("--append", a.append,
                "Add the frames to the capsule folder --out as more profiles, with this run's "
                "flow condition (same pixel size and tube; a folder without capsule.toml is "
                "written as new)");
  cmd->add_option("--background", a.background,
                  "Background image without the capsule (default: the frames' median)");
  cmd->add_option("--background-from", a.background_from,
                  "Without --background: frames (their median; the capsule must move by more "
                  "than its length), axial (each frame's median along the axis), auto (the "
                  "default: frames from 3 frames on unless their median keeps part of the "
                  "capsule, else axial)")
      ->check(CLI::IsMember({"auto", "frames", "axial"}));
  cmd->add_option("--correction", a.correction,
                  "Background removal: subtract (default) or divide (uneven illumination)")
      ->check(CLI::IsMember({"subtract", "divide"}));
  CLI::Option* radius =
      cmd->add_option("--tube-radius-px", a.tube_radius_px, "Tube radius in px (default: found)");
  CLI::Option* axis = cmd->add_option("--axis-px", a.axis_px, "y of the tube axis in px");
  radius->needs(axis);
  axis->needs(radius);
  cmd->add_option("--pixel-size", a.pixel_size,
                  "Length of a pixel: 'VALUE [UNIT]', unit nm, um, mm or m (default m)");
  cmd->add_option("--flow-rate", a.flow_rate,
                  "Flow rate Q: 'VALUE [UNIT]', e.g. '2 uL/min' (default m3/s)");
  cmd->add_option("--viscosity", a.viscosity,
                  "Viscosity mu of the fluid: 'VALUE [UNIT]', e.g. '1 mPa s' (default Pa s)");
  cmd->add_option("--eps", a.eps, "Capillary number eps of every frame, instead of Q and mu");
  cmd->add_option("--sidecar", a.sidecar,
                  "TOML file with pixel_size, Q, mu or eps, id, source, flow_direction (the "
                  "flags override it)");
  cmd->add_option("--id", a.id, "Capsule id (default: the folder's name)");
  cmd->add_option("--flow-direction", a.flow_direction,
                  "+x or -x (default: the capsule's motion in the frames)")
      ->check(CLI::IsMember({"+x", "-x"}));
  return cmd;
}

#if CAPFIT_WITH_OPENCV
namespace {

// "2 uL/min" -> {2, "uL/min"}; a bare number takes si_unit.
bool ParseQuantity(const std::string& text, const char* si_unit, capfit::ExtractQuantity* q) {
  if (text.empty()) return true;
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value)) return false;
  std::string unit(end);
  unit.erase(0, unit.find_first_not_of(" \t"));
  unit.erase(unit.find_last_not_of(" \t") + 1);
  *q = {value, unit.empty() ? si_unit : unit};
  return true;
}

int ReadExitCode(capfit::ImageReadFailure failure) {
  switch (failure) {
    case capfit::ImageReadFailure::kNone:
      return kOk;
    case capfit::ImageReadFailure::kNoInput:
      return kUsage;
    case capfit::ImageReadFailure::kNotFound:
      return kIoError;
    default:  // the file is there, but not frames capfit can measure
      return kInvalidData;
  }
}

int WriteExitCode(capfit::ExtractWriteStatus status) {
  switch (status) {
    case capfit::ExtractWriteStatus::kOk:
      return kOk;
    case capfit::ExtractWriteStatus::kInvalidOptions:
      return kUsage;
    case capfit::ExtractWriteStatus::kIoError:
      return kIoError;
    case capfit::ExtractWriteStatus::kNotAppendable:
    case capfit::ExtractWriteStatus::kMismatch:
      return kInvalidData;
  }
  return kInvalidData;
}

}  // namespace

int RunExtract(const ExtractArgs& a) {
  capfit::ExtractFolderOptions folder;
  folder.out = a.out;
  folder.append = a.append;
  if (!a.sidecar.empty()) {
    const capfit::SidecarResult s = capfit::ReadExtractSidecar(a.sidecar, &folder);
    if (!s.ok())
      return Fail(s.message, s.status == capfit::SidecarStatus::kIoError ? kIoError : kInvalidData);
  }
  if (!ParseQuantity(a.pixel_size, "m", &folder.pixel_size))
    return Fail("--pixel-size: expected 'VALUE [UNIT]', found '" + a.pixel_size + "'", kUsage);
  if (!ParseQuantity(a.flow_rate, "m3/s", &folder.flow_rate))
    return Fail("--flow-rate: expected 'VALUE [UNIT]', found '" + a.flow_rate + "'", kUsage);
  if (!ParseQuantity(a.viscosity, "Pa s", &folder.viscosity))
    return Fail("--viscosity: expected 'VALUE [UNIT]', found '" + a.viscosity + "'", kUsage);
  if (!std::isnan(a.eps)) folder.eps = a.eps;
  if (!a.id.empty()) folder.id = a.id;
  if (!a.flow_direction.empty()) folder.flow_direction = a.flow_direction == "+x" ? +1 : -1;
  if (const capfit::ExtractWriteResult check = capfit::CheckExtractFolderOptions(folder);
      !check.ok() && check.status != capfit::ExtractWriteStatus::kInvalidOptions)
    return Fail(check.message, WriteExitCode(check.status));
  else if (!check.ok())
    return Fail(
        "the capsule.toml these flags give is not valid (--pixel-size, --flow-rate, "
        "--viscosity, --eps, --sidecar):\n" +
            check.message,
        kUsage);

  capfit::ExtractOptions options;
  options.background.correction = a.correction == "divide"
                                      ? capfit::BackgroundCorrection::kDivide
                                      : capfit::BackgroundCorrection::kSubtract;
  capfit::ParseBackgroundSource(a.background_from, &options.background_source);  // by CLI11
  options.tube_radius_px = a.tube_radius_px;
  options.axis_px = a.axis_px;
  if (std::string error; !options.IsValid(&error)) return Fail(error, kUsage);
  if (!a.background.empty()) {
    capfit::FrameReadResult b = capfit::ReadFrames({a.background});
    if (!b.ok()) return Fail("--background: " + b.message, ReadExitCode(b.failure));
    if (b.frames.size() != 1)
      return Fail("--background " + a.background + ": " + std::to_string(b.frames.size()) +
                      " frames: expected one image",
                  kInvalidData);
    options.background_image = std::move(b.frames[0].value);
  }
  const capfit::FrameReadResult frames = capfit::ReadFrames(a.frames);
  if (!frames.ok()) return Fail(frames.message, ReadExitCode(frames.failure));
  std::printf("%zu frames of %d x %d px\n", frames.frames.size(), frames.frames[0].cols(),
              frames.frames[0].rows());

  const capfit::ExtractResult r = capfit::ExtractCapsule(frames.frames, frames.names, options);
  if (r.status == capfit::ExtractStatus::kInvalidOptions) return Fail(r.message, kUsage);
  if (!r.tube.ok() || r.status == capfit::ExtractStatus::kNoFrames ||
      r.status == capfit::ExtractStatus::kBackgroundFailed)
    return Fail(r.message, kInvalidData);
  std::printf("background: %s\ntube: %s\n", r.background.c_str(), r.tube.BriefReport().c_str());
  for (const capfit::FrameOutline& f : r.frames)
    std::printf("%s: %s%s\n", f.name.c_str(), f.outline.ok() ? "" : "skipped, ",
                f.outline.BriefReport().c_str());
  if (!r.ok()) return Fail(r.message, kInvalidData);
  std::printf("%s\n%s\n", r.BriefReport().c_str(), r.steady.BriefReport().c_str());
  if (r.steady.status == capfit::SteadyStatus::kNotSteady)
    std::fprintf(stderr, "%s: warning: %s\n", g_command.c_str(), r.steady.message.c_str());

  const capfit::ExtractWriteResult w = capfit::WriteExtractedCapsule(r, folder);
  if (!w.ok()) return Fail(w.message, WriteExitCode(w.status));
  if (w.appended)
    std::printf(
        "appended %d profiles to %s, capsule.toml updated (check it with capfit import %s)\n",
        r.accepted, a.out.c_str(), a.out.c_str());
  else
    std::printf("wrote %d profiles and capsule.toml to %s (check it with capfit import %s)\n",
                r.accepted, a.out.c_str(), a.out.c_str());
  return kOk;
}

#else

int RunExtract(const ExtractArgs&) {
  return Fail(
      "capfit was built without OpenCV (CAPFIT_WITH_OPENCV): extract needs it; "
      "scripts/install-deps.sh installs it, then configure with -DCAPFIT_WITH_OPENCV=ON",
      kNotBuilt);
}

#endif
