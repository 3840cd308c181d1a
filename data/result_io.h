// Serialisation of forward results: JSON objects for the CLI and CSV profile/traction tables,
// each carrying the units note of units.h.
#ifndef CAPFIT_DATA_RESULT_IO_H_
#define CAPFIT_DATA_RESULT_IO_H_

#include <nlohmann/json.hpp>
#include <string>

#include "forward/rigid_sphere.h"

namespace capfit {

nlohmann::json ToJson(const RigidSphereResult& result);

// CSV with a '#' header (what, units), then columns x, sigma, f_x, f_sigma per sphere node.
std::string RigidSphereTractionCsv(const RigidSphereResult& result);

}  // namespace capfit

#endif  // CAPFIT_DATA_RESULT_IO_H_
