#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "forward/capsule_impl.h"

namespace capfit {

bool CapsuleSolver::Impl::Newton(const Problem& pr, double eps, double tolerance, double dtau,
                                 Eigen::VectorXd* Z, Evaluation* ev, Failure* why,
                                 NewtonMode mode) {
  const int q = shape_unknowns(), m = q + 2;
  const int max_iterations =
      mode == NewtonMode::kProbe ? options.newton.direct_iterations : options.newton.max_iterations;
  if (!Evaluate(pr, *Z, eps, ev)) {
    *why = ev->error;
    return false;
  }
  Eigen::MatrixXd correction = state.geometric.rows() == m ? state.geometric : Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd J;
  if (!FrozenJacobian(pr, *Z, eps, *ev, &J)) {
    why->Set(SolveFailure::kSingular, "degenerate shape in the Jacobian");
    return false;
  }
  auto velocity_norm = [q](const Evaluation& e) { return e.F.head(q).norm(); };
  std::vector<double> history;
  bool krylov = false;
  for (int it = 0; it < max_iterations; ++it) {
    if (Converged(*ev, tolerance)) {
      // The Broyden-corrected shape sensitivity is the best guess for the next solve nearby
      // (a continuation step, or a fit's next evaluation).
      state.geometric = correction;
      return true;
    }
    if (mode == NewtonMode::kProbe && it > 0 && ev->velocity_residual >= history.back()) {
      why->Set(SolveFailure::kStalled, "probe: the residual stopped falling");
      return false;
    }
    history.push_back(ev->velocity_residual);
    // Slow convergence: the frozen operator misses too much. From then on the steps take the
    // full Jacobian matrix-free (KrylovStep) from newton.krylov_from_intervals on, or the
    // measured shape sensitivity below, refreshed at most every kRefreshInterval iterations of the
    // whole solve (4N/3 operator evaluations); Broyden updates track it in between.
    const bool slow =
        mode == NewtonMode::kFull && it >= 2 && ev->velocity_residual > 0.3 * history[it - 2];
    if (slow && n() >= options.newton.krylov_from_intervals) krylov = true;
    if (slow && !krylov && iterations - geometric_iteration >= kRefreshInterval) {
      if (!GeometricTerm(pr, *Z, eps, *ev, J, &state.geometric)) {
        why->Set(SolveFailure::kSingular, "degenerate shape in the Jacobian");
        return false;
      }
      correction = state.geometric;
      geometric_iteration = iterations;
    }
    if (it >= 12 && ev->velocity_residual > history[it - 12] / 3.0) {
      why->Set(SolveFailure::kStalled, "iteration stagnated");
      return false;
    }
    if (OutOfTime()) {
      *why = StopReason();
      return false;
    }
    ++iterations;
    Eigen::MatrixXd A = J + correction;
    A.topLeftCorner(q, q).diagonal().array() -= 1.0 / dtau;
    Eigen::VectorXd step;
    Eigen::PartialPivLU<Eigen::MatrixXd> quasi;
    {
      const auto timer = Time(SolveComponent::kLinearSolve);
      quasi.compute(A);
      step = quasi.solve(-ev->F);
    }
    if (krylov)
      KrylovStep(pr, eps, *Z, *ev, quasi, dtau, nullptr, -ev->F, &step, NewtonKrylovLimits());
    if (!step.allFinite()) {
      why->Set(SolveFailure::kSingular, "singular Newton system");
      return false;
    }
    // Largest node displacement is at most the sum of the coefficient changes.
    const double max_move = step.head(q).cwiseAbs().sum();
    const double limit = 0.1 * pr.p.size;
    if (max_move > limit) step *= limit / max_move;
    Evaluation trial;
    if (!Evaluate(pr, *Z + step, eps, &trial) || velocity_norm(trial) > 4.0 * velocity_norm(*ev)) {
      if (mode == NewtonMode::kProbe) {
        why->Set(trial.ok ? SolveFailure::kStalled : trial.error.reason,
                 "probe: step rejected" + (trial.ok ? std::string() : ": " + trial.error.what));
        return false;
      }
      dtau *= 0.25;  // too bold: back off towards the physical relaxation
      if (dtau < 1e-8) {
        if (trial.ok)
          why->Set(SolveFailure::kStalled, "pseudo-time step collapsed");
        else
          *why = trial.error;
        return false;
      }
      continue;
    }
    dtau *= std::clamp(velocity_norm(*ev) / velocity_norm(trial), 0.25, 10.0);
    const Eigen::VectorXd y = trial.F - ev->F;
    *Z += step;
    *ev = std::move(trial);
    if (!FrozenJacobian(pr, *Z, eps, *ev, &J)) {
      why->Set(SolveFailure::kSingular, "degenerate shape in the Jacobian");
      return false;
    }
    // Broyden: make J + correction satisfy the secant condition on the step just taken.
    correction += ((y - (J + correction) * step) * step.transpose()) / step.squaredNorm();
  }
  if (Converged(*ev, tolerance)) return true;
  why->Set(SolveFailure::kStalled, "iteration limit reached");
  return false;
}

}  // namespace capfit
