#include "inverse/fit_batch.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>

#include "data/atomic_file.h"
#include "data/fit_outputs.h"
#include "data/fit_shard.h"
#include "data/fit_state.h"
#include "data/manifest.h"
#include "data/measured_capsule_io.h"
#include "inverse/parallel.h"

namespace fs = std::filesystem;

namespace capfit {
namespace {

// A capsule id as a file name.
std::string SafeName(std::string id) {
  for (char& c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return id.empty() ? "_" : id;
}

bool Stopped(const FitOptions& o) { return o.stop && o.stop(); }

}  // namespace

const char* ToString(FitBatchStatus status) {
  switch (status) {
    case FitBatchStatus::kConverged:
      return "converged";
    case FitBatchStatus::kNotConverged:
      return "not_converged";
    case FitBatchStatus::kInvalidData:
      return "invalid_data";
    case FitBatchStatus::kIoError:
      return "io_error";
    case FitBatchStatus::kInterrupted:
      return "interrupted";
    case FitBatchStatus::kInvalidOptions:
      return "invalid_options";
  }
  return "invalid_options";
}

bool FitBatchOptions::IsValid(std::string* error) const {
  if (out.empty()) {
    if (error) *error = "the output folder is empty";
    return false;
  }
  if (jobs < 1) {
    if (error) *error = "jobs: expected at least 1 thread";
    return false;
  }
  if (shard && !shard->IsValid(error)) return false;
  return fit.IsValid(error);
}

std::string FitBatchResult::BriefReport() const {
  std::ostringstream s;
  s << ToString(status) << ": " << capsules.size() << " of " << folders << " capsules finished ("
    << resumed << " read back), " << skipped.size() << " skipped";
  if (!message.empty()) s << "; " << message;
  return s.str();
}

std::vector<std::string> CapsuleFolders(const std::string& path, std::string* error) {
  std::error_code ec;
  if (fs::exists(fs::path(path) / kManifestName, ec)) return {path};
  std::vector<std::string> folders;
  if (!fs::is_directory(path, ec)) {
    *error = path + ": not a capsule folder (no " + kManifestName + ") nor a directory";
    return folders;
  }
  for (const fs::directory_entry& e : fs::directory_iterator(path, ec))
    if (e.is_directory() && fs::exists(e.path() / kManifestName))
      folders.push_back(e.path().string());
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) *error = path + ": no capsule folder (with " + kManifestName + ") in it";
  return folders;
}

std::string FitFingerprint(const std::string& folder, const FitOptions& o) {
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
  key << std::hex << std::hash<std::string>{}(all.str()) << "-" << FitOptionsFingerprint(o);
  return key.str();
}

std::string FitOptionsFingerprint(const FitOptions& o) {
  std::ostringstream key;
  for (FitLaw law : o.laws) key << ToString(law) << ",";
  key << "-" << ToString(o.backend) << "-" << ToString(o.jacobian) << "-" << ToString(o.metric)
      << "-" << o.preset << "-" << o.free_eps << "-" << o.starts << "-" << std::hexfloat
      << o.max_wall_seconds;
  for (const auto& atlas : o.atlases) key << "-atlas:" << atlas->source;
  return key.str();
}

FitBatchResult RunFitBatch(const std::vector<std::string>& folders,
                           const FitBatchOptions& options) {
  FitBatchResult result;
  if (!options.IsValid(&result.message)) return result;
  if (folders.empty()) {
    result.status = FitBatchStatus::kIoError;
    result.message = "no capsule folder";
    return result;
  }
  const size_t n = folders.size();
  std::vector<size_t> mine(n);  // the folders this run fits: all, or its shard's
  std::iota(mine.begin(), mine.end(), 0);
  if (options.shard) mine = ShardTasks(*options.shard, n);
  result.folders = static_cast<int>(mine.size());
  const std::string out =
      options.shard ? (fs::path(options.out) / ShardName(*options.shard)).string() : options.out;
  result.out = out;
  std::error_code ec;
  fs::create_directories(fs::path(out) / "capsules", ec);
  if (ec) {
    result.status = FitBatchStatus::kIoError;
    result.message = "cannot create " + out + ": " + ec.message();
    return result;
  }
  // Left by a run that was killed while writing.
  RemoveStaleTemporaries(out);
  RemoveStaleTemporaries((fs::path(out) / "capsules").string());

  FitOptions fit_options = options.fit;
  FitShardRecord record;  // for a shard: incomplete until its end (header comment)
  if (options.shard) {
    record.shard = *options.shard;
    record.folders = folders;
    record.options_fingerprint = FitOptionsFingerprint(fit_options);
    record.options = fit_options;
    if (!WriteFitShard(out, record, &result.message)) {
      result.status = FitBatchStatus::kIoError;
      return result;
    }
  }
  const size_t laws = fit_options.laws.size();
  std::vector<FittedCapsule> capsules(n);
  std::vector<bool> finished(n, false);
  std::string io_error;
  std::mutex mutex;  // guards finished, law_fits, laws_left, io_error, progress and the files
  int progress_done = 0;
  const int progress_total = static_cast<int>(mine.size() * laws);
  const auto progress = [&](int units, const std::string& what) {  // with the mutex held
    progress_done += units;
    if (options.progress) options.progress({progress_done, progress_total, what});
  };
  const auto write_outputs = [&]() {  // with the mutex held, or before the threads start
    std::vector<FittedCapsule> done;
    for (size_t i = 0; i < n; ++i)
      if (finished[i]) done.push_back(capsules[i]);
    std::string e;
    if (!WriteFitOutputs(out, done, fit_options, &e) && io_error.empty()) io_error = e;
  };
  const auto best_of = [](const CapsuleFit& fit) {
    const LawFit* best = BestLaw(fit);
    return best ? std::string("best ") + ToString(best->law) : std::string(ToString(fit.status));
  };

  // A capsule's results go to a state file named by its id: of two folders whose ids give one
  // name, the later in the folders' order is skipped (it would overwrite the other's results,
  // and the result files hold one capsule per id). Every folder's manifest is read for it, not
  // only this shard's, so that a shard skips the folder the whole run skips.
  std::vector<std::string> same_name_as(n);  // the earlier folder, for a folder skipped so
  {
    std::map<std::string, size_t> first_with_name;
    for (size_t i = 0; i < n; ++i) {
      const ManifestResult m = LoadManifest((fs::path(folders[i]) / kManifestName).string());
      if (!m.ok) continue;  // reported, with the rest, when its shard reads the folder
      const auto [first, inserted] = first_with_name.emplace(SafeName(m.manifest.id), i);
      if (!inserted) same_name_as[i] = folders[first->second];
    }
  }

  // Reading the folders and the stored results is cheap: done first, in order.
  std::vector<std::string> states(n), fingerprints(n), skipped(n);
  std::vector<bool> unreadable(n, false);
  std::vector<size_t> to_fit;
  for (size_t i : mine) {
    FittedCapsule& c = capsules[i];
    std::vector<ReadError> errors;
    const bool read = LoadMeasuredCapsule(folders[i], &c.measured, &errors);
    if (read && !same_name_as[i].empty())
      errors.push_back({(fs::path(folders[i]) / kManifestName).string(), 0,
                        "capsule id '" + c.measured.id + "' names the results of " +
                            same_name_as[i] + " already (as " + SafeName(c.measured.id) +
                            "): expected one id per capsule"});
    if (!errors.empty() || !read) {
      unreadable[i] = true;
      std::string& why = skipped[i];
      for (const ReadError& r : errors) why += "\n  " + r.ToString();
      result.skipped.push_back(folders[i] + ":" + why);
      progress(static_cast<int>(laws), folders[i] + " skipped (invalid input)");
      continue;
    }
    states[i] = (fs::path(out) / "capsules" / (SafeName(c.measured.id) + ".json")).string();
    fingerprints[i] = FitFingerprint(folders[i], fit_options);
    FittedCapsule stored;
    std::string stored_fingerprint, e;
    if (ReadFitState(states[i], &stored, &stored_fingerprint, &e) &&
        stored_fingerprint == fingerprints[i]) {
      c = std::move(stored);
      finished[i] = true;
      ++result.resumed;
      progress(static_cast<int>(laws), c.fit.id + " (already done): " + best_of(c.fit));
    } else {
      to_fit.push_back(i);
    }
  }
  if (to_fit.size() < mine.size()) write_outputs();

  // The tasks, longest capsule first (header comment).
  struct Task {
    size_t capsule, law;
    double capsule_cost, cost;
  };
  std::vector<Task> tasks;
  for (size_t i : to_fit) {
    const size_t first = tasks.size();
    double total = 0.0;
    for (size_t j = 0; j < laws; ++j) {
      const double cost = FitCostEstimate(capsules[i].measured, fit_options.laws[j], fit_options);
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
  // The results do not depend on FitOptions::threads.
  fit_options.threads =
      std::max(1, options.jobs / static_cast<int>(std::max<size_t>(1, tasks.size())));
  std::vector<std::vector<LawFit>> law_fits(n, std::vector<LawFit>(laws));
  std::vector<size_t> laws_left(n, laws);

  ParallelFor(tasks.size(), options.jobs, [&](size_t t) {
    const Task task = tasks[t];
    if (Stopped(fit_options)) return;
    FittedCapsule& c = capsules[task.capsule];
    LawFit fit = FitLawToCapsule(c.measured, fit_options.laws[task.law], fit_options);
    if (Stopped(fit_options)) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      progress(1, c.measured.id + " " + ToString(fit.law) + ": " + ToString(fit.status));
      law_fits[task.capsule][task.law] = std::move(fit);
      if (--laws_left[task.capsule] > 0) return;
    }
    // This thread owns the capsule now: no other task touches it.
    c.fit = RankLawFits(c.measured, std::move(law_fits[task.capsule]), fit_options);
    if (Stopped(fit_options)) return;
    std::string e;
    const bool stored = WriteFitState(states[task.capsule], c, fingerprints[task.capsule], &e);
    std::lock_guard<std::mutex> lock(mutex);
    if (!stored && io_error.empty()) io_error = e;
    finished[task.capsule] = true;
    write_outputs();
    progress(0, c.fit.id + ": " + best_of(c.fit));
  });

  bool all_converged = true;
  for (size_t i = 0; i < n; ++i)
    if (finished[i]) {
      result.capsules.push_back(capsules[i]);
      all_converged = all_converged && capsules[i].fit.status == FitStatus::kConverged;
    }
  if (result.capsules.empty()) write_outputs();
  if (options.shard) {
    record.complete = io_error.empty() && !Stopped(fit_options);
    for (size_t i : mine) {
      FitShardEntry e{static_cast<int>(i), "", "", skipped[i]};
      if (finished[i]) {
        e.state = "capsules/" + fs::path(states[i]).filename().string();
        e.fingerprint = fingerprints[i];
      } else if (!unreadable[i]) {
        record.complete = false;  // neither fitted nor skipped: cut short
      }
      record.entries.push_back(std::move(e));
    }
    std::string e;
    if (!WriteFitShard(out, record, &e) && io_error.empty()) io_error = e;
  }
  result.message = io_error;
  if (!io_error.empty())
    result.status = FitBatchStatus::kIoError;
  else if (Stopped(fit_options))
    result.status = FitBatchStatus::kInterrupted;
  else if (!result.skipped.empty())
    result.status = FitBatchStatus::kInvalidData;
  else
    result.status = all_converged ? FitBatchStatus::kConverged : FitBatchStatus::kNotConverged;
  return result;
}

}  // namespace capfit
