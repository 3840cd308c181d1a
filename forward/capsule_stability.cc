#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

#include "forward/capsule_impl.h"

namespace capfit {

bool CapsuleSolver::Impl::Resolved(const Eigen::VectorXd& Z, const Evaluation& ev,
                                   Failure* why) const {
  double tail_g, tail_t;
  Tails(Z, ev, &tail_g, &tail_t);
  if (tail_g <= options.acceptance.max_geometry_tail &&
      tail_t <= options.acceptance.max_tension_tail)
    return true;
  char buf[320];
  const MaterialMap& map = sp.map();
  std::snprintf(buf, sizeof buf,
                "under-resolved with N = %d (spectral tail: geometry %.1e, tension %.1e; nodes "
                "%.1f times denser at theta = %.2f); use a finer preset",
                n(), tail_g, tail_t, 1.0 / map.MaterialAngleRate(map.center),
                map.MaterialAngle(map.center));
  why->Set(SolveFailure::kUnderResolved, buf);
  return false;
}

bool CapsuleSolver::Impl::GrowthRate(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                                     const Evaluation& ev, double* rate) {
  Eigen::MatrixXd J, E;
  if (!FrozenJacobian(pr, Z, eps, ev, &J)) return false;
  const Eigen::Matrix2Xd X = NodesOf(Z);
  const Eigen::VectorXd load_over_eps = ev.load / eps;
  if (state.checked.Near(X, load_over_eps, state.container_lo, state.container_hi)) {
    E = state.checked.E;
  } else {
    const double lo = state.container_lo, hi = state.container_hi;
    if (!GeometricTerm(pr, Z, eps, ev, J, &E)) return false;
    // Not kept when a perturbed shape lengthened the tube: E then mixes two tubes.
    if (state.container_lo == lo && state.container_hi == hi)
      state.checked = {E, X, load_over_eps, lo, hi};
  }
  state.geometric = E;
  geometric_iteration = iterations;
  return RateOf(J + E, rate);
}

bool CapsuleSolver::Impl::RateOf(const Eigen::MatrixXd& Jt, double* rate) const {
  const auto timer = Time(SolveComponent::kStability);
  const int d = shape_unknowns();
  const Eigen::MatrixXd Jxx = Jt.topLeftCorner(d, d), Jxa = Jt.topRightCorner(d, 2);
  const Eigen::MatrixXd C = Jt.bottomLeftCorner(2, d);
  const Eigen::MatrixXd P =
      Eigen::MatrixXd::Identity(d, d) - Jxa * (C * Jxa).partialPivLu().solve(C);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullV);
  const Eigen::MatrixXd Q = svd.matrixV().rightCols(d - 2);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(Q.transpose() * P * Jxx * Q, false);
  if (es.info() != Eigen::Success) return false;
  *rate = es.eigenvalues().real().maxCoeff();
  return std::isfinite(*rate);
}

}  // namespace capfit
