// capfit: steady capsules in a tube, and the inverse analysis of their profiles.
//
// Sample runs:
//   capfit solve --law sk --C 1 --alpha 0.025 --size 0.8 --eps 0.06 --json
//   capfit solve --law nh --alpha 0.03 --size 0.83 --eps 0.1 --profile-out nh.csv
//   capfit solve --law rigid --size 0.8 --json
//   capfit critical --law sk --C 1 --alpha 0.025 --size 0.8 --json
//   capfit sweep --law sk --alpha 0,0.025 --size 0.8 --eps 0.01:0.05:0.01 --out sweep1
//   capfit sweep --law sk --alpha 0,0.025 --size 0.8 --eps 0.01:0.05:0.01 --shard 0/2 --out s2
//   capfit merge s2
//   capfit atlas build --law sk --C 0.5,1,2 --alpha 0.01:0.05:0.01 --size 0.8,0.85 --eps 0.02:0.08:0.02 --out a1
//   capfit fit caps1 --laws sk --atlas a1 --out fit2
//   capfit fit data/examples --jobs 2 --out fit1
//   capfit fit data/examples --shard 0/4 --out fit4 (and 1/4, 2/4, 3/4), then capfit merge fit4
//   capfit import tests/data/capsules/good
//   capfit synth --law sk --alpha 0.03 --size 0.83 --eps 0.06,0.24 --sigma 0.005 --out caps1
//   capfit extract run.avi --pixel-size "0.5 um" --flow-rate "2 uL/min" --viscosity "1 mPa s"
//       --out caps2
//
// Description:
//   fit       fits every capsule folder under PATH with each candidate law (inverse/fit.h) and
//             writes results.json, results.csv, results-best.csv, results.h5 and report.html
//             into --out;
//             --shard K/N (default from a Slurm job array): only shard K's capsule folders,
//             into OUT/shard-K-of-N/ (combine with capfit merge OUT; docs/scaling.md).
//   solve     one forward solve; prints the result (one JSON object with --json).
//   critical  the critical capillary number eps_c where the rear curvature changes sign.
//   sweep     a grid over law parameter, alpha, a/R and eps, solved with continuation in eps;
//             writes sweep.csv and sweep.h5 (descriptors, status, profiles, units) into --out.
//             --jobs N: branches on N threads; --shard K/N (default from a Slurm job array):
//             only shard K's branches, into OUT/shard-K-of-N/ (docs/scaling.md).
//   atlas build  a sweep of one law written as a shape atlas (sweep.h5 with curves resampled by
//             arc length, chunked and compressed, and its metadata; docs/atlas.md), for
//             capfit fit --atlas; takes the sweep's flags, --shard and --jobs included.
//   merge     combines a sharded fit's shards into OUT/results.* and report.html,
//             or the shards' sweep.h5 files (of a sweep or an atlas) into OUT/sweep.h5 and
//             OUT/sweep.csv, equal to the run whole; refuses (exit 6) a missing, duplicated,
//             incomplete or foreign shard.
//   import    checks a capsule folder (capsule.toml and its profiles, docs/formats.md) and prints
//             what it understood, in file units, and the capsule's a/R from its profiles.
//   synth     solves a capsule at several eps and writes its profiles as a digitised capsule
//             folder (profile files in pixels, capsule.toml, truth.json); inverse/synth.h.
//   extract   capsule outlines from a video's frames (background, tube walls, sub-pixel
//             outlines, steady check) written as a capsule folder; data/extract.h (OpenCV).
//
// Exit codes: 0 steady result, 2 invalid command line or parameter, 3 the solver did not
// converge, 4 an output file could not be written (or an input file read), 5 no steady state
// exists (the capsule keeps elongating), 6 invalid input data (a manifest or profile file, or
// shards that do not make one whole fit or sweep; for extract: frames it cannot measure), 7 a
// subcommand this build lacks (extract without OpenCV), 130 fit or sweep stopped by SIGINT or
// SIGTERM (what was finished is written; apps/interrupt.h).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_args.h"
#include "apps/exit_codes.h"
#include "apps/extract_command.h"
#include "apps/fit_command.h"
#include "apps/folder_commands.h"
#include "apps/interrupt.h"
#include "apps/merge_command.h"
#include "apps/sweep_command.h"
#include "data/result_io.h"
#include "data/units.h"
#include "forward/capsule.h"
#include "forward/critical.h"
#include "forward/presets.h"
#include "forward/rigid_sphere.h"

namespace {

int SolveRigid(const SolveArgs& args) {
  capfit::RigidSphereOptions options;
  options.size = args.size;
  options.tube.end_gap = args.end_gap;
  std::string error;
  if (!capfit::ApplyPreset(args.preset, &options, &error)) return Fail(error, kUsage);
  OverrideWallH(args, &options.tube);
  if (!options.IsValid(&error)) return Fail(error, kUsage);
  const auto start = std::chrono::steady_clock::now();
  const capfit::RigidSphereResult r = capfit::SolveRigidSphereInTube(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.json) {
    nlohmann::json j = capfit::ToJson(r);
    j["size"] = args.size;
    j["preset"] = args.preset;
    j["wall_seconds"] = seconds;
    std::cout << j.dump(2) << "\n";
  } else if (r.status == capfit::SolveStatus::kSteady) {
    std::printf("status %s\nU/V    %.10f\ndp     %.10f  (reciprocal identity: %.10f)\nunits: %s\n",
                capfit::ToString(r.status), r.U, r.dp, r.dp_reciprocal, capfit::kUnitsNote);
  } else {
    std::printf("status %s: %s\n", capfit::ToString(r.status), r.message.c_str());
  }
  if (r.status != capfit::SolveStatus::kSteady) return kNotConverged;
  return WriteOut(args.profile_out, capfit::RigidSphereTractionCsv(r));
}

int SolveCapsule(const SolveArgs& args) {
  capfit::CapsuleSolverOptions options;
  capfit::CapsuleParameters p;
  std::string error;
  if (!CapsuleSetup(args, args.eps, &options, &p, &error)) return Fail(error, kUsage);
  capfit::CapsuleSolver solver(options);
  const capfit::CapsuleSolution s = solver.Solve(p);
  if (args.json) {
    nlohmann::json j = capfit::ToJson(s);
    j["preset"] = args.preset;
    std::cout << j.dump(2) << "\n";
  } else if (s.status == capfit::SolveStatus::kSteady) {
    std::printf("status %s (%s, alpha %g, a/R %g, eps %g)\n", capfit::ToString(s.status),
                capfit::LawLabel(p.law).c_str(), p.alpha, p.size, p.eps);
    std::printf("Lx %.6f  Ly %.6f  Lfr %.6f  Lm %.6f\nCf %.6f  Cr %.6f\n", s.Lx, s.Ly, s.Lfr, s.Lm,
                s.Cf, s.Cr);
    std::printf("T1f %.6f  T1r %.6f  T1max %.6f  lambda1_max %.6f\n", s.T1f, s.T1r, s.T1max,
                s.lambda1_max);
    std::printf("U/V %.8f  dp %.8f  volume error %.1e  (%d iterations, %.2f s: %s)\nunits: %s\n",
                s.U, s.dp, s.volume_error, s.iterations, s.wall_seconds,
                s.cost.BriefReport().c_str(), capfit::kUnitsNote);
  } else {
    std::printf("status %s: %s\n", capfit::ToString(s.status), s.message.c_str());
  }
  if (s.status == capfit::SolveStatus::kNoSteadyState) return kNoSteadyState;
  if (s.status != capfit::SolveStatus::kSteady) return kNotConverged;
  return WriteOut(args.profile_out, capfit::CapsuleProfileCsv(s));
}

int Critical(const SolveArgs& args) {
  capfit::CapsuleSolverOptions options;
  capfit::CapsuleParameters p;
  std::string error;
  if (!CapsuleSetup(args, capfit::CriticalOptions{}.eps_start, &options, &p, &error))
    return Fail(error, kUsage);
  const capfit::CriticalResult r = capfit::FindCriticalCapillary(options, p);
  const bool found = r.status == capfit::SolveStatus::kSteady;
  if (args.json) {
    nlohmann::json j;
    j["status"] = found ? "found" : "not_found";
    j["message"] = r.message;
    j["law"] = capfit::LawLabel(p.law);
    j["alpha"] = p.alpha;
    j["size"] = p.size;
    if (found) {
      j["transition"] = capfit::ToString(r.transition);
      j["eps_c"] = r.eps_c;
      j["eps_lo"] = r.eps_lo;
      j["eps_hi"] = r.eps_hi;
    }
    j["solves"] = r.solves;
    j["wall_seconds"] = r.wall_seconds;
    j["preset"] = args.preset;
    std::cout << j.dump(2) << "\n";
  } else if (found) {
    std::printf("eps_c %.5f  (%s: a stable slug at %.5f, none at %.5f; %d solves, %.1f s)\n",
                r.eps_c, r.message.c_str(), r.eps_lo, r.eps_hi, r.solves, r.wall_seconds);
  } else {
    std::printf("eps_c not found: %s\n", r.message.c_str());
  }
  return found ? kOk : kNotConverged;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"capfit: steady capsules in a tube and the inverse analysis of their profiles"};
  app.require_subcommand(1);

  SolveArgs solve;
  FitArgs fit;
  CLI::App* fit_cmd =
      app.add_subcommand("fit", "Fit alpha, eps or G_s, K_s/G_s and the law to capsule folders");
  CLI::Option* fit_shard_opt = AddFitOptions(fit_cmd, fit);
  CLI::App* cmd = app.add_subcommand("solve", "One forward solve: a capsule (or rigid sphere) in the tube");
  AddCapsuleOptions(cmd, solve, {"sk", "mr", "nh", "es", "rigid"});
  cmd->add_option("--eps", solve.eps, "Capillary number eps = mu Q/(pi R^2 G_s)");
  cmd->add_option("--method", solve.method,
                  "newton (default) or explicit (the paper's time integration, slow reference)")
      ->check(CLI::IsMember({"newton", "explicit"}));
  cmd->add_option("--profile-out", solve.profile_out, "Write the steady profile (or sphere tractions) as CSV");
  // Resolution studies (docs/accuracy.md): one setting of the preset replaced.
  cmd->add_option("--intervals", solve.intervals,
                  "Membrane intervals N to start from, instead of the preset's (capsules)")
      ->check(CLI::Range(8, 512));
  cmd->add_option("--wall-h", solve.wall_h,
                  "Wall element length alongside the object in R, instead of the preset's, kept "
                  "as given (capsules: no refinement for the film at the wall)")
      ->check(CLI::Range(1e-3, 1.0));

  SolveArgs critical;
  CLI::App* crit = app.add_subcommand("critical", "Critical capillary number eps_c (slug to parachute)");
  AddCapsuleOptions(crit, critical, {"sk", "mr", "nh", "es"});

  SweepArgs sweep;
  CLI::App* sweep_cmd = app.add_subcommand("sweep", "A grid of steady solves, continued in eps");
  CLI::Option* shard_opt = AddSweepOptions(sweep_cmd, sweep, "--law-param");

  SweepArgs atlas;
  atlas.curve_points = 200;
  CLI::App* atlas_cmd = app.add_subcommand("atlas", "Shape atlases for capfit fit --atlas");
  atlas_cmd->require_subcommand(1);
  CLI::App* atlas_build = atlas_cmd->add_subcommand(
      "build",
      "A grid of steady shapes for one law (capfit sweep's grid, continued in eps) as an atlas: "
      "OUT/sweep.h5 with curves resampled by arc length and the atlas's metadata");
  CLI::Option* atlas_shard_opt =
      AddSweepOptions(atlas_build, atlas, "--law-param,--C,--A,--psi");
  atlas_build->add_option("--points", atlas.curve_points, "Points per stored curve")
      ->check(CLI::Range(8, 10000));

  std::string merge_out;
  std::vector<std::string> merge_inputs;
  CLI::App* merge_cmd = app.add_subcommand(
      "merge",
      "Combine a sharded fit's shards (capfit fit --shard) into OUT/results.* and report.html, "
      "or a sharded sweep's (capfit sweep --shard) into OUT/sweep.h5 and sweep.csv; exit 6 "
      "(nothing written) if a shard is missing, duplicated, incomplete or of another run");
  merge_cmd->add_option("out", merge_out, "Output folder")->required();
  merge_cmd->add_option("inputs", merge_inputs,
                        "Shard folders (a fit shard's), shard files (a sweep shard's sweep.h5), or "
                        "folders standing for their shard-K-of-N/ folders; default: OUT");

  std::string import_folder;
  CLI::App* import_cmd =
      app.add_subcommand("import", "Check a capsule folder (capsule.toml and its profiles)");
  import_cmd->add_option("folder", import_folder, "Folder with capsule.toml")->required();

  SynthArgs synth;
  CLI::App* synth_cmd = AddSynthCommand(&app, synth);

  ExtractArgs extract;
  CLI::App* extract_cmd = AddExtractCommand(&app, extract);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  for (CLI::App* sub : app.get_subcommands()) g_command = "capfit " + sub->get_name();
  sweep.shard_given = shard_opt->count() > 0;
  fit.shard_given = fit_shard_opt->count() > 0;
  atlas.shard_given = atlas_shard_opt->count() > 0;
  if (atlas_build->parsed()) {
    g_command = "capfit atlas build";
    for (int i = 0; i < argc; ++i) atlas.command += (i ? " " : "") + std::string(argv[i]);
  }
  if (fit_cmd->parsed() || sweep_cmd->parsed() || atlas_build->parsed())
    InstallInterruptHandlers();
  if (fit_cmd->parsed()) return RunFit(fit);
  if (cmd->parsed()) return solve.law == "rigid" ? SolveRigid(solve) : SolveCapsule(solve);
  if (crit->parsed()) return Critical(critical);
  if (sweep_cmd->parsed()) return Sweep(sweep);
  if (atlas_build->parsed()) return Sweep(atlas);
  if (merge_cmd->parsed()) return Merge(merge_out, merge_inputs);
  if (import_cmd->parsed()) return RunImport(import_folder);
  if (synth_cmd->parsed()) return RunSynth(synth);
  if (extract_cmd->parsed()) return RunExtract(extract);
  return kUsage;
}
