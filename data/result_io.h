// Serialisation of forward results: JSON objects for the CLI and CSV profile/traction tables,
// each carrying the units note of units.h.
#ifndef CAPFIT_DATA_RESULT_IO_H_
#define CAPFIT_DATA_RESULT_IO_H_

#include <nlohmann/json.hpp>
#include <string>

#include "forward/capsule.h"
#include "forward/rigid_sphere.h"

namespace capfit {

nlohmann::json ToJson(const RigidSphereResult& result);

// CSV with a '#' header (what, units), then columns x, sigma, f_x, f_sigma per sphere node.
std::string RigidSphereTractionCsv(const RigidSphereResult& result);

// Descriptors and solver statistics; the numbers only when the status is steady.
nlohmann::json ToJson(const CapsuleSolution& solution);

// The steady profile: '#' header with parameters, status and units, then per material node
// theta (material polar angle), x, r, lambda1, lambda2, T1, T2, C1. Only for steady solutions.
std::string CapsuleProfileCsv(const CapsuleSolution& solution);

}  // namespace capfit

#endif  // CAPFIT_DATA_RESULT_IO_H_
