#include "apps/merge_command.h"

#include <algorithm>
#include <cstdio>

#include "apps/command_args.h"
#include "apps/exit_codes.h"
#include "inverse/fit_merge.h"
#include "inverse/sweep_batch.h"

namespace {

int MergeFit(const std::string& out, const std::vector<std::string>& inputs) {
  const capfit::FitMergeResult r = capfit::MergeFitShards(out, inputs);
  switch (r.status) {
    case capfit::FitMergeResult::Status::kIoError:
      return Fail(r.message, kIoError);
    case capfit::FitMergeResult::Status::kInvalidData:
      return Fail(r.message, kInvalidData);
    case capfit::FitMergeResult::Status::kMerged:
      break;
  }
  for (const std::string& s : r.skipped)
    std::fprintf(stderr, "capfit merge: skipped by its shard: %s\n", s.c_str());
  std::printf("%s; wrote results.json, results.csv, results-best.csv, results.h5 and report.html "
              "in %s\n",
              r.BriefReport().c_str(), out.c_str());
  return kOk;
}

int MergeSweep(const std::string& out, const std::vector<std::string>& inputs) {
  const capfit::SweepMergeResult r = capfit::MergeSweepFolders(out, inputs);
  switch (r.status) {
    case capfit::SweepMergeResult::Status::kIoError:
      return Fail(r.message, kIoError);
    case capfit::SweepMergeResult::Status::kInvalidData:
      return Fail(r.message, kInvalidData);
    case capfit::SweepMergeResult::Status::kMerged:
      break;
  }
  std::printf("merged %d shard%s: %d branches, %zu points; wrote %s/sweep.csv and %s/sweep.h5\n",
              r.shards, r.shards == 1 ? "" : "s", r.branches, r.rows, out.c_str(), out.c_str());
  return kOk;
}

}  // namespace

int Merge(const std::string& out, std::vector<std::string> inputs) {
  if (inputs.empty()) inputs.push_back(out);
  // Fit shards where any input holds one: the fit merge then names the inputs that do not.
  return std::any_of(inputs.begin(), inputs.end(), capfit::HoldsFitShards)
             ? MergeFit(out, inputs)
             : MergeSweep(out, inputs);
}
