#include "inverse/fit.h"

#include <Eigen/SVD>
#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <nlopt.hpp>
#include <numeric>
#include <sstream>
#include <thread>

#include "forward/presets.h"

namespace capfit {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kCurvePoints = 400;  // model polyline: chord sag below 1e-5 R at a/R ~ 1

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// How the flow strength enters: known eps per profile, one G_s for the capsule, or free eps.
enum class FlowMode { kKnownEps, kSharedModulus, kFreeEps };

FlowMode ChooseFlowMode(const MeasuredCapsule& c, const FitOptions& o) {
  const auto all = [&](auto has) {
    return std::all_of(c.profiles.begin(), c.profiles.end(), has);
  };
  if (!o.free_eps && all([](const MeasuredProfile& p) { return std::isfinite(p.eps); }))
    return FlowMode::kKnownEps;
  if (all([](const MeasuredProfile& p) { return std::isfinite(p.mu_V); }))
    return FlowMode::kSharedModulus;
  return FlowMode::kFreeEps;
}

const FitParameter* LawParameterSpec(FitLaw law, const FitOptions& o) {
  switch (law) {
    case FitLaw::kSkalak: return &o.skalak_C;
    case FitLaw::kEvansSkalak: return &o.evans_A;
    case FitLaw::kMooneyRivlin: return &o.mooney_psi;
    case FitLaw::kNeoHookean: return nullptr;
  }
  return nullptr;
}

MembraneLaw MakeLaw(FitLaw law, double parameter) {
  switch (law) {
    case FitLaw::kSkalak: return SkalakLaw{parameter};
    case FitLaw::kEvansSkalak: return EvansSkalakLaw{parameter};
    case FitLaw::kMooneyRivlin: return MooneyRivlinLaw{parameter};
    case FitLaw::kNeoHookean: return MooneyRivlinLaw{1.0};
  }
  return SkalakLaw{};
}

// The full parameter list of one law fit (alpha, law parameter, then G_s or one eps per profile)
// and which of them are free; the optimisers see only the free ones.
struct ParameterLayout {
  std::vector<std::string> names;
  std::vector<FitParameter> specs;
  std::vector<int> free;  // indices into names/specs
  int law_index = -1, modulus_index = -1, first_eps = -1;
  FlowMode flow = FlowMode::kKnownEps;

  std::vector<double> Full(const double* x) const {
    std::vector<double> all(specs.size());
    for (size_t i = 0; i < specs.size(); ++i) all[i] = specs[i].initial;
    for (size_t k = 0; k < free.size(); ++k) all[free[k]] = x[k];
    return all;
  }
  // Profile i's eps at the full parameter vector `all`: from the shared G_s, or its own.
  double Eps(const MeasuredCapsule& c, const std::vector<double>& all, size_t i) const {
    if (modulus_index >= 0) return c.profiles[i].mu_V / all[modulus_index];
    return all[first_eps + i];
  }
};

// The median of the profiles' mu V (each profile's eps times G_s).
double MedianMuV(const MeasuredCapsule& c) {
  std::vector<double> muV;
  for (const MeasuredProfile& p : c.profiles) muV.push_back(p.mu_V);
  std::sort(muV.begin(), muV.end());
  return muV[muV.size() / 2];
}

ParameterLayout MakeLayout(const MeasuredCapsule& c, FitLaw law, const FitOptions& o) {
  ParameterLayout L;
  L.flow = ChooseFlowMode(c, o);
  L.names.push_back("alpha");
  L.specs.push_back(o.alpha);
  if (const FitParameter* spec = LawParameterSpec(law, o)) {
    L.law_index = static_cast<int>(L.specs.size());
    L.names.push_back(LawParameterName(law));
    L.specs.push_back(*spec);
  }
  if (L.flow == FlowMode::kSharedModulus) {
    FitParameter g = o.shear_modulus;
    if (!(g.initial > 0.0)) {
      // Guess: the median profile at eps = 0.05, a moderate parachute-onset flow strength.
      g.initial = MedianMuV(c) / 0.05;
      g.lower = g.initial / 30.0;
      g.upper = g.initial * 30.0;
    }
    L.modulus_index = static_cast<int>(L.specs.size());
    L.names.push_back("G_s");
    L.specs.push_back(g);
  } else {
    L.first_eps = static_cast<int>(L.specs.size());
    for (const MeasuredProfile& p : c.profiles) {
      const bool known = std::isfinite(p.eps);
      L.names.push_back("eps[" + p.name + "]");
      L.specs.push_back({known ? p.eps : 0.05, 1e-3, 1.0, L.flow == FlowMode::kKnownEps});
    }
  }
  for (size_t i = 0; i < L.specs.size(); ++i)
    if (!L.specs[i].fixed) L.free.push_back(static_cast<int>(i));
  return L;
}

// Why a fit must stop before its optimiser does: the law's wall-time limit, or the caller's stop.
enum class Halt { kNone, kTimeLimit, kStopped };

// The halt of one law fit, shared by its residuals and their forward solvers.
struct HaltCheck {
  Clock::time_point deadline = Clock::time_point::max();
  std::function<bool()> stop;
  Halt operator()() const {
    if (stop && stop()) return Halt::kStopped;
    return Clock::now() > deadline ? Halt::kTimeLimit : Halt::kNone;
  }
};

// The residual of the fit, shared by both backends: one forward solve per profile (warm started
// from the last steady solution of that profile), then the distances of the measured points to
// the model curve with the axial offset optimised, divided by sigma. Returns false when a
// profile has no steady shape at these parameters, or a number on the way is not finite (an
// infeasible point for the optimiser), and at once, without solving, once `halt` says so.
class FitResidual {
 public:
  FitResidual(const MeasuredCapsule& capsule, FitLaw law, const ParameterLayout& layout,
              CapsuleSolverOptions solver_options, double sigma, int threads, const HaltCheck* halt)
      : capsule_(capsule),
        law_(law),
        layout_(layout),
        sigma_(sigma),
        threads_(threads),
        halt_(halt) {
    solver_options.stop = [halt] { return (*halt)() != Halt::kNone; };
    for (size_t i = 0; i < capsule.profiles.size(); ++i) {
      solvers_.push_back(std::make_unique<CapsuleSolver>(solver_options));
      last_.emplace_back();
    }
    for (const MeasuredProfile& p : capsule.profiles) points_ += static_cast<int>(p.points.cols());
  }

  int points() const { return points_; }
  int evaluations() const { return evaluations_; }
  int failed() const { return failed_; }
  const std::map<std::string, int>& failures() const { return failures_; }
  const std::array<int, kEvaluationFailureKinds>& reasons() const { return reasons_; }

  double EpsOf(const std::vector<double>& all, size_t i) const {
    return layout_.Eps(capsule_, all, i);
  }

  // Solves every profile at the free parameters x (on up to `threads` threads: the profiles'
  // solvers are independent); fills residuals (size points()) and, when asked, the per-profile
  // fits.
  bool Evaluate(const double* x, double* residuals, std::vector<ProfileFit>* fits = nullptr,
                SolveStatus* worst = nullptr) {
    ++evaluations_;
    const std::vector<double> all = layout_.Full(x);
    const size_t n = capsule_.profiles.size();
    const auto fail_all = [&](EvaluationFailure why, const std::string& message) {
      ++failed_;
      ++failures_[message];
      ++reasons_[static_cast<int>(why)];
      if (worst) *worst = SolveStatus::kNotConverged;
      return false;
    };
    if (const Halt h = (*halt_)(); h != Halt::kNone)
      return h == Halt::kStopped ? fail_all(EvaluationFailure::kStopped, "stopped by request")
                                 : fail_all(EvaluationFailure::kTimeLimit, "wall-time limit");
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(all[0]) || !std::isfinite(EpsOf(all, i)) ||
          (layout_.law_index >= 0 && !std::isfinite(all[layout_.law_index])))
        return fail_all(EvaluationFailure::kNonFinite, "non-finite parameter");
    std::vector<ProfileFit> out(n);
    std::vector<std::string> failure(n);
    std::vector<EvaluationFailure> reason(n, EvaluationFailure::kNotConverged);
    std::vector<bool> skipped(n, false);  // after a failure, in the first solves
    const auto solve = [&](size_t i, const CapsuleSolution& start) {
      const MeasuredProfile& m = capsule_.profiles[i];
      CapsuleParameters p;
      p.law = MakeLaw(law_, layout_.law_index >= 0 ? all[layout_.law_index] : 1.0);
      p.alpha = all[0];
      p.size = capsule_.size;
      p.eps = EpsOf(all, i);
      out[i] = {m.name, p.eps, kNaN, 0.0, kNaN, {}, solvers_[i]->Solve(p, start)};
      const CapsuleSolution& s = out[i].model;
      if (s.status != SolveStatus::kSteady) {
        failure[i] = std::string(ToString(s.failure)) + ": " + FailureGroup(s.message);
        reason[i] = EvaluationFailureOf(s.failure);
        return;
      }
      const Eigen::Matrix2Xd curve = CapsuleSolver::ProfileCurve(s, kCurvePoints);
      const ProfileDistance d = ComputeProfileDistance(m.points, curve);
      if (d.status != ProfileStatus::kOk) {
        failure[i] = "profile distance: " + d.message;
        reason[i] = EvaluationFailure::kProfileDistance;
        return;
      }
      out[i].offset = d.offset;
      out[i].distances = PointDistances(m.points, curve, d.offset);
      if (!std::isfinite(d.offset) || !out[i].distances.allFinite()) {
        failure[i] = "profile distance: not finite";
        reason[i] = EvaluationFailure::kNonFinite;
        return;
      }
      out[i].rms = std::sqrt(out[i].distances.squaredNorm() / out[i].distances.size());
      last_[i] = s;
    };
    const bool cold = std::any_of(last_.begin(), last_.end(), [](const CapsuleSolution& s) {
      return s.status != SolveStatus::kSteady;
    });
    if (cold) {
      // First solves: one continuation up the profiles in order of eps, each started from the
      // one below, rather than one from the sphere per profile; the first failure ends it (a
      // law with no steady state there has none at the larger eps either).
      std::vector<size_t> order(n);
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(),
                [&](size_t a, size_t b) { return EpsOf(all, a) < EpsOf(all, b); });
      const CapsuleSolution* start = nullptr;
      for (size_t i : order) {
        // Another profile's solution seeds the shape only: its warm state (capsule.h) was
        // measured at another eps on another solver, and inheriting it changed the node maps of
        // the continuation: data/examples/sk_c1_a095's eps = 0.375 profile then came out
        // under-resolved at the fast preset, and no law could be fitted.
        if (last_[i].status == SolveStatus::kSteady || !start) {
          solve(i, last_[i]);
        } else {
          CapsuleSolution shape = *start;
          shape.warm.reset();
          solve(i, shape);
        }
        if (!failure[i].empty()) break;
        start = &out[i].model;
      }
      for (size_t i = 0; i < n; ++i)
        if (failure[i].empty() && out[i].distances.size() == 0) skipped[i] = true;
    } else {
      std::vector<std::thread> pool;
      std::atomic<size_t> next{0};
      const auto work = [&]() {
        for (size_t i = next++; i < n; i = next++) solve(i, last_[i]);
      };
      for (int t = 1; t < std::min<int>(threads_, static_cast<int>(n)); ++t) pool.emplace_back(work);
      work();
      for (std::thread& t : pool) t.join();
    }

    bool ok = true, counted = false;
    int offset = 0;
    for (size_t i = 0; i < n; ++i) {
      if (skipped[i]) {
        ok = false;
        continue;
      }
      if (!failure[i].empty()) {
        if (!counted) {  // the evaluation's reason: its first failing profile's
          counted = true;
          const Halt h = (*halt_)();
          ++reasons_[static_cast<int>(h == Halt::kStopped     ? EvaluationFailure::kStopped
                                      : h == Halt::kTimeLimit ? EvaluationFailure::kTimeLimit
                                                              : reason[i])];
        }
        ok = false;
        ++failures_[failure[i]];
        if (worst && out[i].model.status != SolveStatus::kSteady) *worst = out[i].model.status;
        continue;
      }
      for (Eigen::Index j = 0; j < out[i].distances.size(); ++j)
        residuals[offset + j] = out[i].distances[j] / sigma_;
      offset += static_cast<int>(out[i].distances.size());
    }
    if (!ok) ++failed_;
    if (fits) *fits = std::move(out);
    return ok;
  }

 private:
  const MeasuredCapsule& capsule_;
  FitLaw law_;
  const ParameterLayout& layout_;
  double sigma_;
  int threads_;
  const HaltCheck* halt_;
  int points_ = 0;
  std::vector<std::unique_ptr<CapsuleSolver>> solvers_;
  std::vector<CapsuleSolution> last_;
  int evaluations_ = 0, failed_ = 0;
  std::map<std::string, int> failures_;
  std::array<int, kEvaluationFailureKinds> reasons_{};
};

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

std::unique_ptr<ceres::Problem> MakeCeresProblem(FitResidual* residual, const ParameterLayout& L,
                                                 std::vector<double>* x) {
  ceres::NumericDiffOptions diff;
  // Forward differences (k + 1 solves per Jacobian rather than 2k + 1): a step of 1e-4 relative
  // keeps their O(h) error well below the data's noise and well above the solver's 1e-8.
  diff.relative_step_size = 1e-4;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<CeresResidual, ceres::FORWARD>(
      new CeresResidual{residual}, ceres::TAKE_OWNERSHIP, diff);
  cost->AddParameterBlock(static_cast<int>(x->size()));
  cost->SetNumResiduals(residual->points());
  ceres::Problem::Options po;
  auto problem = std::make_unique<ceres::Problem>(po);
  problem->AddResidualBlock(cost, nullptr, x->data());
  for (size_t k = 0; k < L.free.size(); ++k) {
    problem->SetParameterLowerBound(x->data(), static_cast<int>(k), L.specs[L.free[k]].lower);
    problem->SetParameterUpperBound(x->data(), static_cast<int>(k), L.specs[L.free[k]].upper);
  }
  return problem;
}

// The covariance (J^T J)^+ of the fit's parameters at x, from one Jacobian of the problem's
// residuals: the pseudo-inverse through the thin SVD J = U S V^T, V S^-2 V^T, dropping the
// singular values below 1e-7 of the largest (a reciprocal condition number of J^T J below
// 1e-14), as ceres::Covariance does with DENSE_SVD and null_space_rank = -1. False when the
// Jacobian cannot be evaluated (a forward solve fails at a perturbed point, or the fit was halted
// meanwhile): Ceres 2.1's covariance goes on with an empty Jacobian then and reads past it.
bool ParameterCovariance(ceres::Problem* problem, Eigen::MatrixXd* covariance) {
  ceres::CRSMatrix jacobian;
  if (!problem->Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &jacobian) ||
      jacobian.num_rows == 0 || jacobian.num_cols == 0)
    return false;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(jacobian.num_rows, jacobian.num_cols);
  for (int row = 0; row < jacobian.num_rows; ++row)
    for (int i = jacobian.rows[row]; i < jacobian.rows[row + 1]; ++i)
      J(row, jacobian.cols[i]) = jacobian.values[i];
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd inverse_squares = Eigen::VectorXd::Zero(s.size());
  for (Eigen::Index i = 0; i < s.size() && s[i] >= 1e-7 * s[0]; ++i)
    inverse_squares[i] = 1.0 / (s[i] * s[i]);
  *covariance = svd.matrixV() * inverse_squares.asDiagonal() * svd.matrixV().transpose();
  return true;
}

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

bool RunCeres(ceres::Problem* problem, const FitOptions& o, const HaltCheck& halt,
              std::string* message) {
  ceres::Solver::Options so;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.initial_trust_region_radius = 0.1;  // the default 1e4 jumps to the bounds at once
  so.max_solver_time_in_seconds = SecondsLeft(halt);
  HaltCallback callback(&halt);
  so.callbacks.push_back(&callback);
  so.function_tolerance = 1e-6;
  so.parameter_tolerance = 1e-5;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  *message = "ceres: " + summary.message + " (" + std::to_string(summary.iterations.size()) +
             " iterations)";
  return summary.IsSolutionUsable() && summary.termination_type != ceres::NO_CONVERGENCE;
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
    if (!residual->Evaluate(x, r.data(), metric == ProfileMetric::kRmsClosestPoint ? nullptr : &fits))
      return kInfeasible;
    if (metric == ProfileMetric::kRmsClosestPoint)
      return 0.5 * Eigen::Map<Eigen::VectorXd>(r.data(), r.size()).squaredNorm();
    double sum = 0.0;
    ProfileDistanceOptions po;
    po.metric = metric;
    for (size_t i = 0; i < fits.size(); ++i) {
      const Eigen::Matrix2Xd curve = CapsuleSolver::ProfileCurve(fits[i].model, kCurvePoints);
      const ProfileDistance d = ComputeProfileDistance(capsule->profiles[i].points, curve, po);
      if (d.status != ProfileStatus::kOk || !std::isfinite(d.value)) return kInfeasible;
      sum += d.value * d.value;
    }
    return sum;
  }
};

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
    nlopt::result result = nlopt::FAILURE;
    try {
      result = opt.optimize(trial, value);
    } catch (const std::exception& e) {
      log << name << ": " << e.what() << "; ";
      return false;
    }
    if (objective.error) std::rethrow_exception(objective.error);
    log << name << ": result " << static_cast<int>(result) << ", objective " << value << "; ";
    if (value < best) {
      best = value;
      *x = trial;
    }
    return result > 0;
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

// The atlas's global stage (FitOptions::atlases): the cost of the interpolated atlas shapes on
// a lattice over the free parameters (the atlas's nodes and cell mid-points on the alpha and
// law-parameter axes; G_s from the median profile's mu V over the eps nodes and mid-points),
// within their bounds. True with *x the best point; false when the atlas cannot be used, *note
// saying why either way.
bool AtlasStart(const MeasuredCapsule& c, FitLaw law, const ParameterLayout& L,
                const FitOptions& o, double sigma, std::vector<double>* x, std::string* note) {
  const Atlas* atlas = nullptr;
  for (const std::shared_ptr<const Atlas>& a : o.atlases)
    if (a && a->law == ToString(law)) {
      atlas = a.get();
      break;
    }
  const auto refuse = [&](const std::string& why) {
    *note = why + "; exact global stage";
    return false;
  };
  if (!atlas) return refuse(std::string("no atlas of law ") + ToString(law));
  const std::string name = "atlas " + atlas->source;
  if (L.flow == FlowMode::kFreeEps)
    return refuse(name + ": free eps per profile are not searched in an atlas");
  if (atlas->bending != CapsuleParameters{}.bending) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": built with bending B %g, the fit's shapes have B %g",
                  atlas->bending, CapsuleParameters{}.bending);
    return refuse(name + buf);
  }
  const std::vector<double>& sizes = atlas->axes[kAtlasSize];
  if (!(c.size >= sizes.front() - 1e-9 && c.size <= sizes.back() + 1e-9)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": the capsule's a/R %.4g is outside the atlas's range [%g, %g]",
                  c.size, sizes.front(), sizes.back());
    return refuse(name + buf);
  }
  // Nodes and cell mid-points of an axis, within [lower, upper].
  const auto lattice = [](const std::vector<double>& g, double lower, double upper) {
    std::vector<double> v;
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (i > 0) v.push_back(0.5 * (g[i - 1] + g[i]));
      v.push_back(g[i]);
    }
    v.erase(std::remove_if(v.begin(), v.end(), [&](double t) { return t < lower || t > upper; }),
            v.end());
    return v;
  };
  std::vector<std::vector<double>> values(L.free.size());
  for (std::size_t k = 0; k < L.free.size(); ++k) {
    const int idx = L.free[k];
    const FitParameter& spec = L.specs[idx];
    if (idx == 0) {
      values[k] = lattice(atlas->axes[kAtlasAlpha], spec.lower, spec.upper);
    } else if (idx == L.law_index) {
      values[k] = lattice(atlas->axes[kAtlasLawParameter], spec.lower, spec.upper);
    } else if (idx == L.modulus_index) {
      const double muV = MedianMuV(c);
      for (double e : lattice(atlas->axes[kAtlasEps], 0.0, 1e300)) {
        const double g = muV / e;
        if (g >= spec.lower && g <= spec.upper) values[k].push_back(g);
      }
    }
    if (values[k].empty())
      return refuse(name + ": no atlas value of " + L.names[idx] + " within its bounds");
  }
  ProfileDistanceOptions po;
  po.metric = o.backend == FitBackend::kNlopt ? o.metric : ProfileMetric::kRmsClosestPoint;
  double best = std::numeric_limits<double>::infinity();
  std::string first_refusal;
  int tried = 0, covered = 0;
  std::vector<std::size_t> at(values.size(), 0);
  std::vector<double> trial(values.size());
  while (true) {
    for (std::size_t k = 0; k < values.size(); ++k) trial[k] = values[k][at[k]];
    const std::vector<double> all = L.Full(trial.data());
    ++tried;
    double cost = 0.0;
    for (std::size_t i = 0; i < c.profiles.size() && std::isfinite(cost); ++i) {
      const double eps = L.Eps(c, all, i);
      const double parameter =
          L.law_index >= 0 ? all[L.law_index] : atlas->axes[kAtlasLawParameter].front();
      const AtlasShape shape = Interpolate(*atlas, {parameter, all[0], c.size, eps});
      if (shape.status != AtlasStatus::kOk) {
        if (first_refusal.empty()) first_refusal = shape.message;
        cost = std::numeric_limits<double>::infinity();
        break;
      }
      const ProfileDistance d = ComputeProfileDistance(c.profiles[i].points, shape.curve, po);
      if (d.status != ProfileStatus::kOk) {
        cost = std::numeric_limits<double>::infinity();
        break;
      }
      if (po.metric == ProfileMetric::kRmsClosestPoint)
        cost += 0.5 * PointDistances(c.profiles[i].points, shape.curve, d.offset).squaredNorm() /
                (sigma * sigma);
      else
        cost += d.value * d.value;
    }
    if (std::isfinite(cost)) {
      ++covered;
      if (cost < best) {
        best = cost;
        *x = trial;
      }
    }
    std::size_t k = 0;
    while (k < at.size() && ++at[k] == values[k].size()) at[k++] = 0;
    if (k == at.size()) break;
  }
  if (covered == 0)
    return refuse(name + ": none of its " + std::to_string(tried) + " shapes covers the profiles (" +
                  first_refusal + ")");
  std::ostringstream start;
  start << name << ": start at";
  for (std::size_t k = 0; k < L.free.size(); ++k)
    start << (k ? ", " : " ") << L.names[L.free[k]] << " " << (*x)[k];
  start << " (the best of " << covered << " atlas points";
  if (covered < tried) start << "; " << tried - covered << " not covered: " << first_refusal;
  start << ")";
  *note = start.str();
  return true;
}

}  // namespace

const char* ToString(FitLaw law) {
  switch (law) {
    case FitLaw::kSkalak: return "sk";
    case FitLaw::kMooneyRivlin: return "mr";
    case FitLaw::kNeoHookean: return "nh";
    case FitLaw::kEvansSkalak: return "es";
  }
  return "?";
}

bool ParseFitLaw(const std::string& name, FitLaw* law) {
  for (FitLaw l : {FitLaw::kSkalak, FitLaw::kMooneyRivlin, FitLaw::kNeoHookean, FitLaw::kEvansSkalak})
    if (name == ToString(l)) {
      *law = l;
      return true;
    }
  return false;
}

bool ParseFitLawList(const std::string& list, std::vector<FitLaw>* laws, std::string* error) {
  laws->clear();
  std::stringstream entries(list);
  for (std::string name; std::getline(entries, name, ',');) {
    FitLaw law;
    if (!ParseFitLaw(name, &law)) {
      if (error) *error = "unknown law '" + name + "' (expected sk, mr, es, nh)";
      return false;
    }
    laws->push_back(law);
  }
  return true;
}

const char* LawParameterName(FitLaw law) {
  switch (law) {
    case FitLaw::kSkalak: return "C";
    case FitLaw::kEvansSkalak: return "A";
    case FitLaw::kMooneyRivlin: return "psi";
    case FitLaw::kNeoHookean: return "";
  }
  return "";
}

const char* ToString(FitBackend backend) {
  return backend == FitBackend::kCeres ? "ceres" : "nlopt";
}

const char* ToString(FitStatus status) {
  switch (status) {
    case FitStatus::kConverged: return "converged";
    case FitStatus::kNoSteadyState: return "no_steady_state";
    case FitStatus::kNotConverged: return "not_converged";
    case FitStatus::kInvalidInput: return "invalid_input";
  }
  return "?";
}

static_assert(static_cast<int>(EvaluationFailure::kStopped) + 1 == kEvaluationFailureKinds);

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
  if (what.empty() && !(max_iterations > 0 && global_evaluations >= 0 && max_wall_seconds >= 0.0 &&
                        max_wall_seconds <= 1e9 && max_solve_seconds > 0.0 && threads >= 1))
    what = "iteration, solve-time and thread limits must be positive, max_wall_seconds in [0, 1e9]";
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
  if (!options.IsValid(&error) || !ApplyPreset(options.preset, &so, &error)) {
    out.status = FitStatus::kInvalidInput;
    out.message = error;
    return out;
  }
  if (capsule.profiles.empty() || !(capsule.size > 0.0 && capsule.size < 1.0)) {
    out.status = FitStatus::kInvalidInput;
    out.message = capsule.profiles.empty() ? "no profiles" : "capsule size a/R must be in (0, 1)";
    return out;
  }
  so.max_wall_seconds = std::min(so.max_wall_seconds, options.max_solve_seconds);
  so.routes.cold_fallback = false;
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

  // The starting point must be feasible; a law that has no steady shape there is reported so
  // (the paper's argument against the neo-Hookean law).
  std::vector<double> r(residual.points());
  SolveStatus worst = SolveStatus::kSteady;
  std::vector<ProfileFit> fits;
  bool ok = residual.Evaluate(x.data(), r.data(), &fits, &worst);
  std::string message;
  std::unique_ptr<ceres::Problem> problem;
  if (ok) {
    try {
      if (options.backend == FitBackend::kCeres) {
        problem = MakeCeresProblem(&residual, L, &x);
        ok = RunCeres(problem.get(), options, halt, &message);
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
        problem = MakeCeresProblem(&residual, L, &x);  // for the covariance
      }
    } catch (const std::exception& e) {
      ok = false;
      message = std::string("fit aborted: ") + e.what();
    }
    // The profiles at the result (none when the fit was halted: they would fail at once).
    fits.clear();
    ok = halt() == Halt::kNone && residual.Evaluate(x.data(), r.data(), &fits, &worst) && ok;
  } else if (halt() == Halt::kNone) {
    std::ostringstream why;
    for (const auto& [what, count] : residual.failures()) why << what << "; ";
    message = "no steady shape at the initial parameters: " + why.str();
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
    // Parameters only from a converged fit: an unconverged one's last iterate is no result.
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
    // variance 2 cost/(n - k).
    Eigen::MatrixXd cov;
    if (k > 0 && ParameterCovariance(problem.get(), &cov) && cov.rows() == k &&
        cov.allFinite()) {
      out.covariance = cov;
      if (!(std::isfinite(capsule.sigma) && capsule.sigma > 0.0) && n > k)
        out.covariance *= 2.0 * out.cost / (n - k);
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
    out.status = FitStatus::kConverged;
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
  std::stable_sort(out.laws.begin(), out.laws.end(), [](const LawFit& a, const LawFit& b) {
    const bool ca = a.status == FitStatus::kConverged, cb = b.status == FitStatus::kConverged;
    if (ca != cb) return ca;
    return ca && a.aic < b.aic;
  });
  if (!out.laws.empty() && out.laws.front().status == FitStatus::kConverged) {
    const LawFit& best = out.laws.front();
    out.status = FitStatus::kConverged;
    out.message = std::string("best law: ") + ToString(best.law);
    if (options.critical_route) {
      std::vector<double> eps;
      for (const ProfileFit& p : best.profiles) eps.push_back(p.eps);
      CriticalRouteOptions route;
      route.stop = options.stop;
      const double parameter = std::isfinite(best.law_parameter) ? best.law_parameter : 1.0;
      out.critical = EstimateAlphaFromTransition(capsule, eps, MakeLaw(best.law, parameter), route);
    }
  } else {
    out.status = out.laws.empty() ? FitStatus::kInvalidInput : out.laws.front().status;
    out.message = "no law could be fitted";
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
