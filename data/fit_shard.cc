#include "data/fit_shard.h"

#include <fstream>

#include "data/atomic_file.h"
#include "data/fit_io.h"
#include "data/json_field.h"

namespace capfit {
namespace {

constexpr const char* kFormatName = "capfit fit shard";

}  // namespace

nlohmann::json FitShardJson(const FitShardRecord& r) {
  nlohmann::json j;
  j["format"] = kFormatName;
  j["version"] = kFitShardVersion;
  j["shard"] = r.shard.index;
  j["shards"] = r.shard.count;
  j["complete"] = r.complete;
  j["options_fingerprint"] = r.options_fingerprint;
  j["options"] = FitOptionsJson(r.options);
  j["folders"] = r.folders;
  j["entries"] = nlohmann::json::array();
  for (const FitShardEntry& e : r.entries)
    j["entries"].push_back({{"folder", e.folder},
                            {"state", e.state},
                            {"fingerprint", e.fingerprint},
                            {"reason", e.reason}});
  return j;
}

bool ParseFitShard(const nlohmann::json& j, FitShardRecord* record, std::string* error) {
  std::string format, why;
  int version = 0;
  if (!j.is_object() || !Field(j, "format", &format, &why) || format != kFormatName) {
    *error = std::string("not a ") + kFormatName + " record";
    return false;
  }
  if (!Field(j, "version", &version, &why) || version != kFitShardVersion) {
    *error = "version " + (why.empty() ? std::to_string(version) : why) + ", expected " +
             std::to_string(kFitShardVersion);
    return false;
  }
  FitShardRecord r;
  nlohmann::json entries, options;
  if (!Field(j, "shard", &r.shard.index, &why) || !Field(j, "shards", &r.shard.count, &why) ||
      !Field(j, "complete", &r.complete, &why) ||
      !Field(j, "options_fingerprint", &r.options_fingerprint, &why) ||
      !Field(j, "options", &options, &why) || !Field(j, "folders", &r.folders, &why) ||
      !Field(j, "entries", &entries, &why) || !entries.is_array()) {
    *error = why.empty() ? "'entries' is not an array" : why;
    return false;
  }
  if (!r.shard.IsValid(error) || !ParseFitOptionsJson(options, &r.options, error)) return false;
  for (const nlohmann::json& e : entries) {
    FitShardEntry entry;
    if (!e.is_object() || !Field(e, "folder", &entry.folder, &why) ||
        !Field(e, "state", &entry.state, &why) ||
        !Field(e, "fingerprint", &entry.fingerprint, &why) ||
        !Field(e, "reason", &entry.reason, &why)) {
      *error = "entries: " + (why.empty() ? std::string("not an object") : why);
      return false;
    }
    if (entry.folder < 0 || entry.folder >= static_cast<int>(r.folders.size())) {
      *error = "entries: folder " + std::to_string(entry.folder) + " is not one of the " +
               std::to_string(r.folders.size()) + " folders";
      return false;
    }
    // A stored fit lies in the shard's capsules/ folder, never elsewhere.
    if (!entry.state.empty() &&
        (entry.state.rfind("capsules/", 0) != 0 || entry.state.find("..") != std::string::npos ||
         entry.state.find('/', 9) != std::string::npos)) {
      *error = "entries: state '" + entry.state + "' is not a file in the shard's capsules/";
      return false;
    }
    r.entries.push_back(std::move(entry));
  }
  *record = std::move(r);
  return true;
}

bool WriteFitShard(const std::string& directory, const FitShardRecord& record,
                   std::string* error) {
  return WriteFileAtomically(FitOutputPath(directory, kFitShardName),
                             FitShardJson(record).dump(2) + "\n", error);
}

bool ReadFitShard(const std::string& path, FitShardRecord* record, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  std::string why = "not valid JSON (truncated?)";
  if (!j.is_discarded() && ParseFitShard(j, record, &why)) return true;
  *error = path + ": " + why;
  return false;
}

}  // namespace capfit
