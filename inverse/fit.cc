#include "inverse/fit.h"

#include <ceres/problem.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>

#include "forward/presets.h"
#include "inverse/fit_backends.h"
#include "inverse/fit_layout.h"
#include "inverse/fit_minimum.h"
#include "inverse/fit_residual.h"
#include "inverse/fit_start.h"

namespace capfit {

using fit_internal::AtlasStart;
using fit_internal::Clock;
using fit_internal::FitResidual;
using fit_internal::FitSolverOptions;
using fit_internal::Halt;
using fit_internal::HaltCheck;
using fit_internal::kNaN;
using fit_internal::MakeCeresProblem;
using fit_internal::MakeLayout;
using fit_internal::MinimumTest;
using fit_internal::MinimumVerdict;
using fit_internal::ParameterCovariance;
using fit_internal::ParameterJacobian;
using fit_internal::ParameterLayout;
using fit_internal::RunCeres;
using fit_internal::RunNlopt;
using fit_internal::Seconds;
using fit_internal::TestMinimum;
using fit_internal::TestScale;
using fit_internal::VarianceScale;
bool ParseFitLawList(const std::string& list, std::vector<FitLaw>* laws, std::string* error) {
  laws->clear();
  std::stringstream entries(list);
  for (std::string name; std::getline(entries, name, ',');) {
    FitLaw law;
    if (!ParseLawFamily(name, &law)) {
      if (error) *error = "unknown law '" + name + "' (expected sk, mr, es, nh)";
      return false;
    }
    laws->push_back(law);
  }
  return true;
}

const char* ToString(FitBackend backend) {
  return backend == FitBackend::kCeres ? "ceres" : "nlopt";
}

bool ParseFitBackend(const std::string& name, FitBackend* backend) {
  for (FitBackend b : {FitBackend::kCeres, FitBackend::kNlopt})
    if (name == ToString(b)) {
      *backend = b;
      return true;
    }
  return false;
}

const char* ToString(FitJacobian jacobian) {
  return jacobian == FitJacobian::kSensitivity ? "sensitivity" : "differences";
}

bool ParseFitJacobian(const std::string& name, FitJacobian* jacobian) {
  for (FitJacobian j : {FitJacobian::kSensitivity, FitJacobian::kDifferences})
    if (name == ToString(j)) {
      *jacobian = j;
      return true;
    }
  return false;
}

void FitWork::AddForwardWork(const FitWork& other) {
  solves += other.solves;
  solve_seconds += other.solve_seconds;
  solve_operator_evaluations += other.solve_operator_evaluations;
  solve_cost += other.solve_cost;
  sensitivities += other.sensitivities;
  sensitivity_seconds += other.sensitivity_seconds;
  sensitivity_operator_evaluations += other.sensitivity_operator_evaluations;
}

const char* ToString(FitStatus status) {
  switch (status) {
    case FitStatus::kConverged: return "converged";
    case FitStatus::kNoSteadyState: return "no_steady_state";
    case FitStatus::kNotConverged: return "not_converged";
    case FitStatus::kInvalidInput: return "invalid_input";
    case FitStatus::kSolverEdge: return "solver_edge";
  }
  return "?";
}

static_assert(static_cast<int>(EvaluationFailure::kWorkLimit) + 1 == kEvaluationFailureKinds);

const char* ToString(EvaluationFailure failure) {
  switch (failure) {
    case EvaluationFailure::kNoSteadyState: return "no_steady_state";
    case EvaluationFailure::kNotConverged: return "not_converged";
    case EvaluationFailure::kUnderResolved: return "under_resolved";
    case EvaluationFailure::kUnstable: return "unstable";
    case EvaluationFailure::kTimeLimit: return "time_limit";
    case EvaluationFailure::kNonFinite: return "non_finite";
    case EvaluationFailure::kProfileDistance: return "profile_distance";
    case EvaluationFailure::kStopped: return "stopped";
    case EvaluationFailure::kWorkLimit: return "work_limit";
  }
  return "not_converged";
}

bool ParseEvaluationFailure(const std::string& name, EvaluationFailure* failure) {
  for (int k = 0; k < kEvaluationFailureKinds; ++k)
    if (name == ToString(static_cast<EvaluationFailure>(k))) {
      *failure = static_cast<EvaluationFailure>(k);
      return true;
    }
  return false;
}

EvaluationFailure EvaluationFailureOf(SolveFailure failure) {
  switch (failure) {
    case SolveFailure::kFold: return EvaluationFailure::kNoSteadyState;
    case SolveFailure::kUnderResolved: return EvaluationFailure::kUnderResolved;
    case SolveFailure::kUnstable: return EvaluationFailure::kUnstable;
    case SolveFailure::kNonFinite: return EvaluationFailure::kNonFinite;
    case SolveFailure::kTimeLimit: return EvaluationFailure::kTimeLimit;
    case SolveFailure::kStopped: return EvaluationFailure::kStopped;
    case SolveFailure::kWorkLimit: return EvaluationFailure::kWorkLimit;
    case SolveFailure::kNone:
    case SolveFailure::kStalled:
    case SolveFailure::kOutOfBounds:
    case SolveFailure::kSingular:
    case SolveFailure::kInvalidInput: return EvaluationFailure::kNotConverged;
  }
  return EvaluationFailure::kNotConverged;
}

std::string FailureGroup(const std::string& message) {
  return message.substr(0, std::min(message.find(':'), message.find(" (")));
}

bool FitOptions::IsValid(std::string* error) const {
  std::string what;
  const auto check = [&](const FitParameter& p, const char* name) {
    if (what.empty() && !(p.lower <= p.initial && p.initial <= p.upper))
      what = std::string(name) + ": the initial value must lie within its bounds";
  };
  check(alpha, "alpha");
  check(skalak_C, "C");
  check(evans_A, "A");
  check(mooney_psi, "psi");
  if (what.empty() && (alpha.lower < 0.0 || skalak_C.lower <= 0.0 || evans_A.lower < 1.0 ||
                       mooney_psi.lower < 0.0 || mooney_psi.upper > 1.0))
    what = "parameter bounds outside the laws' ranges (alpha >= 0, C > 0, A >= 1, 0 <= psi <= 1)";
  if (what.empty() && laws.empty()) what = "no law to fit";
  // max_wall_seconds up to 1e9 (30 years): a deadline the clock can represent.
  if (what.empty() &&
      !(max_iterations > 0 && global_evaluations >= 0 && max_wall_seconds >= 0.0 &&
        max_wall_seconds <= 1e9 && max_solve_work > 0.0 && start_solve_work > 0.0 &&
        max_membrane_intervals >= 8 && threads >= 1 && starts >= 1))
    what =
        "iteration, solve-work, start and thread limits must be positive, "
        "max_membrane_intervals at least 8, max_wall_seconds in [0, 1e9]";
  std::string preset_error;
  CapsuleSolverOptions probe;
  if (what.empty() && !ApplyPreset(preset, &probe, &preset_error)) what = preset_error;
  if (!what.empty() && error) *error = what;
  return what.empty();
}

LawFit FitLawToCapsule(const MeasuredCapsule& capsule, FitLaw law, const FitOptions& options) {
  const Clock::time_point t0 = Clock::now();
  LawFit out;
  out.law = law;
  std::string error;
  CapsuleSolverOptions so;
  if (!options.IsValid(&error) || !FitSolverOptions(options, &so, &error)) {
    out.status = FitStatus::kInvalidInput;
    out.message = error;
    return out;
  }
  if (capsule.profiles.empty() || !(capsule.size > 0.0 && capsule.size < 1.0)) {
    out.status = FitStatus::kInvalidInput;
    out.message = capsule.profiles.empty() ? "no profiles" : "capsule size a/R must be in (0, 1)";
    return out;
  }
  const ParameterLayout L = MakeLayout(capsule, law, options);
  for (size_t i = 0; i < L.specs.size(); ++i) {
    const FitParameter& spec = L.specs[i];
    if (!(std::isfinite(spec.initial) && std::isfinite(spec.lower) && std::isfinite(spec.upper))) {
      out.status = FitStatus::kInvalidInput;
      out.message =
          L.names[i] + ": start or bounds not finite" +
          (static_cast<int>(i) == L.modulus_index ? " (guessed from the profiles' mu V)" : "");
      return out;
    }
  }
  const double sigma = std::isfinite(capsule.sigma) && capsule.sigma > 0.0 ? capsule.sigma : 1.0;
  HaltCheck halt;
  if (options.max_wall_seconds > 0.0)
    halt.deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(options.max_wall_seconds));
  halt.stop = options.stop;
  FitResidual residual(capsule, law, L, so, sigma, options.threads, &halt);
  std::vector<double> x;
  for (int k : L.free) x.push_back(L.specs[k].initial);
  bool atlas_start = false;
  if (!options.atlases.empty())
    atlas_start = AtlasStart(capsule, law, L, options, sigma, &x, &out.global_stage);

  // The starting point must have a steady shape at every profile. When it has none, a few
  // stiffer starts are tried (OtherStarts); a law that has none at any of them is reported so,
  // as no_steady_state only when every start ended at a located fold (the paper's argument
  // against the neo-Hookean law). The starts are tried in two passes: first each with at most
  // start_solve_work per forward solve, so that a start whose continuation crawls for the
  // whole max_solve_work does not hold up a later one whose shapes come at once; then, when
  // none had a steady shape at every profile, the ones that reached that limit again with the
  // full one, those that had come furthest up the profiles first. A solve's result does not
  // depend on its limit unless it reaches it, so the verdict is that of every start tried with the
  // full limit.
  std::vector<double> r(residual.points());
  SolveStatus worst = SolveStatus::kSteady;
  std::vector<ProfileFit> fits;
  const auto start_from = [&](const std::vector<double>& y, std::ostream& log, bool* timed_out,
                              int* steady) {
    worst = SolveStatus::kSteady;
    fits.clear();
    if (residual.Evaluate(y.data(), r.data(), &fits, &worst)) return true;
    // Which profile failed and why (the first solves stop at the first failure), else the
    // evaluation's reason (a profile distance that failed).
    std::ostringstream why;
    *steady = static_cast<int>(std::count_if(fits.begin(), fits.end(), [](const ProfileFit& f) {
      return !f.name.empty() && f.model.status == SolveStatus::kSteady;
    }));
    for (const ProfileFit& f : fits)
      if (!f.name.empty() && f.model.status != SolveStatus::kSteady) {
        why << (why.tellp() > 0 ? ", " : "") << ToString(f.model.failure) << " at eps " << f.eps;
        *timed_out = *timed_out || f.model.failure == SolveFailure::kWorkLimit;
      }
    if (why.tellp() == 0) why << ToString(residual.last_failure());
    log << DescribeStart(L, y) << ": " << why.str();
    return false;
  };
  std::vector<std::vector<double>> candidates{x};
  if (options.starts > 1)
    for (std::vector<double>& y : OtherStarts(law, L, x, options.starts - 1))
      candidates.push_back(std::move(y));
  std::vector<char> timed_out(candidates.size(), false);
  std::vector<int> steady(candidates.size(), 0);  // profiles steady before the start failed
  std::vector<size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<SolveStatus> ended(candidates.size(), SolveStatus::kNotConverged);
  std::ostringstream failed_starts;
  bool ok = false;
  int tried = 0;
  const double quick = std::min(options.start_solve_work, so.max_work);
  for (const double limit : {quick, so.max_work}) {
    const bool again = tried > 0;
    if (again && (limit <= quick ||
                  std::none_of(timed_out.begin(), timed_out.end(), [](char t) { return t; })))
      break;
    residual.LimitSolveWork(limit);
    // The second pass tries first the starts that had come furthest up the profiles.
    if (again)
      std::stable_sort(order.begin(), order.end(),
                       [&](size_t a, size_t b) { return steady[a] > steady[b]; });
    for (size_t k : order) {
      if (ok) break;
      if (again && !timed_out[k]) continue;
      if (tried > 0 && halt() != Halt::kNone) break;  // (the first evaluation says why)
      if (tried++ > 0) residual.Forget();
      bool reached_limit = false;
      std::ostringstream log;
      ok = start_from(candidates[k], log, &reached_limit, &steady[k]);
      timed_out[k] = reached_limit;
      if (ok) {
        if (k > 0 || again)
          out.global_stage += (out.global_stage.empty() ? "" : "; ") + std::string("start at ") +
                              DescribeStart(L, candidates[k]) + " (start " +
                              std::to_string(k + 1) + "; no steady shape at: " +
                              failed_starts.str() + ")";
        x = candidates[k];
      } else {
        ended[k] = worst;
        failed_starts << (failed_starts.tellp() > 0 ? "; " : "") << log.str();
        if (timed_out[k] && !again) failed_starts << " (" << limit << " work units per solve)";
      }
    }
    if (ok) break;
  }
  residual.LimitSolveWork(so.max_work);
  out.work.start_seconds = Seconds(t0);
  const FitWork at_start = residual.work();
  out.work.start_solves = at_start.solves;
  out.work.start_solve_seconds = at_start.solve_seconds;
  const bool every_start_folds =
      !ok && std::all_of(ended.begin(), ended.end(),
                         [](SolveStatus e) { return e == SolveStatus::kNoSteadyState; });
  const int starts = static_cast<int>(candidates.size());
  std::string message;
  std::unique_ptr<ceres::Problem> problem;
  Eigen::MatrixXd jacobian;  // at x, once the optimiser has ended
  bool have_jacobian = false, tested = false;
  MinimumTest minimum;
  FitWork coarse_work;  // NLopt's global stage's solves
  if (ok) {
    const Clock::time_point search = Clock::now();
    try {
      if (options.backend == FitBackend::kCeres) {
        problem = MakeCeresProblem(&residual, L, options.jacobian, &x);
        ok = RunCeres(problem.get(), options, halt, &message, &out.work);
      } else {
        CapsuleSolverOptions fast;
        ApplyPreset("fast", &fast, nullptr);
        fast.max_wall_seconds = so.max_wall_seconds;
        FitResidual coarse(capsule, law, L, fast, sigma, options.threads, &halt);
        FitOptions local = options;
        if (atlas_start) local.global_evaluations = 0;  // the atlas was the global stage
        ok = RunNlopt(&residual, &coarse, capsule, L, local, halt, &x, &message);
        out.evaluations += coarse.evaluations();
        out.failed_evaluations += coarse.failed();
        for (int k = 0; k < kEvaluationFailureKinds; ++k) out.failures[k] += coarse.reasons()[k];
        coarse_work = coarse.work();
        problem = MakeCeresProblem(&residual, L, options.jacobian, &x);  // for the covariance
      }
    } catch (const std::exception& e) {
      ok = false;
      message = std::string("fit aborted: ") + e.what();
    }
    out.work.search_seconds = Seconds(search);
    const Clock::time_point end = Clock::now();
    double restarts_seconds = 0.0;  // the search's restarts from the end-point test
    // The profiles at the result (none when the fit was halted: they would fail at once).
    const auto result_profiles = [&] {
      fits.clear();
      return halt() == Halt::kNone && (residual.Recall(x.data(), r.data(), &fits) ||
                                       residual.Evaluate(x.data(), r.data(), &fits, &worst));
    };
    ok = result_profiles() && ok;
    // Is it a minimum, or the edge of the parameters the forward solves reach (fit_minimum.h)?
    // Where Ceres stopped short of one, it goes on from the better point, kMinimumRestarts times
    // at most. NLopt's other metrics are not this cost: their stopping criteria stand.
    const bool least_squares = options.backend == FitBackend::kCeres ||
                               options.metric == ProfileMetric::kRmsClosestPoint;
    // The Jacobian at the end point from the sensitivities (FitJacobian), else the search's
    // differences (a search on the sensitivities would only form the failed ones again).
    const auto end_point_jacobian = [&] {
      const std::unique_ptr<ceres::Problem> exact =
          MakeCeresProblem(&residual, L, FitJacobian::kSensitivity, &x);
      return ParameterJacobian(exact.get(), &jacobian) ||
             (options.jacobian == FitJacobian::kDifferences &&
              ParameterJacobian(problem.get(), &jacobian));
    };
    for (int restart = 0; ok && least_squares; ++restart) {
      if (!end_point_jacobian()) break;
      have_jacobian = tested = true;
      const Eigen::Map<const Eigen::VectorXd> rv(r.data(), r.size());
      minimum = TestMinimum(&residual, L, x, r, jacobian,
                            TestScale(capsule, rv, static_cast<int>(L.free.size())));
      if (minimum.verdict != MinimumVerdict::kDescends ||
          restart == fit_internal::kMinimumRestarts || options.backend != FitBackend::kCeres)
        break;
      have_jacobian = false;
      std::copy(minimum.trial.begin(), minimum.trial.end(), x.begin());
      std::string more;
      const Clock::time_point again = Clock::now();
      ok = RunCeres(problem.get(), options, halt, &more, &out.work);
      restarts_seconds += Seconds(again);
      message += "; " + minimum.message + "; " + more;
      ok = result_profiles() && ok;
    }
    if (tested) {
      message += "; " + minimum.message;
      ok = ok && (minimum.verdict == MinimumVerdict::kStationary ||
                  minimum.verdict == MinimumVerdict::kEdge);
    }
    out.work.end_seconds = Seconds(end) - restarts_seconds;
    out.work.search_seconds += restarts_seconds;
  } else if (halt() == Halt::kNone) {
    std::ostringstream why;
    for (const auto& [what, count] : residual.failures()) why << what << "; ";
    message = "no steady shape at any of " + std::to_string(starts) + " starts (" +
              failed_starts.str() + "): " + why.str();
    worst = every_start_folds ? SolveStatus::kNoSteadyState : SolveStatus::kNotConverged;
  }
  if (const Halt h = halt(); h != Halt::kNone) {
    ok = false;
    worst = SolveStatus::kNotConverged;
    fits.clear();  // solves cut short: nothing to report per profile
    char limit[96];
    std::snprintf(limit, sizeof limit, "wall-time limit (%g s per law) reached",
                  options.max_wall_seconds);
    message = (h == Halt::kStopped ? std::string("stopped by request") : std::string(limit)) +
              (message.empty() ? "" : "; " + message);
  }
  out.profiles = std::move(fits);
  out.points = residual.points();
  out.free_parameters = static_cast<int>(L.free.size());
  for (int k : L.free) out.parameter_names.push_back(L.names[k]);
  if (ok) {
    // Parameters only from a converged fit, or the best point at the solver's edge: an
    // unconverged fit's last iterate is no result.
    const std::vector<double> all = L.Full(x.data());
    out.alpha = all[0];
    if (L.law_index >= 0) out.law_parameter = all[L.law_index];
    if (L.modulus_index >= 0) out.shear_modulus = all[L.modulus_index];
    out.Ks_over_Gs = AreaModulusRatio(MakeLaw(law, L.law_index >= 0 ? all[L.law_index] : 1.0));
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), r.size());
    const int n = out.points, k = out.free_parameters;
    out.cost = 0.5 * rv.squaredNorm();
    out.rss = rv.squaredNorm() * sigma * sigma;
    out.rms = std::sqrt(out.rss / n);
    out.aic = 2.0 * k + n * std::log(out.rss / n);
    out.bic = k * std::log(double(n)) + n * std::log(out.rss / n);
    // Covariance from the Jacobian at the optimum; with sigma unknown, scaled by the residual
    // variance 2 cost/(n - k). None at the solver's edge: no minimum, no error ellipsoid.
    const bool edge = tested && minimum.verdict == MinimumVerdict::kEdge;
    const Eigen::MatrixXd cov =
        have_jacobian && !edge ? ParameterCovariance(jacobian) : Eigen::MatrixXd();
    if (k > 0 && cov.rows() == k && cov.allFinite()) {
      out.covariance = cov * VarianceScale(capsule, rv, k);
      const Eigen::VectorXd sd = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
      // A parameter with zero variance has no correlation (NaN, not 0/0 or x/0).
      out.correlation = out.covariance.cwiseQuotient(sd * sd.transpose()).unaryExpr([](double c) {
        return std::isfinite(c) ? c : kNaN;
      });
      for (int j = 0; j < k; ++j) {
        const int idx = L.free[j];
        if (idx == 0) out.alpha_error = sd[j];
        if (idx == L.law_index) out.law_parameter_error = sd[j];
        if (idx == L.modulus_index) out.shear_modulus_error = sd[j];
        if (L.first_eps >= 0 && idx >= L.first_eps) out.profiles[idx - L.first_eps].eps_error = sd[j];
      }
    }
    out.status = edge ? FitStatus::kSolverEdge : FitStatus::kConverged;
    if (edge) out.edge_failure = minimum.failure;
    out.message = message;
  } else {
    out.status = worst == SolveStatus::kNoSteadyState ? FitStatus::kNoSteadyState
                                                      : FitStatus::kNotConverged;
    out.message = message;
  }
  std::ostringstream failures;
  for (const auto& [what, count] : residual.failures()) failures << count << " x " << what << "; ";
  out.failure_summary = failures.str();
  if (!out.global_stage.empty()) out.message = out.global_stage + "; " + out.message;
  out.evaluations += residual.evaluations();
  out.failed_evaluations += residual.failed();
  for (int k = 0; k < kEvaluationFailureKinds; ++k) out.failures[k] += residual.reasons()[k];
  out.work.AddForwardWork(residual.work());
  out.work.AddForwardWork(coarse_work);
  out.wall_seconds = Seconds(t0);
  return out;
}

double FitCostEstimate(const MeasuredCapsule& capsule, FitLaw law, const FitOptions& options) {
  const ParameterLayout L = MakeLayout(capsule, law, options);
  return static_cast<double>(capsule.profiles.size()) * (L.free.size() + 1.0);
}

CapsuleFit RankLawFits(const MeasuredCapsule& capsule, std::vector<LawFit> laws,
                       const FitOptions& options) {
  const Clock::time_point t0 = Clock::now();
  CapsuleFit out;
  out.id = capsule.id;
  out.size = capsule.size;
  out.size_spread = capsule.size_spread;
  out.laws = std::move(laws);
  // Converged laws by AIC, then those at the solver's edge by theirs (an upper bound of the
  // law's), then the rest.
  const auto rank = [](const LawFit& l) {
    return l.status == FitStatus::kConverged ? 0 : l.status == FitStatus::kSolverEdge ? 1 : 2;
  };
  std::stable_sort(out.laws.begin(), out.laws.end(), [&](const LawFit& a, const LawFit& b) {
    if (rank(a) != rank(b)) return rank(a) < rank(b);
    return rank(a) < 2 && a.aic < b.aic;
  });
  if (!out.laws.empty() && out.laws.front().status == FitStatus::kConverged) {
    const LawFit& best = out.laws.front();
    out.status = FitStatus::kConverged;
    out.message = std::string("best law: ") + ToString(best.law);
    if (options.critical_route) {
      std::vector<double> eps;
      for (const ProfileFit& p : best.profiles) eps.push_back(p.eps);
      CriticalRouteOptions route;
      route.preset = options.preset;  // its eps_c bound alpha: a result, at the fit's resolution
      route.stop = options.stop;
      const double parameter = std::isfinite(best.law_parameter) ? best.law_parameter : 1.0;
      out.critical = EstimateAlphaFromTransition(capsule, eps, MakeLaw(best.law, parameter), route);
    }
    if (options.model_curve) {
      ModelCurveOptions curve;
      curve.preset = options.preset;
      curve.max_solve_work = options.max_solve_work;
      curve.stop = options.stop;
      out.curve = BestLawCurve(best, curve);
    }
  } else {
    out.status = out.laws.empty() ? FitStatus::kInvalidInput : out.laws.front().status;
    out.message = "no law converged";
  }
  out.wall_seconds = Seconds(t0);
  for (const LawFit& l : out.laws) out.wall_seconds += l.wall_seconds;
  return out;
}

CapsuleFit FitCapsule(const MeasuredCapsule& capsule, const FitOptions& options) {
  std::vector<LawFit> laws;
  for (FitLaw law : options.laws) laws.push_back(FitLawToCapsule(capsule, law, options));
  return RankLawFits(capsule, std::move(laws), options);
}

}  // namespace capfit
