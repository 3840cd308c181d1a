#include "inverse/model_curve.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "forward/presets.h"
#include "inverse/fit.h"

namespace capfit {

bool ModelCurveOptions::IsValid(std::string* error) const {
  if (points >= 2 && reach >= 1.0 && max_solve_work > 0.0) return true;
  if (error) *error = "ModelCurveOptions: at least 2 points, reach >= 1, a positive work limit";
  return false;
}

ModelCurve BestLawCurve(const LawFit& fit, const ModelCurveOptions& options) {
  ModelCurve curve;
  std::string error;
  CapsuleSolverOptions so;
  if (!options.IsValid(&error) || !ApplyPreset(options.preset, &so, &error)) {
    curve.message = error;
    return curve;
  }
  so.max_work = options.max_solve_work;
  so.stop = options.stop;
  const CapsuleSolution* fitted = nullptr;
  double eps_max = 0.0;
  for (const ProfileFit& p : fit.profiles)
    if (p.model.status == SolveStatus::kSteady && std::isfinite(p.eps)) {
      fitted = &p.model;
      eps_max = std::max(eps_max, p.eps);
    }
  if (!fitted || !(eps_max > 0.0)) {
    curve.message = "no steady model to take the parameters from";
    return curve;
  }
  CapsuleSolver solver(so);
  CapsuleParameters p = fitted->parameters;
  CapsuleSolution last;
  std::vector<double> columns[5];  // eps, Lx, Ly, Lfr, Cr
  for (int k = 1; k <= options.points; ++k) {
    p.eps = options.reach * eps_max * k / options.points;
    CapsuleSolution s = k == 1 ? solver.Solve(p) : solver.Solve(p, last);
    if (s.status != SolveStatus::kSteady) {
      curve.failure = s.failure;
      curve.failed_eps = p.eps;
      curve.message = s.message;
      break;
    }
    const double values[5] = {p.eps, s.Lx, s.Ly, s.Lfr, s.Cr};
    for (int c = 0; c < 5; ++c) columns[c].push_back(values[c]);
    last = std::move(s);
  }
  Eigen::VectorXd* out[5] = {&curve.eps, &curve.Lx, &curve.Ly, &curve.Lfr, &curve.Cr};
  for (int c = 0; c < 5; ++c)
    *out[c] = Eigen::Map<const Eigen::VectorXd>(columns[c].data(), columns[c].size());
  return curve;
}

}  // namespace capfit
