// The best law's shape descriptors along the flow strength, at its fitted parameters: the model
// curves of the reference paper's figures 11 and 12 (Lx, Lfr and Cr against eps), drawn in the
// report against the measured profiles' descriptors (profile_metrics.h, ComputeDescriptors).
// A short continuation in eps at the fitted alpha, law parameter and a/R: `points` eps evenly
// spaced up to `reach` times the largest fitted eps of the profiles, each solved from the one
// below (the first from the inflated sphere). Where a solve fails the curve ends there, with the
// solve's typed failure: the curve is drawn as far as the model has a steady shape.
#ifndef CAPFIT_INVERSE_MODEL_CURVE_H_
#define CAPFIT_INVERSE_MODEL_CURVE_H_

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>

#include "forward/capsule.h"

namespace capfit {

struct LawFit;

struct ModelCurveOptions {
  int points = 8;
  double reach = 1.15;          // the last eps, in units of the largest fitted one
  std::string preset = "fast";  // the fit's, so that the curve is the fitted model
  double max_solve_work = 4000.0;  // per solve, in work units (FitOptions::max_solve_work)
  std::function<bool()> stop;   // CapsuleSolverOptions::stop of its solves

  bool IsValid(std::string* error) const;
};

struct ModelCurve {
  // The steady points, in increasing eps: eps, and the descriptors of CapsuleSolution in R and
  // 1/R (Lx the length, Ly the width, Lfr front to rear pole, Cr the rear pole's curvature).
  Eigen::VectorXd eps, Lx, Ly, Lfr, Cr;
  SolveFailure failure = SolveFailure::kNone;  // of the first eps not reached, if any
  double failed_eps = std::numeric_limits<double>::quiet_NaN();
  std::string message;  // that solve's, or empty
};

// The curve of a converged law fit (its profiles' models give the parameters and eps); empty,
// with a message, for a fit without a steady model.
ModelCurve BestLawCurve(const LawFit& fit, const ModelCurveOptions& options);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_MODEL_CURVE_H_
