#include "inverse/fit_backends.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <nlopt.hpp>
#include <sstream>

#include "inverse/profile_metrics.h"

namespace capfit {
namespace fit_internal {
namespace {

// Ceres's view of the residual; exceptions become a failed evaluation.
struct CeresResidual {
  FitResidual* residual;
  bool operator()(double const* const* parameters, double* residuals) const {
    try {
      return residual->Evaluate(parameters[0], residuals);
    } catch (...) {
      return false;
    }
  }
};

// The residual with its Jacobian from the forward solutions' sensitivities
// (FitResidual::Jacobian); exceptions become a failed evaluation.
class SensitivityCost : public ceres::CostFunction {
 public:
  SensitivityCost(FitResidual* residual, int parameters) : residual_(residual) {
    set_num_residuals(residual->points());
    mutable_parameter_block_sizes()->push_back(parameters);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    try {
      if (!residual_->Evaluate(parameters[0], residuals)) return false;
      return !jacobians || !jacobians[0] || residual_->Jacobian(parameters[0], jacobians[0]);
    } catch (...) {
      return false;
    }
  }

 private:
  FitResidual* residual_;
};

// Ends the Ceres iterations once the fit must halt (the residual then fails at once, so the
// remaining iterations would only shrink the trust region).
class HaltCallback : public ceres::IterationCallback {
 public:
  explicit HaltCallback(const HaltCheck* halt) : halt_(halt) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return (*halt_)() == Halt::kNone ? ceres::SOLVER_CONTINUE : ceres::SOLVER_ABORT;
  }

 private:
  const HaltCheck* halt_;
};

// Seconds left before the deadline (the optimisers' own time limits); large when there is none.
double SecondsLeft(const HaltCheck& halt) {
  if (halt.deadline == Clock::time_point::max()) return 1e9;
  // At least 1 ms: NLopt reads a zero maxtime as no limit.
  return std::max(1e-3, std::chrono::duration<double>(halt.deadline - Clock::now()).count());
}

// NLopt's objective: 1/2 |r|^2 for the point distances, else the sum over profiles of the
// squared metric. An infeasible point gets a large finite value (DIRECT and BOBYQA need a
// number); an exception is kept and the optimisation force-stopped (nothing crosses the C
// callback).
struct NloptObjective {
  FitResidual* residual;
  const MeasuredCapsule* capsule;
  ProfileMetric metric;
  std::vector<double> r;
  std::exception_ptr error;
  nlopt::opt* opt = nullptr;
  const HaltCheck* halt = nullptr;  // force-stops the stage once the fit must halt
  static constexpr double kInfeasible = 1e12;

  static double Call(unsigned n, const double* x, double* grad, void* data) {
    (void)n;
    (void)grad;  // derivative-free algorithms only
    auto* self = static_cast<NloptObjective*>(data);
    try {
      return self->Value(x);
    } catch (...) {
      self->error = std::current_exception();
      self->opt->force_stop();
      return kInfeasible;
    }
  }

  double Value(const double* x) {
    if ((*halt)() != Halt::kNone) {
      opt->force_stop();
      return kInfeasible;
    }
    r.resize(residual->points());
    std::vector<ProfileFit> fits;
    if (!residual->Evaluate(x, r.data(),
                            metric == ProfileMetric::kRmsClosestPoint ? nullptr : &fits))
      return kInfeasible;
    if (metric == ProfileMetric::kRmsClosestPoint)
      return 0.5 * Eigen::Map<Eigen::VectorXd>(r.data(), r.size()).squaredNorm();
    double sum = 0.0;
    ProfileDistanceOptions po;
    po.metric = metric;
    for (size_t i = 0; i < fits.size(); ++i) {
      const Eigen::Matrix2Xd curve = CapsuleSolver::ProfileCurve(fits[i].model, kCurvePoints);
      po.crossing_scale = capsule->profiles[i].crossing_scale;
      const ProfileDistance d = ComputeProfileDistance(capsule->profiles[i].points, curve, po);
      if (d.status != ProfileStatus::kOk || !std::isfinite(d.value)) return kInfeasible;
      sum += d.value * d.value;
    }
    return sum;
  }
};

}  // namespace

std::unique_ptr<ceres::Problem> MakeCeresProblem(FitResidual* residual, const ParameterLayout& L,
                                                 FitJacobian jacobian, std::vector<double>* x) {
  ceres::CostFunction* cost = nullptr;
  if (jacobian == FitJacobian::kSensitivity) {
    cost = new SensitivityCost(residual, static_cast<int>(x->size()));
  } else {
    ceres::NumericDiffOptions diff;
    // Forward differences (k + 1 solves per Jacobian rather than 2k + 1): a step of 1e-4
    // relative keeps their O(h) error well below the data's noise and well above the solver's
    // 1e-8.
    diff.relative_step_size = 1e-4;
    auto* numeric = new ceres::DynamicNumericDiffCostFunction<CeresResidual, ceres::FORWARD>(
        new CeresResidual{residual}, ceres::TAKE_OWNERSHIP, diff);
    numeric->AddParameterBlock(static_cast<int>(x->size()));
    numeric->SetNumResiduals(residual->points());
    cost = numeric;
  }
  ceres::Problem::Options po;
  auto problem = std::make_unique<ceres::Problem>(po);
  problem->AddResidualBlock(cost, nullptr, x->data());
  for (size_t k = 0; k < L.free.size(); ++k) {
    problem->SetParameterLowerBound(x->data(), static_cast<int>(k), L.specs[L.free[k]].lower);
    problem->SetParameterUpperBound(x->data(), static_cast<int>(k), L.specs[L.free[k]].upper);
  }
  return problem;
}

bool ParameterJacobian(ceres::Problem* problem, Eigen::MatrixXd* jacobian) {
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs) ||
      crs.num_rows == 0 || crs.num_cols == 0)
    return false;
  *jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int i = crs.rows[row]; i < crs.rows[row + 1]; ++i)
      (*jacobian)(row, crs.cols[i]) = crs.values[i];
  return true;
}

Eigen::Index KeptSingularValues(const Eigen::VectorXd& s) {
  Eigen::Index kept = 0;
  while (kept < s.size() && s[kept] >= kSingularCutoff * s[0]) ++kept;
  return kept;
}

Eigen::MatrixXd ParameterCovariance(const Eigen::MatrixXd& J) {
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd inverse_squares = Eigen::VectorXd::Zero(s.size());
  for (Eigen::Index i = 0, kept = KeptSingularValues(s); i < kept; ++i)
    inverse_squares[i] = 1.0 / (s[i] * s[i]);
  return svd.matrixV() * inverse_squares.asDiagonal() * svd.matrixV().transpose();
}

bool RunCeres(ceres::Problem* problem, const FitOptions& o, const HaltCheck& halt,
              std::string* message, FitWork* work) {
  ceres::Solver::Options so;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  // The default 1e4 jumps to the bounds at once. From 0.1 the first three iterations of an Sk fit
  // of the examples were cut short by the radius (step ratios near 1, the radius tripled each
  // time); from 1 they take 2 to 3 iterations fewer to the same optimum, 10-25% faster; from 10
  // the Sk fit of es_a3_a083 stepped to where a solve costs seconds and took 141 s instead of 7
  // (bench/fit_table --laws sk --profiles 3; docs/results.md).
  so.initial_trust_region_radius = 1.0;
  // Ceres's line search along the step projected on the bounds stays on, although it evaluates
  // a whole forward-difference Jacobian at every trial: without it the right law's fit takes 40%
  // fewer evaluations, but a wrong law's fit along its feasibility boundary rejects most trial
  // steps and crawls (MR on sk_c1_a077 not converged after 50 iterations; docs/results.md).
  so.max_solver_time_in_seconds = SecondsLeft(halt);
  HaltCallback callback(&halt);
  so.callbacks.push_back(&callback);
  so.function_tolerance = 1e-6;
  so.parameter_tolerance = 1e-5;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  work->iterations += static_cast<int>(summary.iterations.size());
  work->jacobian_seconds += summary.jacobian_evaluation_time_in_seconds;
  *message = "ceres: " + summary.message + " (" + std::to_string(summary.iterations.size()) +
             " iterations)";
  return summary.IsSolutionUsable() && summary.termination_type != ceres::NO_CONVERGENCE;
}

nlopt::result OptimizeKeepingPoint(nlopt::opt& opt, const std::exception_ptr& error,
                                   std::vector<double>* x, double* value) {
  // NLopt's own exceptions only (the objective's callback lets none through), mapped back to
  // the result codes they stand for; out of memory propagates.
  nlopt::result result;
  try {
    result = opt.optimize(*x, *value);
  } catch (const nlopt::roundoff_limited&) {
    result = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    result = nlopt::FORCED_STOP;
  } catch (const std::invalid_argument&) {
    result = nlopt::INVALID_ARGS;
  } catch (const std::runtime_error&) {
    result = nlopt::FAILURE;
  }
  if (error) std::rethrow_exception(error);
  return result;
}

NloptStageOutcome ClassifyNloptResult(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return {true, "success"};
    case nlopt::STOPVAL_REACHED: return {true, "stopval_reached"};
    case nlopt::FTOL_REACHED: return {true, "ftol_reached"};
    case nlopt::XTOL_REACHED: return {true, "xtol_reached"};
    case nlopt::MAXEVAL_REACHED: return {true, "maxeval_reached"};
    case nlopt::MAXTIME_REACHED: return {true, "maxtime_reached"};
    case nlopt::ROUNDOFF_LIMITED: return {true, "roundoff_limited (the improved point kept)"};
    case nlopt::FORCED_STOP: return {false, "forced_stop"};
    case nlopt::FAILURE: return {false, "failure"};
    case nlopt::INVALID_ARGS: return {false, "invalid_args"};
    case nlopt::OUT_OF_MEMORY: return {false, "out_of_memory"};
    default: return {false, "unknown result"};
  }
}

// The global stage runs on `coarse` (the fast preset: its shapes are within 1e-3 R of the
// standard ones, docs/accuracy.md, far below what separates the global stage's samples), the
// local one on `residual`.
bool RunNlopt(FitResidual* residual, FitResidual* coarse, const MeasuredCapsule& capsule,
              const ParameterLayout& L, const FitOptions& o, const HaltCheck& halt,
              std::vector<double>* x, std::string* message) {
  const unsigned n = static_cast<unsigned>(x->size());
  std::vector<double> lo(n), hi(n);
  for (unsigned k = 0; k < n; ++k) {
    lo[k] = L.specs[L.free[k]].lower;
    hi[k] = L.specs[L.free[k]].upper;
  }
  NloptObjective objective{residual, &capsule, o.metric, {}, nullptr, nullptr, &halt};
  double best = NloptObjective::kInfeasible;
  std::ostringstream log;
  const auto stage = [&](nlopt::algorithm algorithm, int evaluations, const char* name) {
    nlopt::opt opt(algorithm, n);
    best = NloptObjective::kInfeasible;  // each stage's objective on its own resolution
    objective.opt = &opt;
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(&NloptObjective::Call, &objective);
    opt.set_maxeval(evaluations);
    opt.set_maxtime(SecondsLeft(halt));
    opt.set_xtol_rel(1e-5);
    std::vector<double> trial = *x;
    double value = NloptObjective::kInfeasible;
    const NloptStageOutcome outcome =
        ClassifyNloptResult(OptimizeKeepingPoint(opt, objective.error, &trial, &value));
    log << name << ": " << outcome.name << ", objective " << value << "; ";
    if (value < best) {
      best = value;
      *x = trial;
    }
    return outcome.usable;
  };
  if (o.global_evaluations > 0) {
    objective.residual = coarse;
    stage(nlopt::GN_DIRECT_L, o.global_evaluations, "DIRECT-L");
    objective.residual = residual;
  }
  const bool ok = stage(nlopt::LN_BOBYQA, 10 * o.max_iterations, "BOBYQA");
  *message = "nlopt: " + log.str();
  return ok && best < NloptObjective::kInfeasible;
}

}  // namespace fit_internal
}  // namespace capfit
