#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "forward/capsule_impl.h"

namespace capfit {

CapsuleSolution CapsuleSolver::Impl::Continue(const Problem& pr, Eigen::VectorXd Z,
                                              double eps_start) {
  CapsuleSolution out;
  const double target = pr.p.eps;
  // Intermediate continuation points need not be converged as tightly as the target.
  const double loose = std::max(options.newton.velocity_tolerance, 1e-5);
  double eps_c = eps_start;
  double step = std::copysign(
      std::min(options.continuation.initial_eps_step, std::abs(target - eps_c)), target - eps_c);
  Eigen::VectorXd Z_prev;
  double eps_prev = -1.0;
  int remaps = 0;
  Evaluation ev;
  Failure why{SolveFailure::kStalled, "no continuation step taken"};
  bool have_solution = false;
  int steps = 0;
  // Every accepted shape these nodes resolve, in order: where more nodes start again when the
  // shape handed to them does not converge there (HandOver's fallback).
  std::vector<Handover> resolved;
  // The last of them at least 0.5% short of eps (in the continuation's direction), else the
  // first (invalid when there is none). Nearer, a finer solver's first steps pass its own fold and
  // stagnate (NH, alpha 3%, a/R 0.83: N = 112 started 2e-4 below its fold at eps 0.14973).
  const double direction = target >= eps_start ? 1.0 : -1.0;
  const auto behind = [&](double eps) {
    if (resolved.empty()) return Handover{};
    for (auto h = resolved.rbegin(); h != resolved.rend(); ++h)
      if (direction * (eps - h->eps) >= 0.005 * std::abs(eps)) return *h;
    return resolved.front();
  };
  const auto accept = [&](Eigen::VectorXd& Zt, double eps_t, Evaluation& trial) {
    Z_prev = Z;
    eps_prev = eps_c;
    Z = std::move(Zt);
    eps_c = eps_t;
    ev = std::move(trial);
    have_solution = true;
  };
  if (eps_start == 0.0 && options.newton.direct_iterations > 0 &&
      std::abs(target) > options.continuation.initial_eps_step) {
    // Straight to the target: the pseudo-transient iteration from the sphere follows the
    // capsule's relaxation in the flow, as the explicit method does, but with Newton's steps.
    // It is a probe (NewtonMode::kProbe), so that a failure costs a few evaluations. Its shape
    // is kept only when it is resolved, under tension everywhere (no stability question) and
    // asks for no node clustering, as the continuation's shape on the same uniform nodes would
    // (the same shape to the velocity tolerance in the measured cases, docs/accuracy.md).
    // Otherwise the continuation starts afresh, with the state it would have had, on the path
    // it takes without the probe: where a stalled continuation ends, and so its
    // no_steady_state verdict, depends on that path and its node maps (docs/model.md).
    // What a probe may change: the Broyden-corrected sensitivity it leaves on success, and the
    // tube around the capsule when it lengthens by more than the tube's margin (EnsureContainer).
    const CapsuleWarmState before = state;
    Eigen::VectorXd Zd = Z;
    Evaluation trial;
    MaterialMap denser;
    Failure unresolved;
    if (Newton(pr, target, options.newton.velocity_tolerance, 0.5, &Zd, &trial, &why,
               NewtonMode::kProbe) &&
        Resolved(Zd, trial, &unresolved) && !Compressed(trial.membrane) &&
        !DenserMap(trial, TailScore(Zd, trial), &denser)) {
      steps = 1;
      accept(Zd, target, trial);
    } else {
      state = before;
    }
  }
  while (!(have_solution && eps_c == target) && steps < options.continuation.max_steps) {
    ++steps;
    const double eps_t =
        (step == 0.0 || std::abs(target - eps_c) <= std::abs(step)) ? target : eps_c + step;
    Eigen::VectorXd Zt = Z;
    if (eps_prev >= 0.0 && eps_c != eps_prev)
      Zt += (Z - Z_prev) * ((eps_t - eps_c) / (eps_c - eps_prev));
    Evaluation trial;
    const int before = iterations;
    // From the sphere, a small pseudo-time step (the relaxation time of the capsule is O(1));
    // from a converged neighbour, almost pure Newton.
    const double dtau0 = have_solution || eps_start > 0.0 ? 100.0 : 0.5;
    bool converged = Newton(pr, eps_t, eps_t == target ? options.newton.velocity_tolerance : loose,
                            dtau0, &Zt, &trial, &why, NewtonMode::kFull);
    // The node clustering (AdaptNodes) needs the spectral tails to grow through its window step
    // by step. A step past the resolution limit that more than doubles them is too long: Newton
    // landed on a shape the nodes cannot follow (MR Psi = 1, a/R 0.8, N = 32, from eps 0.023 to
    // 0.040: from 0.05 to 20 times the thresholds, where no remap re-converged; in
    // Capsule.StableAtTheExtremes), so it is retried shorter. Not on the first step of a warm
    // start, whose start shape has no evaluation to score.
    if (converged && have_solution) {
      const double score = TailScore(Zt, trial);
      if (score > 1.0 && score > 2.0 * TailScore(Z, ev)) {
        converged = false;
        why.Set(SolveFailure::kUnderResolved, "the step's shape is beyond the resolution");
      }
    }
    if (converged) {
      accept(Zt, eps_t, trial);
      AdaptNodes(pr, eps_c, eps_c == target ? options.newton.velocity_tolerance : loose, &Z, &ev,
                 &Z_prev, &remaps);
      if (const double score = TailScore(Z, ev); score <= 1.0)
        resolved.push_back(Here(pr, Z, eps_c, score));
      if (eps_c == target) break;
      // Aim at about five Newton iterations per step.
      const int used = iterations - before;
      step *= used <= 3 ? 2.0 : used <= 6 ? 1.3 : 0.7;
      step = std::copysign(std::min(std::abs(step), options.continuation.max_eps_step), step);
    } else {
      step *= 0.5;
      if (std::abs(step) < options.continuation.min_eps_step || OutOfTime()) break;
    }
  }
  out.continuation_steps = steps;
  // The growth rate where the continuation in eps stalled (FollowBranch), while Z is that shape.
  double stall_rate = std::numeric_limits<double>::quiet_NaN();
  if (!(have_solution && eps_c == target)) {
    if (steps >= options.continuation.max_steps)
      why.Set(SolveFailure::kStalled, "continuation step limit reached");
    if (OutOfTime()) {
      why = StopReason();
    } else if (have_solution && eps_prev >= 0.0 && TailScore(Z, ev) <= 1.0) {
      // The continuation in eps cannot pass eps_c: follow the branch in its arclength, which
      // passes a turning point, to the target or to the fold it locates.
      BranchPoint last{Z, eps_c, ev};
      double fold_eps;
      const BranchEnd end =
          FollowBranch(pr, loose, Z_prev, eps_prev, &last, &remaps, &fold_eps, &stall_rate, &why);
      if (end == BranchEnd::kFailed && !IsStop(why.reason) &&
          (why.reason == SolveFailure::kUnderResolved || std::isfinite(fold_eps))) {
        // Past a fold the branch followed recedes from the target: more resolution starts from
        // a shape these nodes resolved before it (behind the fold), where the branch still led
        // towards the target, and follows the fold again itself (Sk C = 5, alpha 15%, a/R 1.0,
        // eps 0.002: from the receding branch's last shape, N = 72 ends at the wall too; from
        // the last resolved one, steady). Its fallback is the continuation's first shape.
        if (std::isfinite(fold_eps) && !resolved.empty()) {
          handover = behind(fold_eps);
          if (resolved.front().eps != handover.eps)
            handover.last_resolved = std::make_shared<const Handover>(resolved.front());
        } else {
          HandOver(pr, last.Z, last.eps, TailScore(last.Z, last.ev), behind(last.eps));
        }
      }
      out.fold_eps = fold_eps;
      if (end == BranchEnd::kTarget) {
        stall_rate = std::numeric_limits<double>::quiet_NaN();
        Z = std::move(last.Z);
        eps_c = target;
        ev = std::move(last.ev);
        AdaptNodes(pr, eps_c, options.newton.velocity_tolerance, &Z, &ev, &Z_prev, &remaps);
      } else if (end == BranchEnd::kFold) {
        char buf[240];
        // Followed down in eps (from a parachute towards weak flow), a branch that turns back
        // and runs away bounds that branch, not the capsule: another may hold the steady shape.
        const bool verdict = target > eps_c;
        std::snprintf(buf, sizeof buf,
                      verdict ? "no steady shape beyond eps* = %.6g: the steady branch folds "
                                "there and runs away beyond it (arclength continuation on "
                                "resolved shapes)"
                              : "the branch followed down in eps turns back at eps = %.6g, "
                                "above the target, and runs away",
                      fold_eps);
        Fail(&out, {verdict ? SolveFailure::kFold : SolveFailure::kStalled, ""}, buf);
        out.eps = fold_eps;
        out.last_shape = EvidenceOf(Z, eps_c, ev);
        out.last_shape.growth_rate = stall_rate;
        return out;
      }
    }
  }
  if (have_solution) {
    out.last_shape = EvidenceOf(Z, eps_c, ev);
    out.last_shape.growth_rate = stall_rate;
  }
  if (have_solution && eps_c == target) {
    Failure why_not;
    if (!Resolved(Z, ev, &why_not)) {
      Fail(&out, why_not, "converged but " + why_not.what);
      HandOver(pr, Z, eps_c, TailScore(Z, ev), behind(eps_c));
      out.eps = eps_prev >= 0.0 ? eps_prev : 0.0;  // the target itself is not a usable result
      return out;
    }
    const bool compressed = Compressed(ev.membrane);
    double rate = std::numeric_limits<double>::quiet_NaN();
    if (options.acceptance.check_stability && compressed) {
      if (!GrowthRate(pr, Z, eps_c, ev, &rate)) {
        Fail(&out, {SolveFailure::kSingular, ""},
             "converged, but the stability of the compressed shape could not be checked");
        out.eps = eps_prev >= 0.0 ? eps_prev : 0.0;
        return out;
      }
      if (rate > 0.0) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "converged to an unstable equilibrium (compressive tension, growth rate "
                      "%.3g V/R): the physical shape buckles away from it",
                      rate);
        Fail(&out, {SolveFailure::kUnstable, ""}, buf);
        out.max_growth_rate = rate;
        out.eps = eps_prev >= 0.0 ? eps_prev : 0.0;
        return out;
      }
    }
    out.status = SolveStatus::kSteady;
    out.failure = SolveFailure::kNone;
    out.message = "converged";
    Describe(pr, Z, eps_c, ev, &out);
    out.max_growth_rate = rate;
    return out;
  }
  char buf[400];
  std::snprintf(buf, sizeof buf, "continuation stopped: last steady eps = %.5g: %s", eps_c,
                why.what.c_str());
  Fail(&out, why, buf);
  // A branch beyond the resolution is not followed: where it would stall or fold depends on its
  // node maps (docs/model.md).
  const double score = have_solution ? TailScore(Z, ev) : 0.0;
  if (score > 1.0 && !IsStop(why.reason)) {
    out.failure = SolveFailure::kUnderResolved;
    HandOver(pr, Z, eps_c, score, behind(eps_c));
    std::snprintf(buf, sizeof buf,
                  "; the last steady shape is under-resolved (spectral tails %.3g times the "
                  "thresholds): a finer preset may go further",
                  score);
    out.message += buf;
  }
  out.eps = eps_c;
  return out;
}

CapsuleSolution CapsuleSolver::Impl::ViaPreInflation(const CapsuleParameters& p,
                                                     double eps_detour) {
  CapsuleParameters q = p;
  q.alpha = options.routes.alpha;
  q.eps = std::max(p.eps, eps_detour);
  return Intermediate(Path(q, Continue(MakeProblem(q), ColdStart(p.size), 0.0), p));
}

CapsuleSolution CapsuleSolver::Impl::ViaStifferArea(const CapsuleParameters& p) {
  // A = es_A solved at `eps` from the sphere, A lowered there, then eps continued to p.eps.
  const auto via = [&](double eps) {
    CapsuleParameters q = p;
    q.law = EvansSkalakLaw{options.routes.es_A};
    q.eps = eps;
    return Intermediate(Path(q, Continue(MakeProblem(q), ColdStart(p.size), 0.0), p));
  };
  CapsuleSolution s = via(p.eps);
  const double waypoint = options.routes.es_eps;
  if (s.status == SolveStatus::kSteady || IsStop(s.failure) || p.eps >= waypoint) return s;
  CapsuleSolution t = via(waypoint);
  if (t.status != SolveStatus::kSteady) {
    char buf[80];
    std::snprintf(buf, sizeof buf, "; with A lowered at eps %.3g: ", waypoint);
    t.message = s.message + buf + t.message;
  }
  return t;
}

CapsuleSolution CapsuleSolver::Impl::ViaStifferBending(const CapsuleParameters& p) {
  // B lowered at p.eps by a factor of 2 a step; a failed step is tried again with the square
  // root of its factor, from the last steady shape and what its solve learnt (a failed step's
  // Broyden updates would lead the retry astray), until the factor is within 0.5% of 1: the steps
  // of bench/bending_path. Fifths of the way with four halvings (Path) ran out of halvings at
  // B = 1.12e-5 on ES A = 3, alpha 2%, a/R 0.9, eps 0.4 at N = 160, where these steps reach 1e-5.
  CapsuleParameters q = p;
  q.bending = options.routes.bending;
  CapsuleSolution s = Continue(MakeProblem(q), ColdStart(p.size), 0.0);
  CapsuleWarmState good = state;
  for (double factor = 0.5; s.status == SolveStatus::kSteady && q.bending > p.bending;) {
    CapsuleParameters next = q;
    next.bending = std::max(p.bending, q.bending * factor);
    SetMap(s.map);  // a failed step may have moved the nodes
    CapsuleSolution trial = Continue(MakeProblem(next), Pack(s.nodes, s.U, 0.0), p.eps);
    if (trial.status == SolveStatus::kSteady) {
      s = std::move(trial);
      q = next;
      good = state;
    } else {
      Adopt(&good);
      factor = std::sqrt(factor);
      if (factor > 0.995 || IsStop(trial.failure)) return Intermediate(std::move(trial));
    }
  }
  return Intermediate(std::move(s));
}

CapsuleSolution CapsuleSolver::Impl::Path(const CapsuleParameters& from, CapsuleSolution s,
                                          const CapsuleParameters& to) {
  // At s's eps, the pre-inflation and the law parameter moved from `from`'s to `to`'s in steps
  // of a fifth of the way, each halved (at most four times) when it fails; then eps to to.eps.
  const auto blend = [&](double t) {
    CapsuleParameters q = to;
    q.eps = from.eps;
    q.alpha = t == 1.0 ? to.alpha : from.alpha + t * (to.alpha - from.alpha);
    q.law = BlendLaws(from.law, to.law, t);
    return q;
  };
  double t = 0.0, step = 0.2;
  for (int halvings = 0; s.status == SolveStatus::kSteady && t < 1.0;) {
    const double next = std::min(1.0, t + step);
    const CapsuleParameters q = blend(next);
    SetMap(s.map);  // a failed step may have moved the nodes
    CapsuleSolution trial = Continue(MakeProblem(q), Pack(s.nodes, s.U, 0.0), q.eps);
    if (trial.status == SolveStatus::kSteady) {
      s = std::move(trial);
      t = next;
    } else if (++halvings > 4 || IsStop(trial.failure)) {
      return trial;
    } else {
      step *= 0.5;
    }
  }
  if (s.status != SolveStatus::kSteady || from.eps == to.eps) return s;
  SetMap(s.map);
  return Continue(MakeProblem(to), Pack(s.nodes, s.U, 0.0), from.eps);
}

}  // namespace capfit
