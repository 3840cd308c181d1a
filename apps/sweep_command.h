// `capfit sweep` and `capfit atlas build`: flags onto SweepBatchOptions (inverse/sweep_batch.h).
#ifndef CAPFIT_APPS_SWEEP_COMMAND_H_
#define CAPFIT_APPS_SWEEP_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "apps/command_args.h"

struct SweepArgs {
  SolveArgs base;
  std::string law_params = "", alphas = "0", sizes = "", eps = "", out, shard;
  bool shard_given = false;  // --shard on the command line (else the SLURM variables decide)
  int jobs = 1;
  bool quiet = false;
  // capfit atlas build: the sweep's files with an atlas's part (data/sweep_io.h).
  int curve_points = 0;  // > 0: an atlas, with this many points per curve
  std::string command;   // the command line, recorded in the atlas
};

// The grid and run flags of capfit sweep and capfit atlas build; returns --shard.
CLI::Option* AddSweepOptions(CLI::App* cmd, SweepArgs& sweep, const std::string& law_param);
int Sweep(const SweepArgs& a);

#endif  // CAPFIT_APPS_SWEEP_COMMAND_H_
