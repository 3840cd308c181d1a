#include <algorithm>
#include <cmath>

#include "forward/capsule_impl.h"

namespace capfit {

// Largest |c_k| over the top third of the modes, relative to the largest |c_k|.
double capsule_internal::SpectralTail(const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size()) - 1;
  const int first = (2 * n) / 3;
  return c.tail(n + 1 - first).cwiseAbs().maxCoeff() / c.cwiseAbs().maxCoeff();
}

CapsuleSolver::Impl::Impl(const CapsuleSolverOptions& o)
    : options(o),
      sp(o.resolution.membrane_intervals),
      modes(std::max(4, (2 * o.resolution.membrane_intervals) / 3)) {
  // Shape unknowns: the Chebyshev coefficients a_0..a_M of x and b_1..b_(M-1) of r, M = 2N/3
  // (the 2/3 rule): the membrane mechanics and the integrals run on the N + 1 nodes, and the
  // residual is projected on the same M modes. Without this the collocation admits odd-even
  // (sawtooth) equilibria that the load hardly resists.
  const int n = o.resolution.membrane_intervals, M = modes, q = 2 * M;
  basis = Eigen::MatrixXd::Zero(2 * (n + 1), q);
  project = Eigen::MatrixXd::Zero(q, 2 * (n + 1));
  for (int j = 0; j <= n; ++j) {
    for (int k = 0; k <= M; ++k) basis(2 * j, k) = std::cos(k * sp.theta()[j]);
    for (int k = 1; k < M; ++k)
      basis(2 * j + 1, M + k) = (j == 0 || j == n) ? 0.0 : std::sin(k * sp.theta()[j]);
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(n + 1);
    unit[j] = 1.0;
    const Eigen::VectorXd ce = sp.Coefficients(unit, Parity::kEven);
    const Eigen::VectorXd co = sp.Coefficients(unit, Parity::kOdd);
    for (int k = 0; k <= M; ++k) project(k, 2 * j) = ce[k];
    for (int k = 1; k < M; ++k) project(M + k, 2 * j + 1) = co[k];
  }
}

Eigen::VectorXd CapsuleSolver::Impl::Reexpress(const Eigen::VectorXd& Z,
                                               const MaterialMap& map) const {
  const int n = this->n(), q = shape_unknowns();
  const Eigen::VectorXd a = Z.head(modes + 1);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(modes);
  b.tail(modes - 1) = Z.segment(modes + 1, modes - 1);
  Eigen::Matrix2Xd X(2, n + 1);
  for (int j = 0; j <= n; ++j) {
    const double phi = sp.map().SpectralAngle(map.MaterialAngle(M_PI * j / n));
    X(0, j) = MeridianSpectral::Evaluate(a, Parity::kEven, phi, 0);
    X(1, j) = (j == 0 || j == n) ? 0.0 : MeridianSpectral::Evaluate(b, Parity::kOdd, phi, 0);
  }
  return Pack(X, Z[q], Z[q + 1]);
}

void CapsuleSolver::Impl::Tails(const Eigen::VectorXd& Z, const Evaluation& ev, double* geometry,
                                double* tension) const {
  *geometry =
      std::max(SpectralTail(Z.head(modes + 1)), SpectralTail(Z.segment(modes + 1, modes - 1)));
  *tension = SpectralTail(sp.Coefficients(ev.membrane.T1, Parity::kEven));
}

double CapsuleSolver::Impl::TailScore(const Eigen::VectorXd& Z, const Evaluation& ev) const {
  double geometry, tension;
  Tails(Z, ev, &geometry, &tension);
  return std::max(geometry / options.acceptance.max_geometry_tail,
                  tension / options.acceptance.max_tension_tail);
}

ShapeEvidence CapsuleSolver::Impl::EvidenceOf(const Eigen::VectorXd& Z, double eps,
                                              const Evaluation& ev) const {
  return {eps, TailScore(Z, ev), ev.membrane.T1.minCoeff(), ev.membrane.T2.minCoeff(),
          ev.membrane.C1.maxCoeff(), n()};
}

bool CapsuleSolver::Impl::DenserMap(const Evaluation& ev, double score, MaterialMap* map) const {
  static constexpr double kMaxStrength = 0.95;
  if (!options.resolution.adapt_nodes) return false;
  if (score <= options.resolution.adapt_tail_fraction || score <= 1.5 * state.rejected_score)
    return false;
  const MaterialMap& now = sp.map();
  const Eigen::VectorXd& theta = sp.material_angle();
  int rim = n();
  for (int j = 0; j <= n(); ++j)
    if (theta[j] > M_PI / 2 && ev.membrane.C1[j] > ev.membrane.C1[rim]) rim = j;
  // The map's own modes decay as q^k = (1 - width)^k: keep them below 1e-5 at the last shape
  // mode, or the map itself is under-resolved.
  const double width = std::max(0.3, 1.0 - std::pow(1e-5, 1.0 / modes));
  if (now.strength < kMaxStrength) {
    *map = MaterialMap::ClusteredAt(
        theta[rim], std::min(kMaxStrength, 1.0 - 0.5 * (1.0 - now.strength)), width);
    return true;
  }
  // At the densest map, the rim may have moved away from its nodes (a map handed to more
  // intervals from fewer, a branch followed past a fold): it is centred on the rim again where
  // the nodes there are less than half as dense as at the centre.
  if (now.MaterialAngleRate(M_PI * rim / n()) <= 2.0 * now.MaterialAngleRate(now.center))
    return false;
  *map = MaterialMap::ClusteredAt(theta[rim], now.strength, width);
  return true;
}

void CapsuleSolver::Impl::AdaptNodes(const Problem& pr, double eps, double tolerance,
                                     Eigen::VectorXd* Z, Evaluation* ev, Eigen::VectorXd* previous,
                                     int* remaps) {
  MaterialMap map;
  double score = TailScore(*Z, *ev);
  while (*remaps < options.resolution.max_remaps && DenserMap(*ev, score, &map)) {
    ++*remaps;
    const MaterialMap old = sp.map();
    Eigen::VectorXd Zr = Reexpress(*Z, map);
    const Eigen::VectorXd Pr = previous->size() ? Reexpress(*previous, map) : Eigen::VectorXd();
    SetMap(map);
    Evaluation trial;
    Failure why;
    const bool converged = Newton(pr, eps, tolerance, 100.0, &Zr, &trial, &why, NewtonMode::kFull);
    const double new_score = converged ? TailScore(Zr, trial) : score;
    if (!converged || new_score > 0.9 * score) {
      SetMap(old);
      state.rejected_score = score;
      return;
    }
    *Z = Zr;
    *ev = std::move(trial);
    *previous = Pr;
    score = new_score;
  }
}

}  // namespace capfit
