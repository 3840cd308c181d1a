#include "data/result_io.h"

#include <cmath>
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

namespace {
nlohmann::json ParametersJson(const CapsuleParameters& p) {
  nlohmann::json j;
  j["law"] = LawName(p.law);
  j["law_label"] = LawLabel(p.law);
  j["Ks_over_Gs"] = AreaModulusRatio(p.law);
  j["alpha"] = p.alpha;
  j["size"] = p.size;
  j["eps"] = p.eps;
  j["bending"] = p.bending;
  return j;
}
}  // namespace

nlohmann::json ToJson(const CapsuleSolution& s) {
  nlohmann::json j;
  j["status"] = ToString(s.status);
  j["message"] = s.message;
  j["parameters"] = ParametersJson(s.parameters);
  if (s.status == SolveStatus::kSteady) {
    j["Lx"] = s.Lx;
    j["Ly"] = s.Ly;
    j["Lfr"] = s.Lfr;
    j["Lm"] = s.Lm;
    j["Cf"] = s.Cf;
    j["Cr"] = s.Cr;
    j["T1f"] = s.T1f;
    j["T1r"] = s.T1r;
    j["T1max"] = s.T1max;
    j["lambda1_max"] = s.lambda1_max;
    j["dp"] = s.dp;
    j["dp_reciprocal"] = s.dp_reciprocal;
    j["U"] = s.U;
    j["volume_error"] = s.volume_error;
    j["residual"] = s.residual;
  } else {
    j["failure"] = ToString(s.failure);
    j["last_steady_eps"] = s.eps;
    if (std::isfinite(s.fold_eps)) j["fold_eps"] = s.fold_eps;
  }
  if (std::isfinite(s.max_growth_rate)) j["max_growth_rate"] = s.max_growth_rate;
  if (s.last_shape.valid()) {
    const ShapeEvidence& e = s.last_shape;
    nlohmann::json& l = j["last_shape"];
    l["eps"] = e.eps;
    l["tail_score"] = e.tail_score;
    l["min_T1"] = e.min_T1;
    l["min_T2"] = e.min_T2;
    l["max_C1"] = e.max_C1;
    l["membrane_intervals"] = e.intervals;
    if (std::isfinite(e.growth_rate)) l["growth_rate"] = e.growth_rate;
    // The width of a compressed rim's bending boundary layer (docs/model.md).
    if (e.min_T1 < 0.0) l["bending_length"] = std::sqrt(s.parameters.bending / -e.min_T1);
  }
  j["iterations"] = s.iterations;
  j["operator_evaluations"] = s.operator_evaluations;
  j["work"] = s.work;  // in work units (forward/capsule.h, EvaluationWork)
  j["continuation_steps"] = s.continuation_steps;
  j["membrane_intervals"] = s.membrane_intervals;
  j["wall_h"] = s.wall_h;
  j["wall_seconds"] = s.wall_seconds;
  nlohmann::json& cost = j["cost_seconds"];  // wall_seconds by component (forward/solve_cost.h)
  for (int c = 0; c < kSolveComponents; ++c)
    cost[ToString(static_cast<SolveComponent>(c))] = s.cost.seconds[c];
  j["sensitivity_evaluations"] = s.cost.sensitivity_evaluations;
  j["units"] = kUnitsNote;
  return j;
}

std::string CapsuleProfileCsv(const CapsuleSolution& s) {
  std::ostringstream out;
  const CapsuleParameters& p = s.parameters;
  out << "# capfit steady capsule profile at the material nodes (front pole first)\n"
      << "# law " << LawLabel(p.law) << ", alpha " << p.alpha << ", a/R " << p.size << ", eps "
      << p.eps << ", B " << p.bending << "; status " << ToString(s.status) << "\n"
      << "# units: " << kUnitsNote << "; theta is the material polar angle on the unstressed sphere\n"
      << "theta,x,r,lambda1,lambda2,T1,T2,C1\n";
  const int n = static_cast<int>(s.nodes.cols()) - 1;
  char line[256];
  for (int i = 0; i <= n; ++i) {
    const MembraneState& m = s.membrane;
    std::snprintf(line, sizeof line, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                  s.map.MaterialAngle(M_PI * i / n), s.nodes(0, i), s.nodes(1, i), m.lambda1[i],
                  m.lambda2[i], m.T1[i], m.T2[i], m.C1[i]);
    out << line;
  }
  return out.str();
}

}  // namespace capfit
