// The record a shard of a sharded fit (capfit fit --shard K/N, data/shard.h) leaves in its folder,
// OUT/shard-K-of-N/shard.json, for capfit merge (inverse/fit_merge.h): which batch it belongs to
// (the whole batch's capsule folders in order, and the fingerprint of the options that decide a
// fit), which of those folders it owned, what became of each (finished, with the file of its
// stored fit under the shard's folder, or skipped as unreadable, with why), the options the
// result files record, and whether the shard ran to its end. A shard that was interrupted, or
// could not write a file, records complete = false, and the merge refuses it until it has been
// run again (it then resumes from its stored capsules). JSON, with a format name and version.
#ifndef CAPFIT_DATA_FIT_SHARD_H_
#define CAPFIT_DATA_FIT_SHARD_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/fit_options_json.h"
#include "data/shard.h"
#include "inverse/fit.h"

namespace capfit {

inline constexpr const char* kFitShardName = "shard.json";
inline constexpr int kFitShardVersion = 1;

struct FitShardEntry {
  int folder = 0;            // index in FitShardRecord::folders
  std::string state;         // the stored fit (data/fit_state.h), relative to the shard's
                             // folder (capsules/<name>.json); empty when skipped
  std::string fingerprint;   // the stored fit's (FitFingerprint, inverse/fit_batch.h)
  std::string reason;        // why it was skipped (the folder's read errors)
};

struct FitShardRecord {
  Shard shard;
  std::vector<std::string> folders;  // every capsule folder of the whole batch, in batch order
  std::string options_fingerprint;   // FitOptionsFingerprint (inverse/fit_batch.h)
  FitOptions options;                // what the result files record (fit_options_json.h)
  std::vector<FitShardEntry> entries;  // the folders the shard owns, in batch order
  bool complete = false;
};

nlohmann::json FitShardJson(const FitShardRecord& record);
bool ParseFitShard(const nlohmann::json& j, FitShardRecord* record, std::string* error);

// directory/shard.json, atomically; errors name the path.
bool WriteFitShard(const std::string& directory, const FitShardRecord& record,
                   std::string* error);
// False with *error naming the file for an unreadable, malformed or other-version record.
bool ReadFitShard(const std::string& path, FitShardRecord* record, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_FIT_SHARD_H_
