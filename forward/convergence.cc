#include "forward/convergence.h"

#include <Eigen/LU>
#include <cmath>

#include "forward/rigid_sphere.h"

namespace capfit {

std::vector<double> ObservedOrders(const std::vector<ConvergencePoint>& p) {
  std::vector<double> orders;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    orders.push_back(std::log(p[i].error / p[i + 1].error) / std::log(p[i].h / p[i + 1].h));
  return orders;
}

std::vector<ConvergencePoint> SphericalContainerConvergence(const std::vector<int>& elements,
                                                            int nodes_per_element) {
  const double l = 0.5;
  const double K = (1 - std::pow(l, 5)) /
                   (1 - 9 * l / 4 + 5 * std::pow(l, 3) / 2 - 9 * std::pow(l, 5) / 4 + std::pow(l, 6));
  std::vector<ConvergencePoint> out;
  for (int ne : elements) {
    const Boundary P = MakeSphere(l, 0.0, ne, nodes_per_element);
    const Boundary C = MakeSphericalContainer(1.0, ne, nodes_per_element);
    const std::vector<Target> tP = NodeTargets(P), tC = NodeTargets(C);
    const int nP = 2 * P.num_nodes(), nC = 2 * C.num_nodes(), n = nP + nC + 2;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    A.block(0, 0, nP, nP) = -AssembleSingleLayer(tP, P);
    A.block(0, nP, nP, nC) = -AssembleSingleLayer(tP, C);
    A.block(nP, 0, nC, nP) = -AssembleSingleLayer(tC, P);
    A.block(nP, nP, nC, nC) = -AssembleSingleLayer(tC, C);
    A.block(0, n - 2, nP, 1) = NormalColumn(P);
    A.block(nP, n - 1, nC, 1) = NormalColumn(C);
    A.block(n - 2, 0, 1, nP) = NormalFluxRow(P);
    A.block(n - 1, nP, 1, nC) = NormalFluxRow(C);
    for (int i = 0; i < P.num_nodes(); ++i) b[2 * i] = 1.0;
    const Eigen::VectorXd s = A.partialPivLu().solve(b);
    double drag = 0.0;
    for (int i = 0; i < P.num_nodes(); ++i) drag -= P.node(i).weight * s[2 * i];
    out.push_back({M_PI / ne, std::abs(drag / (6.0 * M_PI * l) / K - 1.0), n});
  }
  return out;
}

namespace {
RigidSphereResult SolveAt(int sphere_elements, double wall_h) {
  RigidSphereOptions o;
  o.size = 0.8;
  o.sphere_elements = sphere_elements;
  o.tube.wall_h = wall_h;
  o.tube.wall_h_max = std::max(o.tube.wall_h_max, wall_h);
  return SolveRigidSphereInTube(o);
}
}  // namespace

std::vector<ConvergencePoint> TubeSphereConvergence(const std::vector<int>& sphere_elements) {
  const double wall_h = 0.025;
  const double ref = SolveAt(4 * sphere_elements.back(), wall_h).U;
  std::vector<ConvergencePoint> out;
  for (int ne : sphere_elements) {
    const RigidSphereResult r = SolveAt(ne, wall_h);
    out.push_back({0.8 * M_PI / ne, std::abs(r.U - ref), r.unknowns});
  }
  return out;
}

std::vector<ConvergencePoint> TubeWallConvergence(const std::vector<double>& wall_h) {
  const int ne = 48;
  const double ref = SolveAt(ne, 0.25 * wall_h.back()).U;
  std::vector<ConvergencePoint> out;
  for (double h : wall_h) {
    const RigidSphereResult r = SolveAt(ne, h);
    out.push_back({h, std::abs(r.U - ref), r.unknowns});
  }
  return out;
}

}  // namespace capfit
