#include "apps/sweep_command.h"

#include <algorithm>
#include <cstdio>

#include "apps/exit_codes.h"
#include "apps/interrupt.h"
#include "apps/shard_option.h"
#include "forward/presets.h"
#include "inverse/sweep_batch.h"

// capfit sweep and capfit atlas build: flags onto SweepBatchOptions; the work is in
// inverse/sweep_batch.h.
int Sweep(const SweepArgs& a) {
  capfit::SweepBatchOptions o;
  const std::string default_param = a.base.law == "es" ? "3" : a.base.law == "mr" ? "0" : "1";
  if (!ParseList(a.law_params.empty() ? default_param : a.law_params, &o.law_parameters) ||
      !ParseList(a.alphas, &o.alphas) || !ParseList(a.sizes, &o.sizes) || !ParseList(a.eps, &o.eps))
    return Fail("lists are 'a,b,c' or 'start:stop:step'", kUsage);
  std::sort(o.eps.begin(), o.eps.end());
  std::string error;
  if (!ResolveShard(a.shard_given, a.shard, &o.shard, &error)) return Fail(error, kUsage);
  capfit::ParseLawFamily(a.base.law, &o.law);  // checked by CLI11
  if (!SolverSetup(a.base, &o.solver, &error)) return Fail(error, kUsage);
  o.solver.stop = Interrupted;
  o.bending = a.base.bending;
  o.preset = a.base.preset;
  o.method = a.base.method;
  o.out = a.out;
  o.jobs = a.jobs;
  o.curve_points = a.curve_points;
  o.command = a.command;
  if (!a.quiet) o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const capfit::SweepBatchResult r = capfit::RunSweepBatch(o);
  switch (r.status) {
    case capfit::SweepBatchStatus::kInvalidOptions:
      return Fail(r.message, kUsage);
    case capfit::SweepBatchStatus::kIoError:
      return Fail(r.message, kIoError);
    case capfit::SweepBatchStatus::kInterrupted:
      std::fprintf(stderr, "%s: interrupted; %d of %d branches finished and written to %s\n",
                   g_command.c_str(), r.finished, r.branches, r.out.c_str());
      return kInterrupted;
    case capfit::SweepBatchStatus::kDone:
      break;
  }
  std::printf(
      "%d of %d points steady (%d of %d branches reused); wrote %s/sweep.csv and "
      "%s/sweep.h5\n",
      r.steady, r.points, r.reused, r.branches, r.out.c_str(), r.out.c_str());
  return kOk;
}

CLI::Option* AddSweepOptions(CLI::App* cmd, SweepArgs& sweep, const std::string& law_param) {
  cmd->add_option("--law", sweep.base.law, "Membrane law: sk, mr, nh, es")
      ->check(CLI::IsMember({"sk", "mr", "nh", "es"}));
  cmd->add_option(law_param, sweep.law_params,
                  "C (sk), A (es) or Psi (mr): list or start:stop:step");
  cmd->add_option("--alpha", sweep.alphas, "Pre-inflations: list or start:stop:step");
  cmd->add_option("--size", sweep.sizes, "a/R values")->required();
  cmd->add_option("--eps", sweep.eps, "Capillary numbers (solved in increasing order)")->required();
  cmd->add_option("--bending", sweep.base.bending, "Bending modulus B");
  cmd->add_option("--preset", sweep.base.preset, "Resolution preset: fast, standard, fine, extra")
      ->check(CLI::IsMember(capfit::PresetNames()));
  cmd->add_option("--out", sweep.out, "Output folder")->required();
  cmd->add_option("--jobs", sweep.jobs, "Branches solved in parallel (threads)")
      ->check(CLI::Range(1, 64));
  CLI::Option* shard = AddShardOption(cmd, &sweep.shard, "branches");
  cmd->add_flag("--quiet", sweep.quiet, "No progress lines");
  return shard;
}
