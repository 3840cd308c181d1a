#include "forward/convergence.h"

#include <cmath>

#include "forward/rigid_sphere.h"
#include "forward/validation.h"

namespace capfit {

std::vector<double> ObservedOrders(const std::vector<ConvergencePoint>& p) {
  std::vector<double> orders;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    orders.push_back(std::log(p[i].error / p[i + 1].error) / std::log(p[i].h / p[i + 1].h));
  return orders;
}

std::vector<ConvergencePoint> SphericalContainerConvergence(const std::vector<int>& elements,
                                                            int nodes_per_element) {
  std::vector<ConvergencePoint> out;
  for (int ne : elements)
    out.push_back({M_PI / ne, SphericalContainerDragError(0.5, ne, nodes_per_element),
                   4 * ne * nodes_per_element + 2});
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
