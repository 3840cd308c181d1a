// A sharded fit's shards combined (capfit merge, for capfit fit --shard K/N: inverse/fit_batch.h).
// Each input is a shard's folder (with its shard.json, data/fit_shard.h) or a folder standing for
// the shard-K-of-N/ folders in it. The shards must make one whole batch: shards 0..N-1 of one N,
// each once and complete, all of the same capsule folders and options fingerprint, each owning
// exactly its folders (data/shard.h) and each stored fit (data/fit_state.h) fitted with those
// options. Then their capsules, in the batch's folder order, are written by WriteFitOutputs
// (data/fit_outputs.h) into out/: the same results.json, results.csv, results-best.csv,
// results.h5 and report.html as the batch run whole, for the same fits. Nothing is written unless
// every check passes (capsule ids included: one capsule per id, as the files need).
#ifndef CAPFIT_INVERSE_FIT_MERGE_H_
#define CAPFIT_INVERSE_FIT_MERGE_H_

#include <string>
#include <vector>

namespace capfit {

struct FitMergeResult {
  enum class Status { kMerged, kIoError, kInvalidData };
  Status status = Status::kIoError;
  std::string message;  // why not merged
  int shards = 0;
  int capsules = 0;                   // written
  std::vector<std::string> skipped;   // folders the shards could not read, each with its errors
  std::string BriefReport() const;
};

// True when `input` is a fit shard's folder or holds one (shard-K-of-N/shard.json), as opposed to
// a sweep's shards (inverse/sweep_batch.h).
bool HoldsFitShards(const std::string& input);

FitMergeResult MergeFitShards(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_MERGE_H_
