// The fit options as results.json records them ("options": laws, backend, metric, preset,
// free_eps, max_wall_seconds, atlases) and as a fit shard's record (data/fit_shard.h) carries them
// to the merge, and back: the parsed options hold those fields (an atlas by its source alone) and
// defaults for the rest, which is all the result writers read.
#ifndef CAPFIT_DATA_FIT_OPTIONS_JSON_H_
#define CAPFIT_DATA_FIT_OPTIONS_JSON_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "inverse/fit.h"

namespace capfit {

nlohmann::json FitOptionsJson(const FitOptions& options);
// The --atlas files of a fit (each atlas's source), as the result files record them.
std::vector<std::string> AtlasSources(const FitOptions& options);
// False with *error naming the field.
bool ParseFitOptionsJson(const nlohmann::json& j, FitOptions* options, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_FIT_OPTIONS_JSON_H_
