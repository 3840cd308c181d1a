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
//   capfit import tests/data/capsules/good
//   capfit synth --law sk --alpha 0.03 --size 0.83 --eps 0.06,0.24 --sigma 0.005 --out caps1
//
// Description:
//   fit       fits every capsule folder under PATH with each candidate law (inverse/fit.h) and
//             writes results.json, results.csv, results.h5 and report.html into --out.
//   solve     one forward solve; prints the result (one JSON object with --json).
//   critical  the critical capillary number eps_c where the rear curvature changes sign.
//   sweep     a grid over law parameter, alpha, a/R and eps, solved with continuation in eps;
//             writes sweep.csv and sweep.h5 (descriptors, status, profiles, units) into --out.
//             --jobs N: branches on N threads; --shard K/N (default from a Slurm job array):
//             only shard K's branches, into OUT/shard-K-of-N/ (docs/scaling.md).
//   atlas build  a sweep of one law written as a shape atlas (sweep.h5 with curves resampled by
//             arc length, chunked and compressed, and its metadata; docs/atlas.md), for
//             capfit fit --atlas; takes the sweep's flags, --shard and --jobs included.
//   merge     combines the shards' sweep.h5 files (of a sweep or an atlas) into OUT/sweep.h5 and
//             OUT/sweep.csv, equal to the sweep run whole; refuses (exit 6) a missing,
//             duplicated or foreign shard.
//   import    checks a capsule folder (capsule.toml and its profiles, docs/formats.md) and prints
//             what it understood, in file units, and the capsule's a/R from its profiles.
//   synth     solves a capsule at several eps and writes its profiles as a digitised capsule
//             folder (profile files in pixels, capsule.toml, truth.json); inverse/synth.h.
//
// Exit codes: 0 steady result, 2 invalid command line or parameter, 3 the solver did not
// converge, 4 an output file could not be written (or an input file read), 5 no steady state
// exists (the capsule keeps elongating), 6 invalid input data (a manifest or profile file, or
// shard files that do not make one whole sweep), 130 fit or sweep stopped by SIGINT or SIGTERM
// (what was finished is written; apps/interrupt.h).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "apps/exit_codes.h"
#include "apps/fit_command.h"
#include "apps/interrupt.h"
#include "inverse/parallel.h"
#include "apps/shard_option.h"
#include "data/atomic_file.h"
#include "data/manifest.h"
#include "data/measured_capsule_io.h"
#include "data/result_io.h"
#include "data/sweep_io.h"
#include "inverse/synth.h"
#include "data/units.h"
#include "data/version.h"
#include "forward/capsule.h"
#include "forward/critical.h"
#include "forward/presets.h"
#include "forward/rigid_sphere.h"

namespace {

struct SolveArgs {
  std::string law = "sk";
  double C = 1.0, A = 3.0, psi = 0.0;
  double alpha = 0.0, size = 0.0, eps = 0.0, bending = 1e-5;
  std::string preset = "standard";
  std::string method = "newton";
  double end_gap = 4.0;
  int intervals = 0;    // > 0: the preset's membrane intervals N overridden
  double wall_h = 0.0;  // > 0: the preset's wall element length overridden
  bool json = false;
  std::string profile_out;
};

// The subcommand being run, for error messages.
std::string g_command = "capfit";

int Fail(const std::string& what, int code) {
  std::cerr << g_command << ": " << what << "\n";
  return code;
}

int WriteOut(const std::string& path, const std::string& content) {
  std::string error;
  if (!path.empty() && !capfit::WriteFileAtomically(path, content, &error)) return Fail(error, kIoError);
  return kOk;
}

// --wall-h in place of the preset's wall element length (the graded part grows from it). For a
// resolution study that wall is kept as given: a capsule's film check is off (no refinement).
void OverrideWallH(const SolveArgs& args, capfit::TubeOptions* tube,
                   capfit::CapsuleResolutionOptions* resolution = nullptr) {
  if (args.wall_h <= 0.0) return;
  tube->wall_h = args.wall_h;
  tube->wall_h_max = std::max(tube->wall_h_max, args.wall_h);
  if (resolution) resolution->min_wall_h = 0.0;
}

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

capfit::MembraneLaw MakeLaw(const SolveArgs& a) {
  using capfit::LawFamily;
  LawFamily family = LawFamily::kSkalak;
  capfit::ParseLawFamily(a.law, &family);  // checked by CLI11
  return capfit::MakeLaw(family, family == LawFamily::kMooneyRivlin  ? a.psi
                                 : family == LawFamily::kEvansSkalak ? a.A
                                                                     : a.C);
}

// Maps the flags onto the solver options and the capsule parameters, both validated.
bool CapsuleSetup(const SolveArgs& args, double eps, capfit::CapsuleSolverOptions* options,
                  capfit::CapsuleParameters* p, std::string* error) {
  options->tube.end_gap = args.end_gap;
  options->method = args.method == "explicit" ? capfit::SteadyMethod::kExplicit
                                              : capfit::SteadyMethod::kNewton;
  p->law = MakeLaw(args);
  p->alpha = args.alpha;
  p->size = args.size;
  p->eps = eps;
  p->bending = args.bending;
  if (!capfit::ApplyPreset(args.preset, options, error)) return false;
  if (args.intervals > 0) {
    options->resolution.membrane_intervals = args.intervals;
    options->resolution.max_membrane_intervals =
        std::max(options->resolution.max_membrane_intervals, args.intervals);
  }
  OverrideWallH(args, &options->tube, &options->resolution);
  return options->IsValid(error) && p->IsValid(error);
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

// "a,b,c" or "start:stop:step" (inclusive) -> values; false on a malformed list.
bool ParseList(const std::string& text, std::vector<double>* out) {
  out->clear();
  try {
    const std::size_t c1 = text.find(':');
    if (c1 != std::string::npos) {
      const std::size_t c2 = text.find(':', c1 + 1);
      if (c2 == std::string::npos) return false;
      const double a = std::stod(text.substr(0, c1)), b = std::stod(text.substr(c1 + 1, c2 - c1 - 1)),
                   h = std::stod(text.substr(c2 + 1));
      if (!(h > 0.0) || b < a || (b - a) / h > 10000) return false;
      for (int k = 0; a + k * h <= b + 1e-9 * h; ++k) out->push_back(a + k * h);
    } else {
      std::size_t start = 0;
      while (start <= text.size()) {
        const std::size_t comma = text.find(',', start);
        const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        std::size_t used = 0;
        out->push_back(std::stod(item, &used));
        if (used != item.size()) return false;
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
  } catch (const std::exception&) {
    return false;
  }
  return !out->empty();
}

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

int Sweep(const SweepArgs& a) {
  std::vector<double> law_params, alphas, sizes, epss;
  const std::string default_param = a.base.law == "es" ? "3" : a.base.law == "mr" ? "0" : "1";
  if (!ParseList(a.law_params.empty() ? default_param : a.law_params, &law_params) ||
      !ParseList(a.alphas, &alphas) || !ParseList(a.sizes, &sizes) || !ParseList(a.eps, &epss))
    return Fail("lists are 'a,b,c' or 'start:stop:step'", kUsage);
  std::sort(epss.begin(), epss.end());
  std::optional<capfit::Shard> shard;
  std::string error;
  if (!ResolveShard(a.shard_given, a.shard, &shard, &error)) return Fail(error, kUsage);
  capfit::CapsuleSolverOptions options;
  std::vector<capfit::CapsuleParameters> grid;
  for (double lp : law_params)
    for (double alpha : alphas)
      for (double size : sizes) {
        SolveArgs s = a.base;
        s.C = s.A = s.psi = lp;
        s.alpha = alpha;
        s.size = size;
        capfit::CapsuleParameters p;
        // eps is checked at both ends of its (sorted) list, the branch starts at the first.
        if (!CapsuleSetup(s, epss.back(), &options, &p, &error) ||
            !CapsuleSetup(s, epss.front(), &options, &p, &error))
          return Fail(error, kUsage);
        grid.push_back(p);
      }
  // The tasks are the branches, in grid order; a shard solves its share into its own folder.
  std::vector<std::size_t> tasks(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) tasks[k] = k;
  std::string out = a.out;
  if (shard) {
    tasks = capfit::ShardTasks(*shard, grid.size());
    out += "/" + capfit::ShardName(*shard);
  }
  const std::string branches = out + "/branches";
  std::error_code ec;
  std::filesystem::create_directories(branches, ec);
  if (ec) return Fail(out + ": cannot create the output folder: " + ec.message(), kIoError);
  capfit::RemoveStaleTemporaries(out);
  capfit::RemoveStaleTemporaries(branches);
  // What decides the rows: a stored branch with another key is stale and solved again.
  std::string key = a.base.law + " " + a.base.preset + " " + a.base.method;
  char buf[64];
  for (const std::vector<double>* list : {&law_params, &alphas, &sizes, &epss}) {
    key += " |";
    for (double v : *list) {
      std::snprintf(buf, sizeof buf, " %.17g", v);
      key += buf;
    }
  }
  std::snprintf(buf, sizeof buf, " | %.17g %.17g", a.base.bending, a.base.end_gap);
  key += buf;
  const bool atlas = a.curve_points > 0;
  if (atlas) key += " | atlas " + std::to_string(a.curve_points) + " points";
  options.stop = Interrupted;
  const std::string created_by =
      std::string(atlas ? "capfit atlas build" : "capfit sweep") + " (" + a.base.preset +
      " preset)";
  std::vector<std::vector<capfit::CapsuleSolution>> solved(tasks.size());
  std::vector<bool> finished(tasks.size(), false);
  int reused = 0;
  std::atomic<bool> io_failed{false};  // then no further branch is started
  bool written = false;
  std::mutex mutex;  // guards the above and the output files (HDF5 is not thread safe)
  // The finished branches in task order, whichever thread finished them.
  const auto write_outputs = [&]() {
    std::vector<capfit::CapsuleSolution> rows;
    std::vector<int> branch_of_row;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (finished[i]) {
        rows.insert(rows.end(), solved[i].begin(), solved[i].end());
        branch_of_row.insert(branch_of_row.end(), solved[i].size(), static_cast<int>(tasks[i]));
      }
    capfit::SweepTable table = capfit::MakeSweepTable(rows, branch_of_row, a.curve_points);
    if (atlas) {
      capfit::SweepTable::AtlasPart& part = table.atlas;
      part.tool_version = capfit::ToolVersion();
      part.law = a.base.law;
      part.preset = a.base.preset;
      part.command = a.command;
      int axis = 0;
      for (const std::vector<double>* list : {&law_params, &alphas, &sizes, &epss})
        part.grid[axis++] = *list;
    }
    table.created_by = created_by;
    table.fingerprint = key;
    table.branches = static_cast<int>(grid.size());
    table.shard = shard.value_or(capfit::Shard{});
    std::string e;
    if (!capfit::WriteSweepCsv(out + "/sweep.csv", table, &e) ||
        !capfit::WriteSweepHdf5(out + "/sweep.h5", table, &e)) {
      std::fprintf(stderr, "%s: %s\n", g_command.c_str(), e.c_str());
      io_failed = true;
    }
    written = true;
  };
  // After an interrupt only the stored branches are still collected (cheap, and finished).
  ParallelFor(tasks.size(), a.jobs, [&](std::size_t i) {
    if (io_failed) return;
    const std::size_t k = tasks[i];
    const capfit::CapsuleParameters& p0 = grid[k];
    const std::string state = branches + "/" + std::to_string(k) + ".json";
    const std::string fingerprint = key + " | branch " + std::to_string(k);
    std::vector<capfit::CapsuleSolution> branch;
    std::string stored, e;
    const bool resumed = capfit::ReadSweepBranch(state, &branch, &stored, nullptr) &&
                         stored == fingerprint && branch.size() == epss.size();
    if (resumed) {
      if (!a.quiet)
        std::fprintf(stderr, "%s alpha %g a/R %g: reused %s\n", capfit::LawLabel(p0.law).c_str(),
                     p0.alpha, p0.size, state.c_str());
    } else {
      if (Interrupted()) return;
      branch.clear();
      capfit::CapsuleSolver solver(options);  // one per branch: its tube cache and finer solvers
      capfit::CapsuleSolution previous;
      for (double eps : epss) {
        capfit::CapsuleParameters p = p0;
        p.eps = eps;
        capfit::CapsuleSolution s = solver.Solve(p, previous);
        if (Interrupted()) break;
        if (!a.quiet)
          std::fprintf(stderr, "%s alpha %g a/R %g eps %g: %s (%.1f s)\n",
                       capfit::LawLabel(p.law).c_str(), p.alpha, p.size, eps,
                       capfit::ToString(s.status), s.wall_seconds);
        if (s.status == capfit::SolveStatus::kSteady) previous = s;
        branch.push_back(std::move(s));
      }
      if (Interrupted()) return;  // a branch cut short is neither kept nor written
      if (!capfit::WriteSweepBranch(state, branch, fingerprint, &e)) {
        std::lock_guard<std::mutex> lock(mutex);
        std::fprintf(stderr, "%s: %s\n", g_command.c_str(), e.c_str());
        io_failed = true;
        return;
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    reused += resumed;
    solved[i] = std::move(branch);
    finished[i] = true;
    // Rewritten after every branch: an interrupted sweep keeps the branches already finished.
    write_outputs();
  });
  // A shard that owns no branch (more shards than branches) still writes its (empty) files.
  if (!written && !Interrupted() && !io_failed) write_outputs();
  if (io_failed) return kIoError;
  std::size_t points = 0, done = 0;
  int steady = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (!finished[i]) continue;
    ++done;
    points += solved[i].size();
    for (const capfit::CapsuleSolution& s : solved[i])
      steady += s.status == capfit::SolveStatus::kSteady;
  }
  if (Interrupted()) {
    std::fprintf(stderr, "%s: interrupted; %zu of %zu branches finished and written to %s\n",
                 g_command.c_str(), done, tasks.size(), out.c_str());
    return kInterrupted;
  }
  std::printf(
      "%d of %zu points steady (%d of %zu branches reused); wrote %s/sweep.csv and "
      "%s/sweep.h5\n",
      steady, points, reused, tasks.size(), out.c_str(), out.c_str());
  return kOk;
}

// capfit merge OUT [INPUT...]: a sharded sweep's files (each INPUT a shard's sweep.h5, or a folder
// standing for its shard-K-of-N/sweep.h5; default OUT) checked and combined into OUT/sweep.h5 and
// OUT/sweep.csv, equal to the files of the sweep run whole.
int Merge(const std::string& out, std::vector<std::string> inputs) {
  namespace fs = std::filesystem;
  if (inputs.empty()) inputs.push_back(out);
  std::vector<std::string> files;
  std::error_code ec;
  for (const std::string& input : inputs) {
    if (!fs::is_directory(input, ec)) {
      files.push_back(input);
      continue;
    }
    std::vector<std::string> found;
    for (const fs::directory_entry& e : fs::directory_iterator(input, ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory() && name.rfind("shard-", 0) == 0 &&
          name.find("-of-") != std::string::npos && fs::exists(e.path() / "sweep.h5"))
        found.push_back((e.path() / "sweep.h5").string());
    }
    if (found.empty())
      return Fail(input + ": no shard folder with a sweep.h5 (shard-K-of-N/sweep.h5) in it",
                  kIoError);
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  std::vector<capfit::SweepTable> shards(files.size());
  std::string error;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!std::ifstream(files[i])) return Fail(files[i] + ": cannot open", kIoError);
    if (!capfit::ReadSweepHdf5(files[i], &shards[i], &error)) return Fail(error, kInvalidData);
  }
  capfit::SweepTable merged;
  if (!capfit::MergeSweepShards(shards, files, &merged, &error))
    return Fail(error + "; nothing written", kInvalidData);
  fs::create_directories(out, ec);
  if (ec) return Fail(out + ": cannot create the output folder: " + ec.message(), kIoError);
  capfit::RemoveStaleTemporaries(out);
  if (!capfit::WriteSweepCsv(out + "/sweep.csv", merged, &error) ||
      !capfit::WriteSweepHdf5(out + "/sweep.h5", merged, &error))
    return Fail(error, kIoError);
  std::printf("merged %zu shard%s: %d branches, %zu points; wrote %s/sweep.csv and %s/sweep.h5\n",
              files.size(), files.size() == 1 ? "" : "s", merged.branches, merged.rows(),
              out.c_str(), out.c_str());
  return kOk;
}

// capfit import: everything in file units, as read, then a/R as the fit sees it; errors name file,
// line and manifest key.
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
    for (const capfit::ReadError& e : geometry) std::cerr << g_command << ": " << e.ToString() << "\n";
    return kInvalidData;
  }
  std::printf("a/R %.4f (%s), spread %.2g (std of the profiles' volume radii)\n", capsule.size,
              std::isnan(m.a) ? "from the mean volume" : "from the manifest's a",
              capsule.size_spread);
  std::printf("ok: %zu profiles, %ld contours, %ld points\n", m.profiles.size(), contours, points);
  return kOk;
}

struct SynthArgs {
  SolveArgs law;
  std::string eps, outline = "full", format = "csv", flow = "eps", noise = "normal";
  double pixel_size = 0.0;  // in R; > 0 rounds to pixel centres
  capfit::SynthOptions options;
};

// capfit synth: flags onto SynthOptions; the work is in inverse/synth.h.
int RunSynth(SynthArgs& a) {
  capfit::SynthOptions& o = a.options;
  if (!ParseList(a.eps, &o.eps)) return Fail("--eps: expected 'a,b,c' or 'start:stop:step'", kUsage);
  o.capsule.law = MakeLaw(a.law);
  o.capsule.alpha = a.law.alpha;
  o.capsule.size = a.law.size;
  o.capsule.bending = a.law.bending;
  o.preset = a.law.preset;
  o.outline = a.outline == "half" ? capfit::Outline::kHalf : capfit::Outline::kFull;
  capfit::ParseSynthFormat(a.format, &o.format);  // checked by CLI11
  capfit::ParseSynthNoise(a.noise, &o.noise);      // checked by CLI11
  o.flow = a.flow == "Q" ? capfit::SynthFlow::kFlowRate : capfit::SynthFlow::kEps;
  if (a.pixel_size > 0) {
    o.pixels_per_R = 1.0 / a.pixel_size;
    o.round_to_pixels = true;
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
    case capfit::SynthStatus::kInvalidOptions: return Fail(r.message, kUsage);
    case capfit::SynthStatus::kNotConverged: return Fail(r.message, kNotConverged);
    case capfit::SynthStatus::kNoSteadyState: return Fail(r.message, kNoSteadyState);
    case capfit::SynthStatus::kIoError: return Fail(r.message, kIoError);
  }
  return kUsage;
}

// The grid and run flags of capfit sweep and capfit atlas build; returns --shard.
CLI::Option* AddSweepOptions(CLI::App* cmd, SweepArgs& sweep, const std::string& law_param) {
  cmd->add_option("--law", sweep.base.law, "Membrane law: sk, mr, nh, es")
      ->check(CLI::IsMember({"sk", "mr", "nh", "es"}));
  cmd->add_option(law_param, sweep.law_params, "C (sk), A (es) or Psi (mr): list or start:stop:step");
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

void AddCapsuleOptions(CLI::App* cmd, SolveArgs& a, const std::vector<std::string>& laws) {
  cmd->add_option("--law", a.law, "Membrane law: sk (Skalak), mr (Mooney-Rivlin), nh, es, rigid")
      ->check(CLI::IsMember(laws));
  cmd->add_option("--C", a.C, "Skalak C (K_s/G_s = 1 + 2C)");
  cmd->add_option("--A", a.A, "Evans-Skalak A (K_s/G_s = A)");
  cmd->add_option("--psi", a.psi, "Mooney-Rivlin Psi in [0, 1]");
  cmd->add_option("--alpha", a.alpha, "Pre-inflation alpha (0.03 is 3%)");
  cmd->add_option("--size", a.size, "a/R, the inflated radius over the tube radius")->required();
  cmd->add_option("--bending", a.bending, "Bending modulus B = B_s/(G_s R^2)");
  cmd->add_option("--preset", a.preset, "Resolution preset: fast, standard, fine, extra")
      ->check(CLI::IsMember(capfit::PresetNames()));
  cmd->add_option("--end-gap", a.end_gap, "Tube length beyond the object on each side, in R");
  cmd->add_flag("--json", a.json, "Print one JSON object");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"capfit: steady capsules in a tube and the inverse analysis of their profiles"};
  app.require_subcommand(1);

  SolveArgs solve;
  FitArgs fit;
  CLI::App* fit_cmd =
      app.add_subcommand("fit", "Fit alpha, eps or G_s, K_s/G_s and the law to capsule folders");
  AddFitOptions(fit_cmd, fit);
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
      "Combine a sharded sweep's files (capfit sweep --shard) into OUT/sweep.h5 and sweep.csv; "
      "exit 6 (nothing written) if a shard is missing, duplicated, incomplete or of another sweep");
  merge_cmd->add_option("out", merge_out, "Output folder")->required();
  merge_cmd->add_option("inputs", merge_inputs,
                        "Shard files (a shard's sweep.h5), or folders standing for their "
                        "shard-K-of-N/sweep.h5; default: OUT");

  std::string import_folder;
  CLI::App* import_cmd =
      app.add_subcommand("import", "Check a capsule folder (capsule.toml and its profiles)");
  import_cmd->add_option("folder", import_folder, "Folder with capsule.toml")->required();

  SynthArgs synth;
  CLI::App* synth_cmd = app.add_subcommand(
      "synth", "Synthetic capsule folder: model profiles as digitised files, manifest, truth.json");
  synth_cmd->add_option("--law", synth.law.law, "Membrane law: sk, mr, nh, es")
      ->check(CLI::IsMember({"sk", "mr", "nh", "es"}));
  synth_cmd->add_option("--C", synth.law.C, "Skalak C (K_s/G_s = 1 + 2C)");
  synth_cmd->add_option("--A", synth.law.A, "Evans-Skalak A (K_s/G_s = A)");
  synth_cmd->add_option("--psi", synth.law.psi, "Mooney-Rivlin Psi in [0, 1]");
  synth_cmd->add_option("--alpha", synth.law.alpha, "Pre-inflation alpha (0.03 is 3%)")->required();
  synth_cmd->add_option("--size", synth.law.size, "a/R")->required();
  synth_cmd->add_option("--eps", synth.eps, "Capillary numbers: list or start:stop:step (solved ascending)")
      ->required();
  synth_cmd->add_option("--bending", synth.law.bending, "Bending modulus B = B_s/(G_s R^2)");
  synth_cmd->add_option("--preset", synth.law.preset, "Resolution preset: fast, standard, fine, extra")
      ->check(CLI::IsMember(capfit::PresetNames()));
  synth_cmd->add_option("--sigma", synth.options.sigma, "Gaussian noise level, in R (the points' RMS distance from the curve)");
  synth_cmd->add_option("--noise", synth.noise, "normal: along the curve's normal; isotropic: independent in x and y")
      ->check(CLI::IsMember({"normal", "isotropic"}));
  CLI::Option* pixel_size = synth_cmd->add_option(
      "--pixel-size", synth.pixel_size, "Pixel size in R: scale 1/P px per R, points rounded to pixel centres");
  synth_cmd->add_option("--pixels-per-R", synth.options.pixels_per_R, "Scale in px per R (default 100), no rounding")
      ->excludes(pixel_size);
  synth_cmd->add_option("--outline", synth.outline, "full (both sides of the axis) or half")
      ->check(CLI::IsMember({"full", "half"}));
  synth_cmd->add_option("--format", synth.format, "Profile files: csv, wpd-csv, wpd-json")
      ->check(CLI::IsMember({"csv", "wpd-csv", "wpd-json"}));
  synth_cmd->add_option("--points", synth.options.points, "Points per half-profile (default 150)");
  synth_cmd->add_option("--seed", synth.options.seed, "Seed of the noise (std::mt19937_64)");
  synth_cmd->add_option("--flow", synth.flow, "eps: eps per profile; Q: flow rate and viscosity (G_s unknown)")
      ->check(CLI::IsMember({"eps", "Q"}));
  synth_cmd->add_flag("--shuffle", synth.options.shuffle, "Write the points in random order");
  synth_cmd->add_option("--out", synth.options.out, "Output folder (created if missing)")->required();
  synth_cmd->add_option("--id", synth.options.id, "Capsule id (default: the folder's name)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  for (CLI::App* sub : app.get_subcommands()) g_command = "capfit " + sub->get_name();
  sweep.shard_given = shard_opt->count() > 0;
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
  return kUsage;
}
