#include "inverse/sweep_batch.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "data/atomic_file.h"
#include "data/sweep_io.h"
#include "data/version.h"
#include "inverse/parallel.h"

namespace capfit {
namespace {

bool Stopped(const CapsuleSolverOptions& o) { return o.stop && o.stop(); }

// What decides a sweep's rows: a stored branch with another key is stale and solved again.
std::string SweepKey(const SweepBatchOptions& o) {
  std::string key = std::string(ToString(o.law)) + " " + o.preset + " " + o.method;
  char buf[64];
  for (const std::vector<double>* list : {&o.law_parameters, &o.alphas, &o.sizes, &o.eps}) {
    key += " |";
    for (double v : *list) {
      std::snprintf(buf, sizeof buf, " %.17g", v);
      key += buf;
    }
  }
  std::snprintf(buf, sizeof buf, " | %.17g %.17g", o.bending, o.solver.tube.end_gap);
  key += buf;
  if (o.curve_points > 0) key += " | atlas " + std::to_string(o.curve_points) + " points";
  return key;
}

}  // namespace

const char* ToString(SweepBatchStatus status) {
  switch (status) {
    case SweepBatchStatus::kDone:
      return "done";
    case SweepBatchStatus::kInterrupted:
      return "interrupted";
    case SweepBatchStatus::kIoError:
      return "io_error";
    case SweepBatchStatus::kInvalidOptions:
      return "invalid_options";
  }
  return "invalid_options";
}

bool SweepBatchOptions::Grid(std::vector<CapsuleParameters>* grid, std::string* error) const {
  grid->clear();
  if (eps.empty()) {
    if (error) *error = "eps: expected at least one capillary number";
    return false;
  }
  for (double lp : law_parameters)
    for (double alpha : alphas)
      for (double size : sizes) {
        CapsuleParameters p;
        p.law = MakeLaw(law, lp);
        p.alpha = alpha;
        p.size = size;
        p.bending = bending;
        for (double e : {eps.back(), eps.front()}) {
          p.eps = e;
          if (!p.IsValid(error)) return false;
        }
        grid->push_back(p);
      }
  return true;
}

bool SweepBatchOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (law_parameters.empty() || alphas.empty() || sizes.empty() || eps.empty())
    return fail("every list of the grid needs at least one value");
  if (!std::is_sorted(eps.begin(), eps.end())) return fail("eps: expected an ascending list");
  if (out.empty()) return fail("the output folder is empty");
  if (jobs < 1) return fail("jobs: expected at least 1 thread");
  if (curve_points < 0) return fail("curve_points: expected 0 (no atlas) or more");
  std::vector<CapsuleParameters> grid;
  return solver.IsValid(error) && Grid(&grid, error);
}

std::string SweepBatchResult::BriefReport() const {
  std::ostringstream s;
  s << ToString(status) << ": " << steady << " of " << points << " points steady (" << finished
    << " of " << branches << " branches finished, " << reused << " reused) in " << out;
  if (!message.empty()) s << "; " << message;
  return s.str();
}

SweepBatchResult RunSweepBatch(const SweepBatchOptions& o) {
  SweepBatchResult result;
  std::vector<CapsuleParameters> grid;
  if (!o.IsValid(&result.message) || !o.Grid(&grid, &result.message)) return result;
  // The tasks are the branches, in grid order; a shard solves its share into its own folder.
  std::vector<std::size_t> tasks(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) tasks[k] = k;
  result.out = o.out;
  if (o.shard) {
    tasks = ShardTasks(*o.shard, grid.size());
    result.out += "/" + ShardName(*o.shard);
  }
  result.branches = static_cast<int>(tasks.size());
  const std::string& out = result.out;
  const std::string branches = out + "/branches";
  std::error_code ec;
  std::filesystem::create_directories(branches, ec);
  if (ec) {
    result.status = SweepBatchStatus::kIoError;
    result.message = out + ": cannot create the output folder: " + ec.message();
    return result;
  }
  RemoveStaleTemporaries(out);
  RemoveStaleTemporaries(branches);
  const std::string key = SweepKey(o);
  const bool atlas = o.curve_points > 0;
  const std::string created_by =
      std::string(atlas ? "capfit atlas build" : "capfit sweep") + " (" + o.preset + " preset)";
  std::vector<std::vector<CapsuleSolution>> solved(tasks.size());
  std::vector<bool> finished(tasks.size(), false);
  std::atomic<bool> io_failed{false};  // then no further branch is started
  bool written = false;
  std::mutex mutex;  // guards the above, result and the output files (HDF5 is not thread safe)
  const auto fail = [&](const std::string& e) {  // with the mutex held
    if (result.message.empty()) result.message = e;
    io_failed = true;
  };
  // The finished branches in task order, whichever thread finished them.
  const auto write_outputs = [&]() {
    std::vector<CapsuleSolution> rows;
    std::vector<int> branch_of_row;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (finished[i]) {
        rows.insert(rows.end(), solved[i].begin(), solved[i].end());
        branch_of_row.insert(branch_of_row.end(), solved[i].size(), static_cast<int>(tasks[i]));
      }
    SweepTable table = MakeSweepTable(rows, branch_of_row, o.curve_points);
    if (atlas) {
      SweepTable::AtlasPart& part = table.atlas;
      part.tool_version = ToolVersion();
      part.law = ToString(o.law);
      part.preset = o.preset;
      part.command = o.command;
      int axis = 0;
      for (const std::vector<double>* list : {&o.law_parameters, &o.alphas, &o.sizes, &o.eps})
        part.grid[axis++] = *list;
    }
    table.created_by = created_by;
    table.fingerprint = key;
    table.branches = static_cast<int>(grid.size());
    table.shard = o.shard.value_or(Shard{});
    std::string e;
    if (!WriteSweepCsv(out + "/sweep.csv", table, &e) ||
        !WriteSweepHdf5(out + "/sweep.h5", table, &e))
      fail(e);
    written = true;
  };
  const auto log = [&o](const std::string& line) {
    if (o.log) o.log(line);
  };
  // After an interrupt only the stored branches are still collected (cheap, and finished).
  ParallelFor(tasks.size(), o.jobs, [&](std::size_t i) {
    if (io_failed) return;
    const std::size_t k = tasks[i];
    const CapsuleParameters& p0 = grid[k];
    const std::string state = branches + "/" + std::to_string(k) + ".json";
    const std::string fingerprint = key + " | branch " + std::to_string(k);
    std::vector<CapsuleSolution> branch;
    std::string stored, e;
    char line[256];
    const bool resumed = ReadSweepBranch(state, &branch, &stored, nullptr) &&
                         stored == fingerprint && branch.size() == o.eps.size();
    if (resumed) {
      std::snprintf(line, sizeof line, "%s alpha %g a/R %g: reused %s", LawLabel(p0.law).c_str(),
                    p0.alpha, p0.size, state.c_str());
      log(line);
    } else {
      if (Stopped(o.solver)) return;
      CapsuleSolver solver(o.solver);
      CapsuleSolution previous;
      for (double eps : o.eps) {
        CapsuleParameters p = p0;
        p.eps = eps;
        CapsuleSolution s = solver.Solve(p, previous);
        if (Stopped(o.solver)) break;
        std::snprintf(line, sizeof line, "%s alpha %g a/R %g eps %g: %s (%.1f s)",
                      LawLabel(p.law).c_str(), p.alpha, p.size, eps, ToString(s.status),
                      s.wall_seconds);
        log(line);
        if (s.status == SolveStatus::kSteady) previous = s;
        branch.push_back(std::move(s));
      }
      if (Stopped(o.solver)) return;  // a branch cut short is neither kept nor written
      if (!WriteSweepBranch(state, branch, fingerprint, &e)) {
        std::lock_guard<std::mutex> lock(mutex);
        fail(e);
        return;
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    result.reused += resumed;
    solved[i] = std::move(branch);
    finished[i] = true;
    // Rewritten after every branch: an interrupted sweep keeps the branches already finished.
    write_outputs();
  });
  // A shard that owns no branch (more shards than branches) still writes its (empty) files.
  if (!written && !Stopped(o.solver) && !io_failed) write_outputs();
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (!finished[i]) continue;
    ++result.finished;
    result.points += static_cast<int>(solved[i].size());
    for (const CapsuleSolution& s : solved[i]) result.steady += s.status == SolveStatus::kSteady;
  }
  if (io_failed)
    result.status = SweepBatchStatus::kIoError;
  else if (Stopped(o.solver))
    result.status = SweepBatchStatus::kInterrupted;
  else
    result.status = SweepBatchStatus::kDone;
  return result;
}

SweepMergeResult MergeSweepFolders(const std::string& out, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  SweepMergeResult r;
  const auto fail = [&r](SweepMergeResult::Status status, const std::string& why) {
    r.status = status;
    r.message = why;
    return r;
  };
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
      if (e.is_directory() && IsShardName(name) && fs::exists(e.path() / "sweep.h5"))
        found.push_back((e.path() / "sweep.h5").string());
    }
    if (found.empty())
      return fail(SweepMergeResult::Status::kIoError,
                  input + ": no shard folder with a sweep.h5 (shard-K-of-N/sweep.h5) in it");
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  std::vector<SweepTable> shards(files.size());
  std::string error;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!std::ifstream(files[i]))
      return fail(SweepMergeResult::Status::kIoError, files[i] + ": cannot open");
    if (!ReadSweepHdf5(files[i], &shards[i], &error))
      return fail(SweepMergeResult::Status::kInvalidData, error);
  }
  SweepTable merged;
  if (!MergeSweepShards(shards, files, &merged, &error))
    return fail(SweepMergeResult::Status::kInvalidData, error + "; nothing written");
  fs::create_directories(out, ec);
  if (ec)
    return fail(SweepMergeResult::Status::kIoError,
                out + ": cannot create the output folder: " + ec.message());
  RemoveStaleTemporaries(out);
  if (!WriteSweepCsv(out + "/sweep.csv", merged, &error) ||
      !WriteSweepHdf5(out + "/sweep.h5", merged, &error))
    return fail(SweepMergeResult::Status::kIoError, error);
  r.status = SweepMergeResult::Status::kMerged;
  r.shards = static_cast<int>(files.size());
  r.branches = merged.branches;
  r.rows = merged.rows();
  return r;
}

}  // namespace capfit
