#include "data/fit_shard.h"

#include <fstream>
#include <memory>

#include "data/atomic_file.h"
#include "data/fit_io.h"

namespace capfit {
namespace {

constexpr const char* kFormatName = "capfit fit shard";

// j[key] as a T; false with *error naming the key when it is missing or of another type.
template <class T>
bool Field(const nlohmann::json& j, const char* key, T* value, std::string* error) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) {
    *error = std::string("'") + key + "' missing";
    return false;
  }
  try {
    *value = it->get<T>();
  } catch (const nlohmann::json::exception&) {
    *error = std::string("'") + key + "' is not of the expected type";
    return false;
  }
  return true;
}

}  // namespace

nlohmann::json FitOptionsJson(const FitOptions& options) {
  nlohmann::json o;
  o["laws"] = nlohmann::json::array();
  for (FitLaw l : options.laws) o["laws"].push_back(ToString(l));
  o["backend"] = ToString(options.backend);
  o["metric"] = ToString(options.metric);
  o["preset"] = options.preset;
  o["free_eps"] = options.free_eps;
  o["max_wall_seconds"] = options.max_wall_seconds;
  o["atlases"] = nlohmann::json::array();
  for (const auto& atlas : options.atlases) o["atlases"].push_back(atlas->source);
  return o;
}

bool ParseFitOptionsJson(const nlohmann::json& j, FitOptions* options, std::string* error) {
  if (!j.is_object()) {
    *error = "options: not an object";
    return false;
  }
  FitOptions o;
  std::vector<std::string> laws, atlases;
  std::string backend, metric;
  std::string why;
  if (!Field(j, "laws", &laws, &why) || !Field(j, "backend", &backend, &why) ||
      !Field(j, "metric", &metric, &why) || !Field(j, "preset", &o.preset, &why) ||
      !Field(j, "free_eps", &o.free_eps, &why) ||
      !Field(j, "max_wall_seconds", &o.max_wall_seconds, &why) ||
      !Field(j, "atlases", &atlases, &why)) {
    *error = "options: " + why;
    return false;
  }
  std::string list;
  for (const std::string& l : laws) list += (list.empty() ? "" : ",") + l;
  if (!ParseFitLawList(list, &o.laws, &why)) {
    *error = "options: laws: " + why;
    return false;
  }
  if (!ParseFitBackend(backend, &o.backend) || !ParseProfileMetric(metric, &o.metric)) {
    *error = "options: unknown backend '" + backend + "' or metric '" + metric + "'";
    return false;
  }
  for (const std::string& source : atlases) {
    auto atlas = std::make_shared<Atlas>();
    atlas->source = source;
    o.atlases.push_back(std::move(atlas));
  }
  *options = std::move(o);
  return true;
}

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
    j["entries"].push_back({{"folder", e.folder}, {"state", e.state}, {"reason", e.reason}});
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
        !Field(e, "state", &entry.state, &why) || !Field(e, "reason", &entry.reason, &why)) {
      *error = "entries: " + (why.empty() ? std::string("not an object") : why);
      return false;
    }
    if (entry.folder < 0 || entry.folder >= static_cast<int>(r.folders.size())) {
      *error = "entries: folder " + std::to_string(entry.folder) + " is not one of the " +
               std::to_string(r.folders.size()) + " folders";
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
