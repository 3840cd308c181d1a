// `capfit fit PATH`: the fit of every capsule folder under PATH (inverse/fit.h), with its output
// files (data/fit_io.h, data/fit_report.h) and a resumable batch: each finished capsule's result
// is kept in OUT/capsules/, so that a rerun skips it while its folder and the options are
// unchanged. SIGINT or SIGTERM (apps/interrupt.h) stops it after writing the finished capsules.
#ifndef CAPFIT_APPS_FIT_COMMAND_H_
#define CAPFIT_APPS_FIT_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "inverse/fit.h"

struct FitArgs {
  std::string path;
  std::string laws = "sk,mr,es,nh";
  std::string backend = "ceres";
  std::string jacobian = "differences";
  std::string metric = "rms_closest_point";
  std::string preset = "standard";
  std::string out = "capfit-fit";
  int jobs = 1;
  double max_seconds = capfit::FitOptions{}.max_wall_seconds;  // per capsule and law; 0: none
  int starts = capfit::FitOptions{}.starts;                    // per law, before it is given up
  bool free_eps = false;
  bool quiet = false;
  std::vector<std::string> atlases;  // --atlas files (capfit atlas build), one per law
  std::string shard;                 // --shard K/N
  bool shard_given = false;          // --shard on the command line (else the SLURM variables)
};

// Registers the subcommand's flags on cmd; returns --shard.
CLI::Option* AddFitOptions(CLI::App* cmd, FitArgs& args);
// Runs it; returns the exit code (apps/exit_codes.h).
int RunFit(const FitArgs& args);

#endif  // CAPFIT_APPS_FIT_COMMAND_H_
