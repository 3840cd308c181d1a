#include "apps/fit_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>

#include "apps/exit_codes.h"
#include "apps/interrupt.h"
#include "apps/shard_option.h"
#include "data/atlas_io.h"
#include "data/fit_io.h"
#include "forward/presets.h"
#include "inverse/fit_batch.h"

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Progress on stderr, counted in law fits (a capsule's laws may run on different threads): a
// redrawn bar with ETA on a terminal, plain lines otherwise. The batch calls Show one call at a
// time.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(2)), start_(Clock::now()) {}
  void Show(const capfit::FitBatchProgress& p) {
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = p.done > 0 && p.done < p.total ? elapsed / p.done * (p.total - p.done) : 0.0;
    if (tty_) {
      const int width = 30, filled = p.total > 0 ? width * p.done / p.total : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d law fits, %.0f s, ETA %.0f s  %s\033[K",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   p.done, p.total, elapsed, eta, p.what.c_str());
      drawn_ = true;
    } else {
      std::fprintf(stderr, "capfit fit: %d/%d law fits done (%.0f s, ETA %.0f s): %s\n", p.done,
                   p.total, elapsed, eta, p.what.c_str());
    }
  }
  // Ends the redrawn line.
  void Finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  bool quiet_, tty_, drawn_ = false;
  Clock::time_point start_;
};

bool ParseOptions(const FitArgs& a, capfit::FitOptions* o, std::string* error) {
  if (!capfit::ParseFitLawList(a.laws, &o->laws, error)) {
    *error = "--laws: " + *error;
    return false;
  }
  capfit::ParseFitBackend(a.backend, &o->backend);  // both checked by CLI11
  capfit::ParseProfileMetric(a.metric, &o->metric);
  if (!capfit::ParseFitJacobian(a.jacobian, &o->jacobian)) {
    *error = "--jacobian: sensitivity or differences";
    return false;
  }
  o->preset = a.preset;
  o->free_eps = a.free_eps;
  o->max_wall_seconds = a.max_seconds;
  o->starts = a.starts;
  o->stop = Interrupted;
  return o->IsValid(error);
}

// The --atlas files, one per law; exit code 0, else kIoError (unreadable) or kInvalidData (not an
// atlas) with *error naming the file.
int LoadAtlases(const FitArgs& a, capfit::FitOptions* o, std::string* error) {
  for (const std::string& path : a.atlases) {
    auto atlas = std::make_shared<capfit::Atlas>();
    std::error_code ec;
    const bool folder = fs::is_directory(path, ec);
    if (!fs::exists(folder ? path + "/sweep.h5" : path, ec)) {
      *error = "--atlas " + path + ": no such file" + (folder ? " (sweep.h5 in the folder)" : "");
      return kIoError;
    }
    if (!capfit::ReadAtlas(path, atlas.get(), error)) {
      *error = "--atlas: " + *error;
      return kInvalidData;
    }
    for (const auto& other : o->atlases)
      if (other->law == atlas->law) {
        *error = "--atlas: " + other->source + " and " + atlas->source + " are both of law " +
                 atlas->law + " (one atlas per law)";
        return kUsage;
      }
    o->atlases.push_back(std::move(atlas));
  }
  return kOk;
}

std::string Value(double v, double err, double scale, const char* format) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v * scale);
  std::string s = buf;
  if (std::isfinite(err)) {
    std::snprintf(buf, sizeof buf, format, err * scale);
    s += " +- " + std::string(buf);
  }
  return s;
}

void PrintTable(const std::vector<capfit::FittedCapsule>& done) {
  std::printf("%-16s %-5s %-16s %-18s %-18s %-10s %-9s %s\n", "capsule", "law", "alpha (%)",
              "law parameter", "G_s (N/m)", "rms (R)", "dAIC 2nd", "status");
  for (const capfit::FittedCapsule& c : done) {
    const capfit::LawFit* best = capfit::BestLaw(c.fit);
    if (!best) {
      std::printf("%-16s %-5s %s: %s\n", c.fit.id.c_str(), "-", capfit::ToString(c.fit.status),
                  c.fit.message.c_str());
      continue;
    }
    const std::string param =
        *capfit::LawParameterName(best->law)
            ? std::string(capfit::LawParameterName(best->law)) + " " +
                  Value(best->law_parameter, best->law_parameter_error, 1.0, "%.3g")
            : "-";
    const capfit::LawFit* next = capfit::SecondLaw(c.fit);
    const double second = next ? capfit::DeltaAic(c.fit, *next) : NAN;
    std::string others;
    for (const capfit::LawFit& l : c.fit.laws)
      if (l.status != capfit::FitStatus::kConverged) {
        others += std::string(others.empty() ? "" : ", ") + capfit::ToString(l.law) + " " +
                  capfit::ToString(l.status);
        // At the solver's edge the law's AIC is an upper bound: so is its difference.
        if (l.status == capfit::FitStatus::kSolverEdge)
          others += " (dAIC <= " + Value(capfit::DeltaAic(c.fit, l), NAN, 1.0, "%.0f") + ")";
      }
    std::printf("%-16s %-5s %-16s %-18s %-18s %-10.2e %-9s %s%s%s\n", c.fit.id.c_str(),
                capfit::ToString(best->law), Value(best->alpha, best->alpha_error, 100.0, "%.2f").c_str(),
                param.c_str(), Value(best->shear_modulus, best->shear_modulus_error, 1.0, "%.3g").c_str(),
                best->rms, std::isfinite(second) ? Value(second, NAN, 1.0, "%.1f").c_str() : "-",
                capfit::ToString(best->status), others.empty() ? "" : "; ", others.c_str());
  }
  // Where each law's local stage started, with --atlas or after a start with no steady shape
  // (inverse/fit.h, LawFit::global_stage).
  for (const capfit::FittedCapsule& c : done)
    for (const capfit::LawFit& l : c.fit.laws)
      if (!l.global_stage.empty())
        std::printf("  %s %s: %s\n", c.fit.id.c_str(), capfit::ToString(l.law),
                    l.global_stage.c_str());
  // Failed evaluations by reason (inverse/fit.h, EvaluationFailure).
  for (const capfit::FittedCapsule& c : done)
    for (const capfit::LawFit& l : c.fit.laws)
      if (l.failed_evaluations > 0)
        std::printf("  %s %s: %d of %d evaluations failed (%s)\n", c.fit.id.c_str(),
                    capfit::ToString(l.law), l.failed_evaluations, l.evaluations,
                    capfit::FailureCountsText(l.failures).c_str());
}

}  // namespace

CLI::Option* AddFitOptions(CLI::App* cmd, FitArgs& a) {
  cmd->add_option("path", a.path, "A capsule folder, or a folder of capsule folders")->required();
  cmd->add_option("--laws", a.laws, "Candidate laws, comma separated (sk, mr, es, nh)");
  cmd->add_option("--backend", a.backend, "Optimiser: ceres (trust region) or nlopt (DIRECT-L, BOBYQA)")
      ->check(CLI::IsMember({"ceres", "nlopt"}));
  cmd->add_option("--jacobian", a.jacobian,
                  "The Ceres search's Jacobian: differences (forward differences, the faster) or "
                  "sensitivity (the forward solutions' sensitivities); the standard errors always "
                  "come from the sensitivities")
      ->check(CLI::IsMember({"sensitivity", "differences"}));
  std::vector<std::string> metrics;
  for (capfit::ProfileMetric m : capfit::kProfileMetrics) metrics.push_back(capfit::ToString(m));
  cmd->add_option("--metric", a.metric, "Profile distance minimised by nlopt")
      ->check(CLI::IsMember(metrics));
  cmd->add_option("--preset", a.preset, "Forward resolution: fast, standard, fine, extra")
      ->check(CLI::IsMember(capfit::PresetNames()));
  cmd->add_option("--jobs", a.jobs,
                  "Threads: law fits run in parallel (one task per capsule and law); with fewer "
                  "fits than threads, each fit's profiles are solved in parallel")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--out", a.out, "Output directory (results.json/csv/h5, report.html)");
  cmd->add_option("--max-seconds", a.max_seconds,
                  "Wall-time limit of each law's fit of each capsule, in s (0: none); a fit that "
                  "reaches it is not_converged, 'wall-time limit'")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--starts", a.starts,
                  "Starting points per law: where the first has no steady shape at some profile, "
                  "up to this many in all, each stiffer (law parameter, alpha 8% or its upper "
                  "bound, G_s x 3), the stiffest of all last")
      ->check(CLI::Range(1, 8));
  cmd->add_flag("--free-eps", a.free_eps, "Fit each profile's eps even when the manifest gives it");
  cmd->add_option("--atlas", a.atlases,
                  "Shape atlas (capfit atlas build: its sweep.h5 or folder; repeatable, one per "
                  "law) searched by the global stage instead of the forward solver; outside its "
                  "range the fit says so and solves exactly");
  cmd->add_flag("--quiet", a.quiet, "No progress display");
  return AddShardOption(cmd, &a.shard, "capsule folders (sorted)");
}

int RunFit(const FitArgs& a) {
  capfit::FitBatchOptions batch;
  std::string error;
  if (!ParseOptions(a, &batch.fit, &error)) {
    std::fprintf(stderr, "capfit fit: %s\n", error.c_str());
    return kUsage;
  }
  if (const int code = LoadAtlases(a, &batch.fit, &error); code != kOk) {
    std::fprintf(stderr, "capfit fit: %s\n", error.c_str());
    return code;
  }
  const std::vector<std::string> folders = capfit::CapsuleFolders(a.path, &error);
  if (folders.empty()) {
    std::fprintf(stderr, "capfit fit: %s\n", error.c_str());
    return kIoError;
  }
  if (!ResolveShard(a.shard_given, a.shard, &batch.shard, &error)) {
    std::fprintf(stderr, "capfit fit: %s\n", error.c_str());
    return kUsage;
  }
  batch.out = a.out;
  batch.jobs = a.jobs;
  Progress progress(a.quiet);
  batch.progress = [&progress](const capfit::FitBatchProgress& p) { progress.Show(p); };
  const capfit::FitBatchResult r = capfit::RunFitBatch(folders, batch);
  progress.Finish();
  if (r.status == capfit::FitBatchStatus::kInvalidOptions) {
    std::fprintf(stderr, "capfit fit: %s\n", r.message.c_str());
    return kUsage;
  }
  PrintTable(r.capsules);
  std::printf("(alpha in %%, +- one standard error; results in %s)\n", r.out.c_str());
  for (const std::string& b : r.skipped) std::fprintf(stderr, "capfit fit: skipped %s\n", b.c_str());
  if (!r.message.empty()) std::fprintf(stderr, "capfit fit: %s\n", r.message.c_str());
  switch (r.status) {
    case capfit::FitBatchStatus::kConverged: return kOk;
    case capfit::FitBatchStatus::kNotConverged: return kNotConverged;
    case capfit::FitBatchStatus::kInvalidData: return kInvalidData;
    case capfit::FitBatchStatus::kInterrupted:
      std::fprintf(stderr,
                   "capfit fit: interrupted; %zu of %zu capsules finished and written to %s\n",
                   r.capsules.size(), static_cast<size_t>(r.folders), r.out.c_str());
      return kInterrupted;
    case capfit::FitBatchStatus::kIoError:
    case capfit::FitBatchStatus::kInvalidOptions: break;
  }
  return kIoError;
}
