#include "data/result_io.h"

#include <cstdio>
#include <sstream>

#include "data/units.h"

namespace capfit {

nlohmann::json ToJson(const RigidSphereResult& r) {
  nlohmann::json j;
  j["status"] = ToString(r.status);
  j["message"] = r.message;
  j["law"] = "rigid";
  if (r.status == SolveStatus::kSteady) {
    j["U"] = r.U;
    j["dp"] = r.dp;
    j["dp_reciprocal"] = r.dp_reciprocal;
    j["net_force"] = r.net_force;
  }
  j["unknowns"] = r.unknowns;
  j["units"] = kUnitsNote;
  return j;
}

std::string RigidSphereTractionCsv(const RigidSphereResult& r) {
  std::ostringstream out;
  out << "# capfit rigid sphere: traction of the fluid on the sphere at its collocation nodes\n"
      << "# units: " << kUnitsNote << "\n"
      << "# U = " << r.U << ", dp = " << r.dp << "\n"
      << "x,sigma,f_x,f_sigma\n";
  char line[160];
  for (int i = 0; i < r.nodes.cols(); ++i) {
    std::snprintf(line, sizeof line, "%.12g,%.12g,%.12g,%.12g\n", r.nodes(0, i), r.nodes(1, i),
                  r.traction(0, i), r.traction(1, i));
    out << line;
  }
  return out.str();
}

}  // namespace capfit
