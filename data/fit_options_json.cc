#include "data/fit_options_json.h"

#include <memory>

#include "data/json_field.h"

namespace capfit {

std::vector<std::string> AtlasSources(const FitOptions& options) {
  std::vector<std::string> sources;
  for (const auto& atlas : options.atlases) sources.push_back(atlas->source);
  return sources;
}

nlohmann::json FitOptionsJson(const FitOptions& options) {
  nlohmann::json o;
  o["laws"] = nlohmann::json::array();
  for (FitLaw l : options.laws) o["laws"].push_back(ToString(l));
  o["backend"] = ToString(options.backend);
  o["metric"] = ToString(options.metric);
  o["preset"] = options.preset;
  o["free_eps"] = options.free_eps;
  o["max_wall_seconds"] = options.max_wall_seconds;
  o["atlases"] = AtlasSources(options);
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

}  // namespace capfit
