#include "inverse/fit_residual.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "forward/presets.h"
#include "inverse/distance_derivative.h"
#include "inverse/parallel.h"
#include "inverse/profile_metrics.h"

namespace capfit {
namespace fit_internal {

bool FitSolverOptions(const FitOptions& options, CapsuleSolverOptions* so, std::string* error) {
  if (!ApplyPreset(options.preset, so, error)) return false;
  so->max_work = options.max_solve_work;
  so->resolution.max_membrane_intervals =
      std::max(so->resolution.membrane_intervals,
               std::min(so->resolution.max_membrane_intervals, options.max_membrane_intervals));
  so->routes.cold_fallback = false;
  return true;
}

namespace {

// s is the solution at p (the same parameters, exactly).
bool SolvedAt(const CapsuleSolution& s, const CapsuleParameters& p) {
  return s.status == SolveStatus::kSteady && s.parameters.alpha == p.alpha &&
         s.parameters.eps == p.eps && s.parameters.law.index() == p.law.index() &&
         LawParameter(s.parameters.law) == LawParameter(p.law);
}

}  // namespace

bool FitResidual::Evaluate(const double* x, double* residuals, std::vector<ProfileFit>* fits,
                           SolveStatus* worst) {
  // Ceres evaluates an accepted trial point again with its Jacobian: the same point, the same
  // answer, from memory (the solves from the point's own shapes would end where they start).
  if (const Evaluated* e = Find(x); e && (*halt_)() == Halt::kNone) {
    ++repeated_;
    std::copy(e->residuals.begin(), e->residuals.end(), residuals);
    if (fits) *fits = e->fits;
    return true;
  }
  ++evaluations_;
  const std::vector<double> all = layout_.Full(x);
  const size_t n = capsule_.profiles.size();
  const auto fail_all = [&](EvaluationFailure why, const std::string& message) {
    ++failed_;
    ++failures_[message];
    ++reasons_[static_cast<int>(why)];
    last_failure_ = why;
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
    const CapsuleParameters p = ParametersOf(all, i);
    out[i] = {m.name, p.eps, kNaN, 0.0, kNaN, {}, Solve(i, p, start)};
    const CapsuleSolution& s = out[i].model;
    if (s.status != SolveStatus::kSteady) {
      failure[i] = std::string(ToString(s.failure)) + ": " + FailureGroup(s.message);
      reason[i] = EvaluationFailureOf(s.failure);
      return;
    }
    const Eigen::Matrix2Xd curve = CapsuleSolver::ProfileCurve(s, kCurvePoints);
    ProfileDistance d = ComputeProfileDistance(m.points, curve);
    // Brent's offset is known to 1e-6 R, the Jacobian's to round-off (distance_derivative.h).
    if (d.status == ProfileStatus::kOk) d.offset = OptimalOffset(m.points, curve, d.offset);
    if (d.status != ProfileStatus::kOk) {
      failure[i] = "profile distance: " + d.message;
      reason[i] = EvaluationFailure::kProfileDistance;
      return;
    }
    out[i].offset = d.offset;
    out[i].distances = PointDistances(m.Samples(), curve, d.offset);
    if (!std::isfinite(d.offset) || !out[i].distances.allFinite()) {
      failure[i] = "profile distance: not finite";
      reason[i] = EvaluationFailure::kNonFinite;
      return;
    }
    out[i].rms = std::sqrt(out[i].distances.squaredNorm() / out[i].distances.size());
    last_[i] = s;
    near_[i].Add(s);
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
    // Each profile from its shape predicted at these parameters (shape_predictor.h). Where
    // Newton does not converge from there, the profile is continued to them from the nearest
    // steady shape (Approach); only where that fails too is the point infeasible.
    ParallelFor(n, threads_, [&](size_t i) {
      const CapsuleParameters p = ParametersOf(all, i);
      const ShapeStart start = near_[i].StartFor(p);
      solve(i, start.moved                                   ? start.predicted
               : start.nearest.status == SolveStatus::kSteady ? start.nearest
                                                              : last_[i]);
      if (failure[i].empty() || start.nearest.status != SolveStatus::kSteady ||
          IsStop(out[i].model.failure))
        return;
      std::string on_the_way;
      const CapsuleSolution s = Approach(i, start.nearest, p, &on_the_way);
      if (on_the_way.empty()) {
        failure[i].clear();
        solve(i, s);
      } else {
        failure[i] += "; " + on_the_way;
      }
    });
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
        last_failure_ = h == Halt::kStopped     ? EvaluationFailure::kStopped
                        : h == Halt::kTimeLimit ? EvaluationFailure::kTimeLimit
                                                : reason[i];
        ++reasons_[static_cast<int>(last_failure_)];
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
  if (!ok) {
    ++failed_;
  } else {
    const size_t free = layout_.free.size();
    Evaluated e{std::vector<double>(x, x + free), std::vector<double>(residuals, residuals + points_),
                out, 0.0};
    // Without their warm states, which hold the tube's factorisation (megabytes): a recalled
    // shape is a start like another profile's (Evaluate above), its sensitivity measured anew.
    for (ProfileFit& f : e.fits) f.model.warm.reset();
    for (double v : e.residuals) e.squared_norm += v * v;
    if (best_.x.empty() || e.squared_norm < best_.squared_norm) best_ = e;
    if (recent_.size() == kRecalled) recent_.erase(recent_.begin());
    recent_.push_back(std::move(e));
  }
  if (fits) *fits = std::move(out);
  return ok;
}

bool FitResidual::Jacobian(const double* x, double* jacobian) {
  const size_t free = layout_.free.size();
  // Ceres's line search asks for the Jacobian at its accepted point, and its next iteration
  // again: the same point, the same answer.
  if (std::equal(x, x + free, last_jacobian_x_.begin(), last_jacobian_x_.end())) {
    std::copy(last_jacobian_.begin(), last_jacobian_.end(), jacobian);
    return true;
  }
  const Evaluated* e = Find(x);
  if (!e) {
    ++failed_jacobians_;
    return false;
  }
  const std::vector<double> all = layout_.Full(x);
  const size_t n = capsule_.profiles.size();
  // The full parameter vector's index of each derivative the forward solver gives.
  std::vector<ModelParameter> which = {ModelParameter::kAlpha};
  if (layout_.law_index >= 0) which.push_back(ModelParameter::kLawParameter);
  which.push_back(ModelParameter::kEps);
  std::vector<int> rows(n + 1, 0);
  for (size_t i = 0; i < n; ++i)
    rows[i + 1] = rows[i] + static_cast<int>(capsule_.profiles[i].Samples().cols());
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(points_, all.size());
  std::vector<char> ok(n, 0);  // written by the threads, one element each
  ParallelFor(n, threads_, [&](size_t i) {
    const ProfileFit& f = e->fits[i];
    const CapsuleParameters p = ParametersOf(all, i);
    // The solution with its warm state (the tube's factorisation) when it is the last solved.
    const CapsuleSolution& s = SolvedAt(last_[i], p) ? last_[i] : f.model;
    const CapsuleSensitivity d = solvers_[i]->Sensitivity(s, which);
    {
      const std::lock_guard<std::mutex> lock(work_mutex_);
      ++work_.sensitivities;
      work_.sensitivity_seconds += d.wall_seconds;
      work_.sensitivity_operator_evaluations += d.operator_evaluations;
    }
    if (!d.ok) return;
    const MeasuredProfile& m = capsule_.profiles[i];
    // The polyline is linear in the nodes: its motion is the polyline of the nodes' motion.
    std::vector<Eigen::Matrix2Xd> motions;
    CapsuleSolution moved = s;
    moved.warm.reset();
    for (const Eigen::Matrix2Xd& dn : d.nodes) {
      moved.nodes = dn;
      motions.push_back(CapsuleSolver::ProfileCurve(moved, kCurvePoints));
    }
    const Eigen::MatrixXd dr = DistanceDerivatives(m.points, m.Samples(),
                                                   CapsuleSolver::ProfileCurve(s, kCurvePoints),
                                                   motions, f.offset) /
                               sigma_;
    for (size_t k = 0; k < which.size(); ++k) {
      // Into the full parameters: eps_i = mu V_i / G_s with a shared modulus, else eps_i itself
      // (a fixed parameter when given, dropped below with the other fixed ones).
      int column = which[k] == ModelParameter::kAlpha ? 0 : layout_.law_index;
      double chain = 1.0;
      if (which[k] == ModelParameter::kEps) {
        column = layout_.modulus_index >= 0 ? layout_.modulus_index
                                            : layout_.first_eps + static_cast<int>(i);
        if (layout_.modulus_index >= 0) chain = -p.eps / all[layout_.modulus_index];
      }
      full.block(rows[i], column, dr.rows(), 1) = chain * dr.col(k);
    }
    ok[i] = 1;
  });
  if (std::find(ok.begin(), ok.end(), 0) != ok.end() || !full.allFinite()) {
    ++failed_jacobians_;
    return false;
  }
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
      jacobian, points_, free);
  for (size_t k = 0; k < free; ++k) out.col(k) = full.col(layout_.free[k]);
  last_jacobian_x_.assign(x, x + free);
  last_jacobian_.assign(jacobian, jacobian + points_ * free);
  return true;
}

CapsuleSolution FitResidual::Approach(size_t i, CapsuleSolution s, const CapsuleParameters& p,
                                      std::string* failure) {
  const CapsuleParameters a = s.parameters;
  for (int k = 1; k < kApproachSteps; ++k) {
    const double t = static_cast<double>(k) / kApproachSteps;
    CapsuleParameters q = p;
    q.alpha = a.alpha + t * (p.alpha - a.alpha);
    q.eps = a.eps + t * (p.eps - a.eps);
    q.law = BlendLaws(a.law, p.law, t);
    CapsuleSolution next = Solve(i, q, s);
    if (next.status != SolveStatus::kSteady) {
      *failure = "continued from the nearest steady shape: " + std::string(ToString(next.failure));
      return next;
    }
    s = std::move(next);
  }
  return s;
}

CapsuleSolution FitResidual::Solve(size_t i, const CapsuleParameters& p,
                                   const CapsuleSolution& start) {
  CapsuleSolution s = solvers_[i]->Solve(p, start);
  const std::lock_guard<std::mutex> lock(work_mutex_);
  ++work_.solves;
  work_.solve_seconds += s.wall_seconds;
  work_.solve_operator_evaluations += s.operator_evaluations;
  work_.solve_cost += s.cost;
  return s;
}

const FitResidual::Evaluated* FitResidual::Find(const double* x) const {
  const std::vector<double> key(x, x + layout_.free.size());
  if (best_.x == key) return &best_;
  for (auto e = recent_.rbegin(); e != recent_.rend(); ++e)
    if (e->x == key) return &*e;
  return nullptr;
}

bool FitResidual::Recall(const double* x, double* residuals, std::vector<ProfileFit>* fits) {
  const Evaluated* found = Find(x);
  if (!found) return false;
  std::copy(found->residuals.begin(), found->residuals.end(), residuals);
  if (fits) *fits = found->fits;
  for (size_t i = 0; i < last_.size(); ++i) {
    last_[i] = found->fits[i].model;
    near_[i].Add(last_[i]);
  }
  return true;
}

}  // namespace fit_internal
}  // namespace capfit
