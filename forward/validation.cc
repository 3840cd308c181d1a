#include "forward/validation.h"

#include <Eigen/LU>
#include <cmath>

#include "forward/layer_assembly.h"

namespace capfit {

std::vector<Eigen::VectorXd> SolveSingleLayerDirichlet(const std::vector<const Boundary*>& bs,
                                                       const std::vector<Eigen::VectorXd>& velocity) {
  std::vector<int> offset{0};
  for (const Boundary* b : bs) offset.push_back(offset.back() + 2 * b->num_nodes());
  const int n = offset.back(), nb = static_cast<int>(bs.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + nb, n + nb);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + nb);
  for (int a = 0; a < nb; ++a) {
    const std::vector<Target> t = NodeTargets(*bs[a]);
    const int rows = offset[a + 1] - offset[a];
    for (int b = 0; b < nb; ++b)
      A.block(offset[a], offset[b], rows, offset[b + 1] - offset[b]) = -AssembleSingleLayer(t, *bs[b]);
    A.block(offset[a], n + a, rows, 1) = NormalColumn(*bs[a]);
    A.block(n + a, offset[a], 1, rows) = NormalFluxRow(*bs[a]);
    rhs.segment(offset[a], rows) = velocity[a];
  }
  const Eigen::VectorXd sol = A.partialPivLu().solve(rhs);
  std::vector<Eigen::VectorXd> f;
  for (int a = 0; a < nb; ++a) f.push_back(sol.segment(offset[a], offset[a + 1] - offset[a]));
  return f;
}

Eigen::VectorXd UniformAxial(const Boundary& b, double v) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2 * b.num_nodes());
  for (int i = 0; i < b.num_nodes(); ++i) u[2 * i] = v;
  return u;
}

double AxialForce(const Boundary& b, const Eigen::VectorXd& f) {
  double s = 0.0;
  for (int i = 0; i < b.num_nodes(); ++i) s += b.node(i).weight * f[2 * i];
  return s;
}

UnboundedSphereCheck TranslatingSphereUnbounded(int elements, int nodes_per_element) {
  const double a = 0.7;
  const Boundary sphere = MakeSphere(a, 0.0, elements, nodes_per_element);
  const Eigen::VectorXd f = SolveSingleLayerDirichlet({&sphere}, {UniformAxial(sphere, 1.0)})[0];
  const double exact = -1.5 / a;
  UnboundedSphereCheck c{0.0, std::abs(AxialForce(sphere, f) / (-6.0 * M_PI * a) - 1.0)};
  for (int i = 0; i < sphere.num_nodes(); ++i)
    c.traction_error = std::max(c.traction_error,
                                (f.segment<2>(2 * i) - Eigen::Vector2d(exact, 0.0)).norm() / -exact);
  return c;
}

double HappelBrennerDragFactor(double l) {
  return (1 - std::pow(l, 5)) /
         (1 - 9 * l / 4 + 5 * std::pow(l, 3) / 2 - 9 * std::pow(l, 5) / 4 + std::pow(l, 6));
}

double SphericalContainerDragError(double l, int elements, int nodes_per_element) {
  const Boundary inner = MakeSphere(l, 0.0, elements, nodes_per_element);
  const Boundary outer = MakeSphericalContainer(1.0, elements, nodes_per_element);
  const auto f = SolveSingleLayerDirichlet({&inner, &outer},
                                           {UniformAxial(inner, 1.0), UniformAxial(outer, 0.0)});
  return std::abs(-AxialForce(inner, f[0]) / (6.0 * M_PI * l) / HappelBrennerDragFactor(l) - 1.0);
}

PoiseuilleCheck EmptyTubePoiseuille(const TubeOptions& o) {
  const TubeContainer c = MakeTubeContainer(-0.5, 0.5, o);
  const Boundary& C = c.boundary;
  // Boundary form of the total flow on C: (1/2) u = -S[f] + DL_discs[u] (the discs' own
  // principal value vanishes; u = 0 on the wall, u = u_P on the discs).
  const std::vector<Target> targets = NodeTargets(C);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * C.num_nodes());
  const int ne = C.nodes_per_element();
  for (int part = 0; part < 2; ++part) {
    const int first = part == 0 ? 0 : c.wall_end, end = part == 0 ? c.wall_first : C.num_nodes();
    std::vector<std::shared_ptr<const MeridianElement>> disc;
    for (int i = first; i < end; i += ne) disc.push_back(C.shared_element(C.node(i).element));
    const Boundary d(disc, ne);
    Eigen::VectorXd ux(d.num_nodes());
    for (int j = 0; j < d.num_nodes(); ++j) ux[j] = PoiseuilleVelocity(d.node(j).x).x();
    rhs -= AssembleDiscDoubleLayer(targets, d) * ux;
    for (int i = first; i < end; ++i) rhs.segment<2>(2 * i) += 0.5 * PoiseuilleVelocity(C.node(i).x);
  }
  const Eigen::VectorXd f = SolveSingleLayerDirichlet({&C}, {rhs})[0];
  PoiseuilleCheck r{0.0, 0.0, ContainerPressureDrop(c, f), c.x_max - c.x_min};
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (int i = c.wall_first; i < c.wall_end; ++i) {
    const double x = C.node(i).x.x(), p = f[2 * i + 1];
    r.wall_shear_error = std::max(r.wall_shear_error,
                                  std::abs(f[2 * i] / kPoiseuilleWallShear - 1.0));
    sx += x; sy += p; sxx += x * x; sxy += x * p; n += 1;
  }
  r.pressure_gradient = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return r;
}

Eigen::Matrix2Xd ConcaveRearNodes(const MeridianSpectral& sp) {
  Eigen::Matrix2Xd X(2, sp.intervals() + 1);
  for (int i = 0; i <= sp.intervals(); ++i) {
    const double t = sp.theta()[i];
    X.col(i) = 0.85 * Eigen::Vector2d(std::cos(t) + 0.35 * std::cos(2 * t), std::sin(t));
  }
  X(1, 0) = X(1, sp.intervals()) = 0.0;
  return X;
}

}  // namespace capfit
