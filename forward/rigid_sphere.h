// A rigid, force-free, torque-free sphere of radius a centred on the axis of the tube, carried by
// the Poiseuille flow (the rigid limit of a capsule, and the first validation of the tube BIM).
//
// Unknowns: the traction f of the fluid on the sphere at its nodes, the sphere velocity U and a
// border multiplier. Equations (tube.h): u_P(x_i) - G f = U e_x at every node, zero net axial force,
// zero mean normal traction (the gauge of the sphere's interior pressure). Outputs, with R = 1,
// V = Q/(pi R^2) = 1: U/V, the additional pressure drop dp = Delta p pi R^3/(mu Q) from the end
// discs, and the same from the reciprocal identity dp = (1/Q) integral over the sphere of u_P . f dS.
#ifndef CAPFIT_FORWARD_RIGID_SPHERE_H_
#define CAPFIT_FORWARD_RIGID_SPHERE_H_

#include <Eigen/Core>
#include <string>

#include "forward/layer_assembly.h"
#include "forward/solve_status.h"
#include "forward/tube.h"

namespace capfit {

struct RigidSphereOptions {
  double size = 0.5;         // a/R, in (0, 1)
  int sphere_elements = 16;  // uniform in polar angle
  TubeOptions tube;
  QuadratureOptions quadrature;

  bool IsValid(std::string* error) const;
};

struct RigidSphereResult {
  SolveStatus status = SolveStatus::kNotConverged;
  std::string message;
  double U = 0.0;              // U/V
  double dp = 0.0;             // from the end discs
  double dp_reciprocal = 0.0;  // from the reciprocal identity
  double net_force = 0.0;      // residual axial force on the sphere, in mu V R
  int unknowns = 0;           // size of the sphere system plus the bordered container system
  Eigen::Matrix2Xd nodes;      // sphere collocation nodes (x, sigma)
  Eigen::Matrix2Xd traction;   // traction of the fluid on the sphere at the nodes, mu V / R
};

RigidSphereResult SolveRigidSphereInTube(const RigidSphereOptions& options);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_RIGID_SPHERE_H_
