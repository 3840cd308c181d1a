// A grid of steady solves continued in eps (capfit sweep, capfit atlas build): one branch per
// (law parameter, alpha, a/R), solved at every eps in ascending order, each solve started from
// the branch's last steady shape, on one CapsuleSolver per branch (its tube cache and finer
// solvers). The scheduling, resume state and output files of such a grid.
//
// Work: the branches are the tasks, in grid order (law parameter slowest, a/R fastest), handed
// out to `jobs` threads; a shard (data/shard.h) solves its share of them into OUT/shard-K-of-N/.
// Resume: each finished branch is stored in OUT/branches/<k>.json (data/sweep_io.h) with a
// fingerprint of what decides its rows (law, preset, method, the four lists, B, the tube's end
// gap, an atlas's curve points); a rerun reads it back instead of solving while it matches.
// sweep.csv and sweep.h5 hold every finished branch in task order and are rewritten atomically
// after each, so an interrupted sweep keeps what it finished. When solver.stop returns true (an
// interrupt), a branch cut short is neither kept nor written, and only stored branches are still
// collected.
#ifndef CAPFIT_INVERSE_SWEEP_BATCH_H_
#define CAPFIT_INVERSE_SWEEP_BATCH_H_

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "data/shard.h"
#include "forward/capsule.h"

namespace capfit {

struct SweepBatchOptions {
  LawFamily law = LawFamily::kSkalak;
  // The grid's axes: every combination of the first three is a branch, solved at every eps.
  std::vector<double> law_parameters, alphas, sizes, eps;  // eps ascending
  double bending = CapsuleParameters{}.bending;
  CapsuleSolverOptions solver;  // every solve's; solver.stop also ends the sweep (an interrupt)
  std::string preset, method;   // the names solver was made from, for the files and fingerprint
  std::string out;              // output folder (a shard writes into its subfolder)
  int jobs = 1;
  std::optional<Shard> shard;  // empty: every branch
  int curve_points = 0;        // > 0: an atlas (capfit atlas build), this many points per curve
  std::string command;         // the command line, recorded in an atlas
  // Called after each solve and each reused branch, one line, from the worker threads (one call
  // at a time per branch). Empty: none.
  std::function<void(const std::string&)> log;

  // The grid's capsule parameters, each checked at both ends of the eps list (the branch starts at
  // the first); false with *error for the first invalid one.
  bool Grid(std::vector<CapsuleParameters>* grid, std::string* error) const;
  bool IsValid(std::string* error) const;
};

enum class SweepBatchStatus { kDone, kInterrupted, kIoError, kInvalidOptions };
const char* ToString(SweepBatchStatus status);

struct SweepBatchResult {
  SweepBatchStatus status = SweepBatchStatus::kInvalidOptions;
  std::string message;  // the first error, if any
  std::string out;      // the folder written: OUT, or OUT/shard-K-of-N
  int branches = 0;     // this run's (its shard's) branches
  int finished = 0, reused = 0;
  int points = 0, steady = 0;  // solves of the finished branches, and the steady ones
  std::string BriefReport() const;
};

SweepBatchResult RunSweepBatch(const SweepBatchOptions& options);

// A sharded sweep's files combined (capfit merge): each input a shard's sweep.h5, or a folder
// standing for its shard-K-of-N/sweep.h5 files (sorted); checked and merged (data/sweep_io.h,
// MergeSweepShards) into out/sweep.csv and out/sweep.h5, equal to the files of the sweep run
// whole. Nothing is written unless the shards make one whole sweep.
struct SweepMergeResult {
  enum class Status { kMerged, kIoError, kInvalidData };
  Status status = Status::kIoError;
  std::string message;  // why not merged
  int shards = 0, branches = 0;
  std::size_t rows = 0;
};
SweepMergeResult MergeSweepFolders(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_SWEEP_BATCH_H_
