// `capfit extract FRAMES... --out CAPSULE_DIR`: a capsule's outlines from the frames of a video
// (image files or a video file) written as a capsule folder (docs/images.md). Flags onto the
// options of data/extract.h and data/extract_folder.h; the frames are read by data/image_io.h.
// Without OpenCV (CAPFIT_WITH_OPENCV off) the subcommand exists and exits with kNotBuilt.
#ifndef CAPFIT_APPS_EXTRACT_COMMAND_H_
#define CAPFIT_APPS_EXTRACT_COMMAND_H_

#include <CLI/CLI.hpp>
#include <limits>
#include <string>
#include <vector>

struct ExtractArgs {
  std::vector<std::string> frames;
  std::string out, background, background_from = "auto", correction = "subtract", sidecar, id;
  std::string flow_direction;
  // "VALUE [UNIT]", the unit as in capsule.toml (docs/formats.md); without one, SI.
  std::string pixel_size, flow_rate, viscosity;
  double tube_radius_px = std::numeric_limits<double>::quiet_NaN();
  double axis_px = std::numeric_limits<double>::quiet_NaN();
  double eps = std::numeric_limits<double>::quiet_NaN();
  bool append = false;  // add the frames to the capsule folder --out as more profiles
};

CLI::App* AddExtractCommand(CLI::App* app, ExtractArgs& args);
int RunExtract(const ExtractArgs& args);

#endif  // CAPFIT_APPS_EXTRACT_COMMAND_H_
