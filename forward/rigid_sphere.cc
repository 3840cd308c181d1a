#include "forward/rigid_sphere.h"

#include <Eigen/LU>
#include <cmath>

namespace capfit {

bool RigidSphereOptions::IsValid(std::string* error) const {
  if (!(size > 0.0 && size < 1.0)) {
    if (error) *error = "size a/R must be in (0, 1) for a rigid sphere";
    return false;
  }
  if (sphere_elements < 2) {
    if (error) *error = "sphere_elements must be >= 2";
    return false;
  }
  return tube.IsValid(error) && quadrature.IsValid(error);
}

RigidSphereResult SolveRigidSphereInTube(const RigidSphereOptions& o) {
  RigidSphereResult r;
  if (!o.IsValid(&r.message)) return r;
  const Boundary sphere = MakeSphere(o.size, 0.0, o.sphere_elements, o.tube.nodes_per_element);
  const ContainerSolver container(MakeTubeContainer(-o.size, o.size, o.tube), o.quadrature);
  const ObjectOperator op = MakeObjectOperator(container, sphere);

  const int n = 2 * sphere.num_nodes();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 2, n + 2);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 2);
  A.topLeftCorner(n, n) = -op.G;
  for (int i = 0; i < sphere.num_nodes(); ++i) {
    A(2 * i, n) = -1.0;  // -U e_x
    A.block<2, 1>(2 * i, n + 1) = sphere.node(i).normal;
    rhs.segment<2>(2 * i) = -PoiseuilleVelocity(sphere.node(i).x);
    A(n, 2 * i) = sphere.node(i).weight;  // zero net axial force
  }
  A.block(n + 1, 0, 1, n) = NormalFluxRow(sphere);
  const Eigen::VectorXd sol = A.partialPivLu().solve(rhs);
  if (!sol.allFinite() || (A * sol - rhs).norm() > 1e-8 * (1.0 + rhs.norm())) {
    r.message = "linear solve failed (singular or ill-conditioned system)";
    return r;
  }
  const Eigen::VectorXd f = sol.head(n);
  r.U = sol[n];
  r.dp = ContainerPressureDrop(container.container(), op.response * f);
  r.nodes.resize(2, sphere.num_nodes());
  r.traction.resize(2, sphere.num_nodes());
  for (int i = 0; i < sphere.num_nodes(); ++i) {
    const BoundaryNode& node = sphere.node(i);
    r.nodes.col(i) = node.x;
    r.traction.col(i) = f.segment<2>(2 * i);
    r.dp_reciprocal += node.weight * PoiseuilleVelocity(node.x).dot(f.segment<2>(2 * i)) / M_PI;
    r.net_force += node.weight * f[2 * i];
  }
  r.unknowns = n + 2 + 2 * container.container().boundary.num_nodes() + 1;
  r.status = SolveStatus::kSteady;
  r.message = "linear solve";
  return r;
}

}  // namespace capfit
