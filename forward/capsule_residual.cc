#include <algorithm>
#include <cmath>
#include <vector>

#include "forward/capsule_impl.h"
#include "forward/layer_assembly.h"

namespace capfit {

Problem capsule_internal::MakeProblem(const CapsuleParameters& p) {
  Problem pr;
  pr.p = p;
  pr.model = {p.law, p.size / (1.0 + p.alpha), p.bending};
  pr.V0 = 4.0 / 3.0 * M_PI * p.size * p.size * p.size;
  pr.prestress_pressure = 2.0 * IsotropicTension(p.law, p.alpha) / p.size;
  return pr;
}

void CapsuleSolver::Impl::Extent(const MembraneBoundary& m, double* lo, double* hi) {
  *lo = 1e300;
  *hi = -1e300;
  const int samples = 8 * m.intervals();
  for (int k = 0; k <= samples; ++k) {
    const double x = m.At(M_PI * k / samples).x.x();
    *lo = std::min(*lo, x);
    *hi = std::max(*hi, x);
  }
}

void CapsuleSolver::Impl::EnsureContainer(double lo, double hi) {
  if (state.container && lo >= state.container_lo && hi <= state.container_hi) return;
  const auto timer = Time(SolveComponent::kContainer);
  state.container_lo = lo - 0.5;
  state.container_hi = hi + 0.5;
  state.container = std::make_shared<const ContainerSolver>(
      MakeTubeContainer(state.container_lo, state.container_hi, options.tube), options.quadrature);
}

bool CapsuleSolver::Impl::Load(const Problem& pr, const Eigen::Matrix2Xd& X, MembraneState* s,
                               Eigen::VectorXd* load, Failure* error) const {
  const auto timer = Time(SolveComponent::kMembrane);
  std::string what;
  MembraneFailure kind;
  if (!ComputeMembraneState(X, pr.model, sp, s, &what, &kind)) {
    if (error)
      error->Set(kind == MembraneFailure::kNonFinite ? SolveFailure::kNonFinite
                                                    : SolveFailure::kSingular,
                 what);
    return false;
  }
  load->resize(2 * (n() + 1));
  for (int j = 0; j <= n(); ++j)
    load->segment<2>(2 * j) = s->load.col(j) + pr.prestress_pressure * s->normal.col(j);
  return true;
}

bool CapsuleSolver::Impl::Evaluate(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                                   Evaluation* ev) {
  const int n = this->n(), q = shape_unknowns();
  const Eigen::Matrix2Xd X = NodesOf(Z);
  ev->ok = false;
  if (!Load(pr, X, &ev->membrane, &ev->load, &ev->error)) return false;
  if (ev->membrane.lambda1.maxCoeff() > options.acceptance.max_lambda1) {
    ev->error.Set(SolveFailure::kOutOfBounds, "meridian stretch beyond max_lambda1");
    return false;
  }
  const MembraneBoundary m(X, sp);
  Extent(m, &ev->x_min, &ev->x_max);
  const double length = ev->x_max - ev->x_min;
  if (!(length <= options.acceptance.max_length)) {  // NaN too: the tube needs a length
    if (std::isfinite(length))
      ev->error.Set(SolveFailure::kOutOfBounds, "capsule length beyond max_length");
    else
      ev->error.Set(SolveFailure::kNonFinite, "capsule length not finite");
    return false;
  }
  // The lubrication film between membrane and wall keeps them apart in Stokes flow: a shape that
  // reaches the wall is one whose film the elements do not resolve, not a runaway of the branch
  // (Sk C = 5, alpha 15%, a/R 1.0 near eps 0.001: docs/accuracy.md, "The film at the wall").
  for (int j = 0; j <= n; ++j)
    if (X(1, j) >= 1.0) {
      ev->error.Set(SolveFailure::kUnderResolved,
                    "the film between membrane and wall closes (the membrane reaches the wall)");
      return false;
    }
  EnsureContainer(ev->x_min, ev->x_max);
  std::vector<Eigen::Vector2d> targets;
  std::vector<int> node;
  for (int j = 0; j <= n; ++j) {
    targets.push_back(X.col(j));
    node.push_back(j);
  }
  std::vector<Eigen::Vector2d> ctargets;
  for (const Target& t : state.container->targets()) ctargets.push_back(t.x);
  const QuadratureOptions& quad = options.quadrature;
  Eigen::MatrixXd S_MM, S_CM, S_MC;
  {
    const auto timer = Time(SolveComponent::kBoundaryIntegrals);
    S_MM = AssembleMembraneSingleLayer(targets, node, m, quad);
    S_CM = AssembleMembraneSingleLayer(ctargets, {}, m, quad);
    S_MC = AssembleSingleLayer(PointTargets(targets), state.container->container().boundary, quad);
  }
  {
    const auto timer = Time(SolveComponent::kContainer);
    ev->response = state.container->Solve(S_CM);
    ev->G = S_MM + S_MC * ev->response;
  }
  ++operator_evaluations;
  if (work) *work += EvaluationWork(n);
  // u = u_P - G f with the fluid traction f = -load/eps.
  ev->velocity = ev->G * ev->load / eps;
  for (int j = 0; j <= n; ++j) ev->velocity.segment<2>(2 * j) += PoiseuilleVelocity(X.col(j));
  const double U = Z[q], kappa = Z[q + 1];
  Eigen::VectorXd v = ev->velocity;  // u - U e_x - kappa n at the nodes
  for (int j = 0; j <= n; ++j) {
    v[2 * j] -= U + kappa * ev->membrane.normal(0, j);
    v[2 * j + 1] -= kappa * ev->membrane.normal(1, j);
  }
  ev->F.resize(q + 2);
  ev->F.head(q) = project * v;
  ev->velocity_residual = ev->F.head(q).cwiseAbs().maxCoeff();
  ev->volume = m.Volume();
  ev->F[q] = ev->volume / pr.V0 - 1.0;
  ev->F[q + 1] = 0.5 * (X(0, 0) + X(0, n));
  if (!ev->F.allFinite()) {
    ev->error.Set(SolveFailure::kNonFinite, "non-finite residual");
    return false;
  }
  ev->ok = true;
  return true;
}

bool CapsuleSolver::Impl::FrozenJacobian(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                                         const Evaluation& ev, Eigen::MatrixXd* J) const {
  const auto timer = Time(SolveComponent::kJacobian);
  const int n = this->n(), q = shape_unknowns(), m = q + 2;
  const Eigen::Matrix2Xd X = NodesOf(Z);
  Eigen::MatrixXd dv = Eigen::MatrixXd::Zero(2 * (n + 1), m);  // nodal residual per unknown
  const double h = DifferenceStep(pr);
  MembraneState s;
  Eigen::VectorXd load;
  for (int c = 0; c < q; ++c) {
    const Eigen::VectorXd dX = basis.col(c);
    const Eigen::Matrix2Xd Xp = X + h * Eigen::Map<const Eigen::Matrix2Xd>(dX.data(), 2, n + 1);
    if (!Load(pr, Xp, &s, &load, nullptr)) return false;
    dv.col(c) = ev.G * ((load - ev.load) / (h * eps));
    for (int j = 0; j <= n; ++j) dv(2 * j, c) += -4.0 * X(1, j) * dX[2 * j + 1];  // du_P,x/dr
  }
  for (int j = 0; j <= n; ++j) {
    dv(2 * j, q) = -1.0;                                        // d/dU
    dv.block<2, 1>(2 * j, q + 1) = -ev.membrane.normal.col(j);  // d/dkappa
  }
  *J = Eigen::MatrixXd::Zero(m, m);
  J->topRows(q) = project * dv;
  J->block(q, 0, 1, q) = (MembraneBoundary(X, sp).VolumeGradient() / pr.V0).transpose() * basis;
  for (int k = 0; k <= modes; ++k) (*J)(q + 1, k) = (k % 2 == 0) ? 1.0 : 0.0;  // (x_0 + x_N)/2
  return true;
}

bool CapsuleSolver::Impl::GeometricTerm(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                                        const Evaluation& ev, const Eigen::MatrixXd& J_frozen,
                                        Eigen::MatrixXd* E) {
  const auto timer = Time(SolveComponent::kJacobian);
  const int m = shape_unknowns() + 2;
  const double h = DifferenceStep(pr);
  *E = Eigen::MatrixXd::Zero(m, m);
  Evaluation e2;
  for (int c = 0; c < shape_unknowns(); ++c) {
    Eigen::VectorXd Zp = Z;
    Zp[c] += h;
    if (meter) meter->CountSensitivityEvaluation();
    if (!Evaluate(pr, Zp, eps, &e2)) return false;
    E->col(c) = (e2.F - ev.F) / h - J_frozen.col(c);
  }
  return true;
}

}  // namespace capfit
