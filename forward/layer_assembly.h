// Assembly of boundary-integral operators on meridian boundaries (boundary.h).
//
// Single layer: for targets x_i and a boundary with nodal densities f_j (two components each),
//   (S f)(x_i) = 1/(8 pi) * sum_e integral_e M(x_i, x(t)) f(t) |x'(t)| dt,
// M the ring Stokeslet (ring_kernel.h); with viscosity mu = 1 this is the velocity of the density.
// Rows 2i, 2i+1 are (u_x, u_sigma) at target i, columns 2j, 2j+1 (f_x, f_sigma) of node j.
//
// Quadrature, per (target, element) pair:
//  - far (distance >= far_ratio * length): far_points Gauss points;
//  - near: recursive bisection until every piece satisfies distance >= near_ratio * length, then
//    near_points Gauss points per piece. The error of an n-point Gauss rule decays like rho^(-2n),
//    rho the Bernstein ellipse through the kernel's nearest singularity; near_ratio = 0.5 keeps
//    rho >= 3.7, so 10 points give ~1e-11 whatever the gap (a film of 1e-3 R costs a few more
//    levels of bisection, not accuracy).
//  - self (the target lies on the element at t0, or at one of its ends): the element is split at
//    t0 and each side mapped by t - t0 ~ u^self_exponent, which turns the log singularity
//    M ~ -2 ln|x - x0| I into u^(p-1) ln u, then self_points Gauss points in u. p = 5 with 16
//    points is as accurate as the geometric grading it replaced (ratio 0.3 down to 1e-10, 10
//    points per piece, about 200 samples a side): 2.7e-11 of the largest entry with either
//    (MembraneBoundary.SelfRowMatchesAdaptiveQuadrature), with 16 samples a side.
// The tests compare these rules with adaptive GSL quadrature to 1e-11.
#ifndef CAPFIT_FORWARD_LAYER_ASSEMBLY_H_
#define CAPFIT_FORWARD_LAYER_ASSEMBLY_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "forward/boundary.h"

namespace capfit {

struct QuadratureOptions {
  int far_points = 6;
  double far_ratio = 2.0;
  int near_points = 10;
  double near_ratio = 0.5;
  int max_depth = 40;
  int self_points = 16;
  int self_exponent = 5;

  bool IsValid(std::string* error) const;
  // Every field equal (a capsule solve reuses a warm start's operators only then). A field added
  // above is compared in layer_assembly.cc.
  bool operator==(const QuadratureOptions& o) const;
  bool operator!=(const QuadratureOptions& o) const { return !(*this == o); }
};

// A point where a layer potential is evaluated. When it is a collocation node of a boundary,
// `boundary` and `element`/`t` say where, so that the self element gets the singular rule.
struct Target {
  Eigen::Vector2d x;
  const Boundary* boundary = nullptr;
  int element = -1;
  double t = 0.0;
};

std::vector<Target> NodeTargets(const Boundary& boundary);
std::vector<Target> PointTargets(const std::vector<Eigen::Vector2d>& points);

// Single-layer matrix, 2 * targets.size() x 2 * source.num_nodes().
Eigen::MatrixXd AssembleSingleLayer(const std::vector<Target>& targets, const Boundary& source,
                                    const QuadratureOptions& options = {});

// Double layer of flat discs normal to the axis (every element of `source` must be such a disc
// segment) for an axial velocity given at the nodes: 2 * targets.size() x source.num_nodes(), the
// node normal's x component included, so that column j maps u_x at node j to the velocity.
Eigen::MatrixXd AssembleDiscDoubleLayer(const std::vector<Target>& targets, const Boundary& source,
                                        const QuadratureOptions& options = {});

}  // namespace capfit

#endif  // CAPFIT_FORWARD_LAYER_ASSEMBLY_H_
