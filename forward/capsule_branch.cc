// Pseudo-arclength continuation of the steady branch (Keller 1977, in Rabinowitz (ed.),
// Applications of Bifurcation Theory, 359-384; Allgower & Georg 1990, Numerical Continuation
// Methods, ch. 2 and 9): where continuation in eps stalls, the branch (Z(s), eps(s)) is followed
// in its arclength s, so that it may pass a point where dZ/deps is unbounded. The tangent
// t = (t_Z, t_eps) at a converged point solves
//   [ J   F_eps ] t = [0]      J = dF/dZ (the frozen-operator Jacobian with its measured and
//   [ t0^T W    ]     [1]      Broyden-corrected shape sensitivity), F_eps = dF/deps,
// t0 the previous tangent and W = diag(1, w^2) the arclength metric; a fold (turning point) is
// where t_eps changes sign, located by solving t_eps(s) = 0 along the branch (regula falsi on the
// converged points), which is the extended system of Moore & Spence (1980) solved through its
// arclength parametrisation. Only F's velocity rows depend on eps: F = P (u_P + G load/eps - U e_x
// - kappa n), so F_eps = -P G load / eps^2, exact from the evaluation.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "forward/capsule_impl.h"

namespace capfit {
namespace {

// dF/deps at an evaluation (only the projected velocity rows depend on eps).
Eigen::VectorXd EpsDerivative(const Eigen::MatrixXd& project, const Evaluation& ev, double eps) {
  Eigen::VectorXd Fe = Eigen::VectorXd::Zero(ev.F.size());
  Fe.head(project.rows()) = -(project * (ev.G * ev.load)) / (eps * eps);
  return Fe;
}

// The bordered matrix [A Fe; tz^T w2 te].
Eigen::MatrixXd Bordered(const Eigen::MatrixXd& A, const Eigen::VectorXd& Fe,
                         const Eigen::VectorXd& tz, double te, double w2) {
  const int m = static_cast<int>(A.rows());
  Eigen::MatrixXd B(m + 1, m + 1);
  B.topLeftCorner(m, m) = A;
  B.topRightCorner(m, 1) = Fe;
  B.bottomLeftCorner(1, m) = tz.transpose();
  B(m, m) = w2 * te;
  return B;
}

}  // namespace

bool CapsuleSolver::Impl::BranchTangent(const Problem& pr, const BranchPoint& at,
                                        const Eigen::MatrixXd& correction, double w2,
                                        const Eigen::VectorXd& tz0, double te0, Eigen::VectorXd* tz,
                                        double* te) const {
  Eigen::MatrixXd J;
  if (!FrozenJacobian(pr, at.Z, at.eps, at.ev, &J)) return false;
  const Eigen::MatrixXd B =
      Bordered(J + correction, EpsDerivative(project, at.ev, at.eps), tz0, te0, w2);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(B.rows());
  rhs[B.rows() - 1] = 1.0;
  Eigen::VectorXd t;
  {
    const auto timer = Time(SolveComponent::kLinearSolve);
    t = B.partialPivLu().solve(rhs);
  }
  if (!t.allFinite()) return false;
  const double norm =
      std::sqrt(t.head(t.size() - 1).squaredNorm() + w2 * t[t.size() - 1] * t[t.size() - 1]);
  *tz = t.head(t.size() - 1) / norm;
  *te = t[t.size() - 1] / norm;
  return true;
}

bool CapsuleSolver::Impl::ArclengthCorrect(const Problem& pr, double tolerance,
                                           const Eigen::VectorXd& tz, double te, double w2,
                                           Eigen::MatrixXd* correction, BranchPoint* y,
                                           Failure* why) {
  const int q = shape_unknowns();
  const Eigen::VectorXd Zp = y->Z;
  const double ep = y->eps;
  if (!Evaluate(pr, y->Z, y->eps, &y->ev)) {
    *why = y->ev.error;
    return false;
  }
  std::vector<double> history;
  for (int it = 0; it < 20; ++it) {
    if (Converged(y->ev, tolerance)) return true;
    if (OutOfTime()) {
      *why = StopReason();
      return false;
    }
    history.push_back(y->ev.velocity_residual);
    if (it >= 6 && y->ev.velocity_residual > history[it - 6] / 3.0) break;
    Eigen::MatrixXd J;
    if (!FrozenJacobian(pr, y->Z, y->eps, y->ev, &J)) {
      why->Set(SolveFailure::kSingular, "degenerate shape in the Jacobian");
      return false;
    }
    const Eigen::VectorXd Fe = EpsDerivative(project, y->ev, y->eps);
    Eigen::VectorXd rhs(q + 3);
    rhs.head(q + 2) = -y->ev.F;
    rhs[q + 2] = -(tz.dot(y->Z - Zp) + w2 * te * (y->eps - ep));
    ++iterations;
    Eigen::VectorXd step;
    Eigen::PartialPivLU<Eigen::MatrixXd> quasi;
    {
      const auto timer = Time(SolveComponent::kLinearSolve);
      quasi.compute(Bordered(J + *correction, Fe, tz, te, w2));
      step = quasi.solve(rhs);
    }
    // With the full Jacobian, matrix-free, where Newton takes such steps too: near a fold the
    // quasi-Newton matrix is least accurate, and its corrector stagnates (NH, alpha 3%, a/R 0.83
    // at N = 160 near eps 0.1497, handed over from N = 112).
    if (n() >= options.newton.krylov_from_intervals) {
      const KrylovBorder border{Fe, tz, w2 * te};
      KrylovStep(pr, y->eps, y->Z, y->ev, quasi, std::numeric_limits<double>::infinity(), &border,
                 rhs, &step, NewtonKrylovLimits());
    }
    if (!step.allFinite()) {
      why->Set(SolveFailure::kSingular, "singular bordered Newton system");
      return false;
    }
    const double max_move = step.head(q).cwiseAbs().sum(), limit = 0.1 * pr.p.size;
    if (max_move > limit) step *= limit / max_move;
    if (y->eps + step[q + 2] <= 0.0) break;
    // A step that raises the residual fourfold is halved, at most three times: near a fold the
    // quasi-Newton matrix is least accurate (NH, alpha 3%, a/R 0.83, N = 160 at eps 0.1497).
    Evaluation trial;
    bool accepted = false;
    for (int halving = 0; halving < 4 && !accepted; ++halving) {
      if (halving > 0) step *= 0.5;
      if (!Evaluate(pr, y->Z + step.head(q + 2), y->eps + step[q + 2], &trial)) {
        *why = trial.error;
        return false;
      }
      accepted = trial.F.head(q).norm() <= 4.0 * y->ev.F.head(q).norm();
    }
    if (!accepted) break;
    const Eigen::VectorXd dZ = step.head(q + 2);
    // Broyden on the shape part: the secant condition with the eps change's share taken out.
    const Eigen::VectorXd r = trial.F - y->ev.F - Fe * step[q + 2];
    y->Z += dZ;
    y->eps += step[q + 2];
    y->ev = std::move(trial);
    Eigen::MatrixXd Jn;
    if (!FrozenJacobian(pr, y->Z, y->eps, y->ev, &Jn)) {
      why->Set(SolveFailure::kSingular, "degenerate shape in the Jacobian");
      return false;
    }
    *correction += ((r - (Jn + *correction) * dZ) * dZ.transpose()) / dZ.squaredNorm();
  }
  if (Converged(y->ev, tolerance)) return true;
  why->Set(SolveFailure::kStalled, "the arclength corrector stagnated");
  return false;
}

CapsuleSolver::Impl::BranchEnd CapsuleSolver::Impl::FollowBranch(
    const Problem& pr, double tolerance, const Eigen::VectorXd& Z0, double eps0, BranchPoint* last,
    int* remaps, double* fold_eps, double* start_rate, Failure* why) {
  const double target = pr.p.eps;
  const double direction = target > last->eps ? 1.0 : -1.0;
  *fold_eps = std::numeric_limits<double>::quiet_NaN();
  *start_rate = std::numeric_limits<double>::quiet_NaN();
  // The metric weighs eps so that the last natural step counts equally in Z and in eps.
  const double dZ0 = (last->Z - Z0).norm(), de0 = std::abs(last->eps - eps0);
  if (!(dZ0 > 0.0 && de0 > 0.0)) {
    why->Set(SolveFailure::kStalled, "no two distinct branch points to follow");
    return BranchEnd::kFailed;
  }
  const double w2 = (dZ0 / de0) * (dZ0 / de0);
  const double h0 = std::sqrt(dZ0 * dZ0 + w2 * de0 * de0);
  // The full Jacobian (J alone is singular at a fold): the measured shape sensitivity.
  Eigen::MatrixXd correction, J;
  const auto measure = [&] {
    if (!FrozenJacobian(pr, last->Z, last->eps, last->ev, &J) ||
        !GeometricTerm(pr, last->Z, last->eps, last->ev, J, &correction)) {
      why->Set(SolveFailure::kSingular, "degenerate shape in the Jacobian");
      return false;
    }
    state.geometric = correction;
    geometric_iteration = iterations;
    return true;
  };
  if (!measure()) return BranchEnd::kFailed;
  // Where the continuation in eps stalled, the growth rate is the evidence of what ends it: an
  // eigenvalue near zero is a singular Jacobian there, a fold or a loss of stability.
  if (!RateOf(J + correction, start_rate)) *start_rate = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd tz = (last->Z - Z0) / h0;
  double te = (last->eps - eps0) / h0;
  if (!BranchTangent(pr, *last, correction, w2, tz, te, &tz, &te)) {
    why->Set(SolveFailure::kSingular, "the branch tangent could not be formed");
    return BranchEnd::kFailed;
  }
  double h = h0;
  // A step of the corrector from `from` along its tangent (tz, te) by h; false on failure.
  const auto advance = [&](const BranchPoint& from, const Eigen::VectorXd& ftz, double fte,
                           double step, BranchPoint* to) {
    to->Z = from.Z + step * ftz;
    to->eps = from.eps + step * fte;
    if (!(to->eps > 0.0)) {
      why->Set(SolveFailure::kStalled, "the branch followed reaches eps = 0");
      return false;
    }
    return ArclengthCorrect(pr, tolerance, ftz, fte, w2, &correction, to, why);
  };
  // Past a fold the branch recedes from the target; it is followed until it turns again (an
  // S-shaped branch: the steady shape lies beyond its second fold) or runs away, lengthening or
  // stretching beyond the bounds: only then is the fold a verdict.
  const auto receding = [&] { return std::isfinite(*fold_eps) && direction * te < 0.0; };
  // A branch that turns more than once (an S, or a zigzag of a few points where the tangent's eps
  // component is noisy: MR Psi 0, alpha 3%, a/R 0.83, N = 160, near eps 0.327) holds steady
  // shapes up to its farthest turn towards the target: that is the fold a verdict may cite.
  const auto record_fold = [&](double eps) {
    if (!(direction * eps <= direction * *fold_eps)) *fold_eps = eps;
  };
  const auto unfollowed = [&](Failure f) {
    if (std::isfinite(*fold_eps)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "the branch folds at eps = %.6g, but ", *fold_eps);
      f.what = buf + f.what + " before it runs away or turns again";
    }
    *why = std::move(f);
    return BranchEnd::kFailed;
  };
  // The sensitivity measured afresh at *last after a corrector from it failed (empty before).
  Eigen::MatrixXd remeasured;
  for (int k = 0; k < kMaxBranchSteps; ++k) {
    BranchPoint next;
    const int before = iterations;
    if (!advance(*last, tz, te, h, &next)) {
      if (IsStop(why->reason)) return BranchEnd::kFailed;
      if (why->reason == SolveFailure::kOutOfBounds && receding()) return BranchEnd::kFold;
      // The Broyden updates of a failed corrector are dropped. At its first failure from a point
      // the sensitivity is measured afresh there: the corrected one drifts along the branch.
      const Failure failed = *why;
      if (remeasured.size() > 0) {
        correction = remeasured;
      } else {
        if (!measure()) return unfollowed(*why);
        remeasured = correction;
      }
      *why = failed;
      h *= 0.5;
      if (h < h0 / 64.0) return unfollowed(*why);
      continue;
    }
    if (TailScore(next.Z, next.ev) > 1.0) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "the branch passes the resolution limit at eps = %.5g",
                    next.eps);
      return unfollowed({SolveFailure::kUnderResolved, buf});
    }
    Eigen::VectorXd ntz;
    double nte;
    if (!BranchTangent(pr, next, correction, w2, tz, te, &ntz, &nte))
      return unfollowed({SolveFailure::kSingular, "the branch tangent could not be formed"});
    if (direction * (next.eps - target) >= 0.0) {
      // Past the target: the steady shape there, from the chord between the two points.
      Eigen::VectorXd Z =
          last->Z + (next.Z - last->Z) * ((target - last->eps) / (next.eps - last->eps));
      Evaluation ev;
      if (!Newton(pr, target, options.newton.velocity_tolerance, 100.0, &Z, &ev, why,
                  NewtonMode::kFull))
        return unfollowed(*why);
      *last = {std::move(Z), target, std::move(ev)};
      return BranchEnd::kTarget;
    }
    if (direction * nte < 0.0 && direction * te > 0.0) {
      // t_eps changed sign between *last and next: regula falsi (Illinois) on t_eps(s).
      Eigen::VectorXd atz = tz;
      double ate = te, bte = nte, sa = 0.0, sb = h,
             fold = std::max(direction * last->eps, direction * next.eps);
      for (int r = 0; r < 6 && sb - sa > h / 64.0; ++r) {
        const double s = sa + (sb - sa) * ate / (ate - bte);
        BranchPoint c;
        Eigen::VectorXd ctz;
        double cte;
        Failure ignored;
        std::swap(ignored, *why);
        const bool ok = advance(*last, tz, te, s, &c) &&
                        BranchTangent(pr, c, correction, w2, atz, ate, &ctz, &cte);
        std::swap(ignored, *why);
        if (!ok) break;
        fold = std::max(fold, direction * c.eps);
        if (cte * ate > 0.0) {
          sa = s, ate = cte, atz = ctz;
          bte *= 0.5;
        } else {
          sb = s, bte = cte;
          ate *= 0.5;
        }
      }
      record_fold(direction * fold);
    }
    const double previous_eps = last->eps;
    *last = std::move(next);
    remeasured.resize(0, 0);
    tz = ntz;
    te = nte;
    const int used = iterations - before;
    h *= used <= 3 ? 1.5 : used >= 8 ? 0.7 : 1.0;
    // A parachute's rim sharpening on the way: the nodes clustered there (AdaptNodes) and the
    // tangent carried over to them; the sensitivity belongs to the old nodes and is re-measured.
    const MaterialMap map = sp.map();
    Eigen::VectorXd ahead = last->Z + tz;
    AdaptNodes(pr, last->eps, tolerance, &last->Z, &last->ev, &ahead, remaps);
    if (!(sp.map().strength == map.strength && sp.map().center == map.center)) {
      if (!measure()) return unfollowed(*why);
      const double te_old = te;
      if (!BranchTangent(pr, *last, correction, w2, ahead - last->Z, te, &tz, &te))
        return unfollowed({SolveFailure::kSingular, "the branch tangent could not be formed"});
      // The tangent on the new nodes, with the fresh sensitivity, may show the turn that the one
      // on the old nodes did not: the fold lies within the last step (NH, alpha 3%, a/R 0.83,
      // N = 160: the turn at eps 0.149727 showed only here). No regula falsi across the remap.
      if (direction * te < 0.0 && direction * te_old > 0.0)
        record_fold(direction * std::max(direction * last->eps, direction * previous_eps));
    }
  }
  return unfollowed({SolveFailure::kStalled, "the arclength continuation's step limit reached"});
}

}  // namespace capfit
