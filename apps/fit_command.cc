#include "apps/fit_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>

#include "apps/exit_codes.h"
#include "apps/interrupt.h"
#include "apps/parallel.h"
#include "data/atlas_io.h"
#include "data/atomic_file.h"
#include "data/fit_io.h"
#include "data/fit_report.h"
#include "data/fit_state.h"
#include "data/manifest.h"
#include "data/measured_capsule_io.h"
#include "forward/presets.h"

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The capsule folders under path: path itself when it holds a manifest, else its subfolders that
// do (sorted, so that the batch order and the output do not depend on the file system).
std::vector<std::string> CapsuleFolders(const std::string& path, std::string* error) {
  std::error_code ec;
  if (fs::exists(fs::path(path) / capfit::kManifestName, ec)) return {path};
  std::vector<std::string> folders;
  if (!fs::is_directory(path, ec)) {
    *error = path + ": not a capsule folder (no " + capfit::kManifestName + ") nor a directory";
    return folders;
  }
  for (const fs::directory_entry& e : fs::directory_iterator(path, ec))
    if (e.is_directory() && fs::exists(e.path() / capfit::kManifestName))
      folders.push_back(e.path().string());
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) *error = path + ": no capsule folder (with " + capfit::kManifestName + ") in it";
  return folders;
}

// Identifies a capsule folder's content and the options that decide its fit: a stored result
// with another fingerprint is stale and refitted.
std::string Fingerprint(const std::string& folder, const FitArgs& a) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().filename() != "truth.json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::ostringstream all;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    all << f.filename().string() << '\0' << in.rdbuf() << '\0';
  }
  std::ostringstream key;
  key << std::hex << std::hash<std::string>{}(all.str()) << "-" << a.laws << "-" << a.backend << "-"
      << a.metric << "-" << a.preset << "-" << a.free_eps << "-" << a.starts << "-" << std::hexfloat
      << a.max_seconds;
  for (const std::string& atlas : a.atlases) key << "-atlas:" << atlas;
  return key.str();
}

std::string SafeName(std::string id) {
  for (char& c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return id.empty() ? "_" : id;
}

// Progress on stderr, counted in law fits (a capsule's laws may run on different threads): a
// redrawn bar with ETA on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(isatty(2)), start_(Clock::now()) {}
  // `units` law fits more are finished (0 for a capsule's closing line); what says which.
  void Advance(int units, const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ += units;
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = done_ > 0 && done_ < total_ ? elapsed / done_ * (total_ - done_) : 0.0;
    if (tty_) {
      const int width = 30, filled = total_ > 0 ? width * done_ / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d law fits, %.0f s, ETA %.0f s  %s\033[K",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   done_, total_, elapsed, eta, what.c_str());
      drawn_ = true;
    } else {
      std::fprintf(stderr, "capfit fit: %d/%d law fits done (%.0f s, ETA %.0f s): %s\n", done_,
                   total_, elapsed, eta, what.c_str());
    }
  }
  // Ends the redrawn line.
  void Finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  int total_, done_ = 0;
  bool quiet_, tty_, drawn_ = false;
  Clock::time_point start_;
  std::mutex mutex_;
};

constexpr capfit::ProfileMetric kMetrics[] = {
    capfit::ProfileMetric::kRmsClosestPoint, capfit::ProfileMetric::kSymmetricRms,
    capfit::ProfileMetric::kHausdorff, capfit::ProfileMetric::kSymmetricDifferenceArea,
    capfit::ProfileMetric::kDescriptors};

bool ParseOptions(const FitArgs& a, capfit::FitOptions* o, std::string* error) {
  if (!capfit::ParseFitLawList(a.laws, &o->laws, error)) {
    *error = "--laws: " + *error;
    return false;
  }
  o->backend = a.backend == "nlopt" ? capfit::FitBackend::kNlopt : capfit::FitBackend::kCeres;
  for (capfit::ProfileMetric m : kMetrics)
    if (a.metric == capfit::ToString(m)) o->metric = m;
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
    double second = NAN;
    for (const capfit::LawFit& l : c.fit.laws)
      if (&l != best && l.status == capfit::FitStatus::kConverged) {
        second = capfit::DeltaAic(c.fit, l);
        break;
      }
    std::string others;
    for (const capfit::LawFit& l : c.fit.laws)
      if (l.status != capfit::FitStatus::kConverged)
        others += std::string(others.empty() ? "" : ", ") + capfit::ToString(l.law) + " " +
                  capfit::ToString(l.status);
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

void AddFitOptions(CLI::App* cmd, FitArgs& a) {
  cmd->add_option("path", a.path, "A capsule folder, or a folder of capsule folders")->required();
  cmd->add_option("--laws", a.laws, "Candidate laws, comma separated (sk, mr, es, nh)");
  cmd->add_option("--backend", a.backend, "Optimiser: ceres (trust region) or nlopt (DIRECT-L, BOBYQA)")
      ->check(CLI::IsMember({"ceres", "nlopt"}));
  std::vector<std::string> metrics;
  for (capfit::ProfileMetric m : kMetrics) metrics.push_back(capfit::ToString(m));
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
}

int RunFit(const FitArgs& a) {
  capfit::FitOptions options;
  std::string error;
  if (!ParseOptions(a, &options, &error)) {
    std::fprintf(stderr, "capfit fit: %s\n", error.c_str());
    return kUsage;
  }
  if (const int code = LoadAtlases(a, &options, &error); code != kOk) {
    std::fprintf(stderr, "capfit fit: %s\n", error.c_str());
    return code;
  }
  const std::vector<std::string> folders = CapsuleFolders(a.path, &error);
  if (folders.empty()) {
    std::fprintf(stderr, "capfit fit: %s\n", error.c_str());
    return kIoError;
  }
  std::error_code ec;
  fs::create_directories(fs::path(a.out) / "capsules", ec);
  if (ec) {
    std::fprintf(stderr, "capfit fit: cannot create %s: %s\n", a.out.c_str(), ec.message().c_str());
    return kIoError;
  }
  // Left by a run that was killed while writing.
  capfit::RemoveStaleTemporaries(a.out);
  capfit::RemoveStaleTemporaries((fs::path(a.out) / "capsules").string());
  const size_t n = folders.size(), laws = options.laws.size();
  std::vector<capfit::FittedCapsule> results(n);
  std::vector<bool> finished(n, false);
  std::vector<std::string> bad;  // folders that could not be read, with why
  bool io_failed = false;
  std::mutex mutex;
  Progress progress(static_cast<int>(n * laws), a.quiet);

  // The aggregate files hold every capsule finished so far; rewritten (atomically) after each.
  const auto write_outputs = [&]() {
    std::vector<capfit::FittedCapsule> done;
    for (size_t i = 0; i < n; ++i)
      if (finished[i]) done.push_back(results[i]);
    std::string e;
    if (!capfit::WriteFitResultsJson(a.out, done, options, &e) ||
        !capfit::WriteFitResultsCsv(a.out, done, &e) ||
        !capfit::WriteFitResultsHdf5(a.out, done, options, &e) ||
        !capfit::WriteFitReport(a.out, done, options, &e)) {
      std::fprintf(stderr, "capfit fit: %s\n", e.c_str());
      io_failed = true;
    }
  };
  const auto best_of = [](const capfit::CapsuleFit& fit) {
    const capfit::LawFit* best = capfit::BestLaw(fit);
    return best ? std::string("best ") + capfit::ToString(best->law)
                : std::string(capfit::ToString(fit.status));
  };

  // Reading the folders and the stored results is cheap: done first, in order.
  std::vector<std::string> states(n), fingerprints(n);
  std::vector<size_t> to_fit;
  for (size_t i = 0; i < n; ++i) {
    capfit::FittedCapsule& c = results[i];
    std::vector<capfit::ReadError> errors;
    if (!capfit::LoadMeasuredCapsule(folders[i], &c.measured, &errors)) {
      std::string why;
      for (const capfit::ReadError& r : errors) why += "\n  " + r.ToString();
      bad.push_back(folders[i] + ":" + why);
      progress.Advance(static_cast<int>(laws), folders[i] + " skipped (invalid input)");
      continue;
    }
    states[i] = (fs::path(a.out) / "capsules" / (SafeName(c.measured.id) + ".json")).string();
    fingerprints[i] = Fingerprint(folders[i], a);
    capfit::FittedCapsule stored;
    std::string stored_fingerprint, e;
    if (capfit::ReadFitState(states[i], &stored, &stored_fingerprint, &e) &&
        stored_fingerprint == fingerprints[i]) {
      c = std::move(stored);
      finished[i] = true;
      progress.Advance(static_cast<int>(laws), c.fit.id + " (already done): " + best_of(c.fit));
    } else {
      to_fit.push_back(i);
    }
  }
  if (to_fit.size() < n) write_outputs();

  // The work is one task per (capsule, law). The capsules are handed out longest first by the
  // summed FitCostEstimate of their laws, and each capsule's laws together, longest first (ties
  // in folder and --laws order): a slow capsule's laws run side by side instead of one after the
  // other at the end of the batch, and only about --jobs capsules are in progress at a time, so
  // that an interrupted batch has stored the capsules it finished. The thread that finishes a
  // capsule's last law ranks them, runs the critical route, and stores the capsule.
  struct Task {
    size_t capsule, law;
    double capsule_cost, cost;
  };
  std::vector<Task> tasks;
  for (size_t i : to_fit) {
    const size_t first = tasks.size();
    double total = 0.0;
    for (size_t j = 0; j < laws; ++j) {
      const double cost = capfit::FitCostEstimate(results[i].measured, options.laws[j], options);
      tasks.push_back({i, j, 0.0, cost});
      total += cost;
    }
    for (size_t t = first; t < tasks.size(); ++t) tasks[t].capsule_cost = total;
  }
  std::stable_sort(tasks.begin(), tasks.end(), [](const Task& x, const Task& y) {
    if (x.capsule_cost != y.capsule_cost) return x.capsule_cost > y.capsule_cost;
    if (x.capsule != y.capsule) return x.capsule < y.capsule;
    return x.cost > y.cost;
  });
  // Fewer fits than threads (one capsule and one law, say): each fit solves its profiles on
  // --jobs / fits threads, rounded down (FitOptions::threads; the results do not depend on it).
  options.threads = std::max(1, a.jobs / static_cast<int>(std::max<size_t>(1, tasks.size())));
  std::vector<std::vector<capfit::LawFit>> law_fits(n, std::vector<capfit::LawFit>(laws));
  std::vector<size_t> laws_left(n, laws);

  // After an interrupt the remaining tasks return at once; a fit cut short is neither kept nor
  // written, nor is a capsule with a law missing.
  ParallelFor(tasks.size(), a.jobs, [&](size_t t) {
    const Task task = tasks[t];
    if (Interrupted()) return;
    capfit::FittedCapsule& c = results[task.capsule];
    capfit::LawFit fit = capfit::FitLawToCapsule(c.measured, options.laws[task.law], options);
    if (Interrupted()) return;
    progress.Advance(1, c.measured.id + " " + capfit::ToString(fit.law) + ": " +
                            capfit::ToString(fit.status));
    {
      std::lock_guard<std::mutex> lock(mutex);
      law_fits[task.capsule][task.law] = std::move(fit);
      if (--laws_left[task.capsule] > 0) return;
    }
    // This thread owns the capsule now: no other task touches it.
    c.fit = capfit::RankLawFits(c.measured, std::move(law_fits[task.capsule]), options);
    if (Interrupted()) return;
    std::string e;
    const bool stored =
        capfit::WriteFitState(states[task.capsule], c, fingerprints[task.capsule], &e);
    std::lock_guard<std::mutex> lock(mutex);
    if (!stored) {
      std::fprintf(stderr, "capfit fit: %s\n", e.c_str());
      io_failed = true;
    }
    finished[task.capsule] = true;
    write_outputs();
    progress.Advance(0, c.fit.id + ": " + best_of(c.fit));
  });
  progress.Finish();

  std::vector<capfit::FittedCapsule> done;
  bool all_converged = true;
  for (size_t i = 0; i < n; ++i)
    if (finished[i]) {
      done.push_back(results[i]);
      all_converged = all_converged && results[i].fit.status == capfit::FitStatus::kConverged;
    }
  if (done.empty()) write_outputs();
  PrintTable(done);
  std::printf("(alpha in %%, +- one standard error; results in %s)\n", a.out.c_str());
  for (const std::string& b : bad) std::fprintf(stderr, "capfit fit: skipped %s\n", b.c_str());
  if (io_failed) return kIoError;
  if (Interrupted()) {
    std::fprintf(stderr,
                 "capfit fit: interrupted; %zu of %zu capsules finished and written to %s\n",
                 done.size(), folders.size(), a.out.c_str());
    return kInterrupted;
  }
  if (!bad.empty()) return kInvalidData;
  return all_converged ? kOk : kNotConverged;
}
