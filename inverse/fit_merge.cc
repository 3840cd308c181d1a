#include "inverse/fit_merge.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "data/atomic_file.h"
#include "data/fit_outputs.h"
#include "data/fit_shard.h"
#include "data/fit_state.h"

namespace fs = std::filesystem;

namespace capfit {
namespace {

bool IsShardFolder(const fs::path& p) {
  std::error_code ec;
  return IsShardName(p.filename().string()) && fs::exists(p / kFitShardName, ec);
}

// The shard folders an input stands for, sorted; none where it cannot be read.
std::vector<fs::path> ShardFolders(const fs::path& input) {
  std::error_code ec;
  if (fs::exists(input / kFitShardName, ec)) return {input};
  std::vector<fs::path> found;
  for (fs::directory_iterator it(input, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory(ec) && IsShardFolder(it->path())) found.push_back(it->path());
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

std::string FitMergeResult::BriefReport() const {
  std::ostringstream s;
  if (status != Status::kMerged) return message;
  s << "merged " << shards << " shard" << (shards == 1 ? "" : "s") << ": " << capsules
    << " capsules, " << skipped.size() << " skipped";
  return s.str();
}

bool HoldsFitShards(const std::string& input) { return !ShardFolders(input).empty(); }

FitMergeResult MergeFitShards(const std::string& out, const std::vector<std::string>& inputs) {
  FitMergeResult r;
  const auto fail = [&r](FitMergeResult::Status status, const std::string& why) {
    r.status = status;
    r.message = why + "; nothing written";
    return r;
  };
  const auto invalid = [&fail](const std::string& why) {
    return fail(FitMergeResult::Status::kInvalidData, why);
  };
  std::vector<fs::path> folders;
  for (const std::string& input : inputs) {
    const std::vector<fs::path> found = ShardFolders(input);
    if (found.empty())
      return fail(FitMergeResult::Status::kIoError,
                  input + ": no fit shard folder (shard-K-of-N/" + kFitShardName + ") in it");
    folders.insert(folders.end(), found.begin(), found.end());
  }
  std::vector<FitShardRecord> records(folders.size());
  std::string error;
  for (size_t i = 0; i < folders.size(); ++i)
    if (!ReadFitShard((folders[i] / kFitShardName).string(), &records[i], &error))
      return invalid(error);

  // One whole batch: shards 0..N-1 of one N, each once and complete, of one batch.
  const FitShardRecord& first = records[0];
  const int n = first.shard.count;
  std::map<int, const fs::path*> by_index;  // (not a vector of N: N comes from a file)
  for (size_t i = 0; i < records.size(); ++i) {
    const FitShardRecord& s = records[i];
    const std::string name = folders[i].string();
    if (s.shard.count != n)
      return invalid(name + " is shard " + std::to_string(s.shard.index) + " of " +
                     std::to_string(s.shard.count) + ", " + folders[0].string() + " one of " +
                     std::to_string(n));
    if (by_index.count(s.shard.index))
      return invalid("shard " + std::to_string(s.shard.index) + " of " + std::to_string(n) +
                     " twice: " + by_index[s.shard.index]->string() + " and " + name);
    by_index[s.shard.index] = &folders[i];
    if (s.folders != first.folders || s.options_fingerprint != first.options_fingerprint)
      return invalid(name + " is a shard of another fit than " + folders[0].string() + " (" +
                     (s.folders != first.folders ? "other capsule folders" : "other options") +
                     ")");
    if (!s.complete)
      return invalid(name + " is incomplete (interrupted, or an output failed): run shard " +
                     std::to_string(s.shard.index) + "/" + std::to_string(n) +
                     " again, it resumes from its stored capsules");
    std::vector<size_t> owned;
    for (const FitShardEntry& e : s.entries) owned.push_back(static_cast<size_t>(e.folder));
    if (owned != ShardTasks(s.shard, s.folders.size()))
      return invalid(name + ": its capsule folders are not those of shard " +
                     std::to_string(s.shard.index) + " of " + std::to_string(n));
  }
  for (int k = 0; k < n; ++k)  // ends at the first missing shard, k <= the shards found
    if (!by_index.count(k))
      return invalid("shard " + std::to_string(k) + " of " + std::to_string(n) +
                     " is missing (" + ShardName({k, n}) + "/" + kFitShardName + ")");

  // The stored fits, in the batch's folder order.
  std::vector<FittedCapsule> capsules(first.folders.size());
  std::vector<bool> fitted(first.folders.size(), false);
  std::vector<std::string> skipped(first.folders.size());
  std::set<std::string> ids;
  for (size_t i = 0; i < records.size(); ++i)
    for (const FitShardEntry& e : records[i].entries) {
      if (e.state.empty()) {
        skipped[e.folder] = first.folders[e.folder] + ":" + e.reason;
        continue;
      }
      std::string fingerprint;
      const std::string path = (folders[i] / e.state).string();
      if (!ReadFitState(path, &capsules[e.folder], &fingerprint, &error)) return invalid(error);
      // FitFingerprint: the folder's files' hash, '-', the options' fingerprint. Another one is
      // another fit (a state overwritten since, by another capsule of the same file name).
      const std::string& options = records[i].options_fingerprint;
      if (fingerprint != e.fingerprint || fingerprint.size() <= options.size() ||
          fingerprint.compare(fingerprint.size() - options.size(), options.size(), options) != 0)
        return invalid(path + ": not the fit its shard records (other options or inputs)");
      // The results files hold one capsule per id (results.h5's groups are named by it).
      if (!ids.insert(capsules[e.folder].fit.id).second)
        return invalid(path + ": capsule id '" + capsules[e.folder].fit.id +
                       "' twice in the batch");
      fitted[e.folder] = true;
    }
  std::vector<FittedCapsule> done;
  for (size_t i = 0; i < capsules.size(); ++i) {
    if (fitted[i]) done.push_back(std::move(capsules[i]));
    if (!skipped[i].empty()) r.skipped.push_back(skipped[i]);
  }

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    return fail(FitMergeResult::Status::kIoError,
                out + ": cannot create the output folder: " + ec.message());
  RemoveStaleTemporaries(out);
  if (!WriteFitOutputs(out, done, first.options, &error)) {
    r.status = FitMergeResult::Status::kIoError;
    r.message = error;
    return r;
  }
  r.status = FitMergeResult::Status::kMerged;
  r.shards = n;
  r.capsules = static_cast<int>(done.size());
  return r;
}

}  // namespace capfit
