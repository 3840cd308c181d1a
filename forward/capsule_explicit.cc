#include <algorithm>
#include <cmath>

#include "forward/capsule_impl.h"

namespace capfit {

CapsuleSolution CapsuleSolver::Impl::Explicit(const Problem& pr, Eigen::VectorXd Z) {
  CapsuleSolution out;
  const int n = this->n(), q = shape_unknowns();
  const double eps = pr.p.eps;
  // Node velocity in the frame of the poles' mean axial velocity, stacked; false on failure.
  auto rate = [&](const Eigen::VectorXd& Zs, Evaluation* ev, Eigen::VectorXd* v, double* U) {
    if (!Evaluate(pr, Zs, eps, ev)) return false;
    *U = 0.5 * (ev->velocity[0] + ev->velocity[2 * n]);
    *v = ev->velocity;
    for (int j = 0; j <= n; ++j) (*v)[2 * j] -= *U;
    return true;
  };
  double h_min = 1e300;
  {
    const Eigen::Matrix2Xd X = NodesOf(Z);
    for (int j = 0; j < n; ++j) h_min = std::min(h_min, (X.col(j + 1) - X.col(j)).norm());
  }
  const double dt = options.time_integration.step_factor * eps * h_min;
  const int window = std::max(1, static_cast<int>(std::ceil(options.time_integration.window / dt)));
  Evaluation ev, ev2;
  Eigen::VectorXd v1, v2;
  double U = 0.0, U2 = 0.0, t1_prev = 0.0, dp_prev = 0.0;
  auto pressure_drop = [&](const Evaluation& e) {
    return ContainerPressureDrop(state.container->container(), e.response * (-e.load / eps));
  };
  for (int step = 0; step < options.time_integration.max_time_steps; ++step) {
    if (OutOfTime()) {
      const Failure f = StopReason();
      Fail(&out, f, f.what + " before the steady criteria held");
      return out;
    }
    if (!rate(Z, &ev, &v1, &U)) {
      Fail(&out, ev.error, "explicit step failed: " + ev.error.what);
      return out;
    }
    if (step % window == 0) {
      const double t1 = ev.membrane.T1.maxCoeff(), dp = pressure_drop(ev);
      const double time = window * dt;
      if (step > 0 && std::abs(t1 - t1_prev) / time < 1e-2 &&
          std::abs(dp - dp_prev) / time < 1e-2 / eps) {
        iterations = step;
        Z[q] = U;
        Failure why_not;
        if (!Resolved(Z, ev, &why_not)) {
          Fail(&out, why_not, "steady criteria met but " + why_not.what);
          return out;
        }
        out.status = SolveStatus::kSteady;
        out.failure = SolveFailure::kNone;
        out.message = "paper's steady criteria met";
        Describe(pr, Z, eps, ev, &out);
        return out;
      }
      t1_prev = t1;
      dp_prev = dp;
    }
    // Heun: predictor with the rate at X, corrector with the average of both rates; then the
    // shape is projected on the resolved modes (the same 2/3 rule as the Newton unknowns).
    const Eigen::Matrix2Xd X = NodesOf(Z);
    const Eigen::Map<const Eigen::Matrix2Xd> V1(v1.data(), 2, n + 1);
    const Eigen::VectorXd Zp = Pack(X + dt * V1, U, 0.0);
    if (!rate(Zp, &ev2, &v2, &U2)) {
      Fail(&out, ev2.error, "explicit step failed: " + ev2.error.what);
      return out;
    }
    const Eigen::Map<const Eigen::Matrix2Xd> V2(v2.data(), 2, n + 1);
    Z = Pack(X + 0.5 * dt * (V1 + V2), 0.5 * (U + U2), 0.0);
    iterations = step + 1;
  }
  Fail(&out, {SolveFailure::kStalled, ""},
       "time-step limit reached before the steady criteria held");
  return out;
}

}  // namespace capfit
