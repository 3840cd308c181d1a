// `capfit import` (check a capsule folder and print what was understood) and `capfit synth`
// (flags onto SynthOptions, inverse/synth.h).
#ifndef CAPFIT_APPS_FOLDER_COMMANDS_H_
#define CAPFIT_APPS_FOLDER_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <string>

#include "apps/command_args.h"
#include "inverse/synth.h"

struct SynthArgs {
  SolveArgs law;
  std::string eps, outline = "full", format = "csv", flow = "eps", noise = "normal";
  std::string noise_model = "gaussian";  // of the image formats' pixel noise
  double pixel_size = 0.0;  // in R; > 0 rounds to pixel centres
  capfit::SynthOptions options;
};

// Registers `synth` and its flags on app, into synth.
CLI::App* AddSynthCommand(CLI::App* app, SynthArgs& synth);
int RunSynth(SynthArgs& a);
// capfit import: everything in file units, as read, then a/R as the fit sees it; errors name file,
// line and manifest key.
int RunImport(const std::string& folder);

#endif  // CAPFIT_APPS_FOLDER_COMMANDS_H_
