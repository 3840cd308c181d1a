// Mesh-convergence measurements shared by the convergence test (which asserts the observed order)
// and the bench program that writes the table of docs/numerics.md.
#ifndef CAPFIT_FORWARD_CONVERGENCE_H_
#define CAPFIT_FORWARD_CONVERGENCE_H_

#include <vector>

namespace capfit {

struct ConvergencePoint {
  double h;      // element size (sphere: polar-angle step times radius; wall: wall_h)
  double error;  // absolute error of the measured quantity
  int unknowns;
};

// Observed orders log(e_i/e_(i+1))/log(h_i/h_(i+1)) of successive points.
std::vector<double> ObservedOrders(const std::vector<ConvergencePoint>& points);

// Relative drag error of a sphere (l = 0.5) in a spherical container against Happel & Brenner's
// closed form, for each number of elements on both spheres.
std::vector<ConvergencePoint> SphericalContainerConvergence(const std::vector<int>& elements,
                                                            int nodes_per_element);

// Error of U/V of a free sphere (a/R = 0.8) in the tube against a finer solution, refining the
// sphere (wall fixed fine) or the wall (sphere fixed fine).
std::vector<ConvergencePoint> TubeSphereConvergence(const std::vector<int>& sphere_elements);
std::vector<ConvergencePoint> TubeWallConvergence(const std::vector<double>& wall_h);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_CONVERGENCE_H_
