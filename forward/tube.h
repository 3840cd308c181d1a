// The truncated tube around an object, in the frame that moves with it (lengths in R, mu = 1,
// mean velocity V = Q/(pi R^2) = 1).
//
// Disturbance formulation (docs/model.md, "Flow problem"; Pozrikidis 1992, 4.2): with u_P the
// Poiseuille flow of the infinite tube, u_P = 2 (1 - sigma^2) e_x, the disturbance u - u_P
// vanishes on the wall and decays like exp(-4.4663 |x|) along the tube (lowest axisymmetric Stokes
// eigenvalue of a tube, 4.466299 + 1.467470 i). The tube is cut at end_gap beyond the object on
// both sides and closed by two discs on which u - u_P = 0 is imposed; the container
// C = disc- + wall + disc+ then carries the disturbance traction f_C, and for points in the fluid
//   u(x0) = u_P(x0) - S_P[f](x0) - S_C[f_C](x0)          (single layers of layer_assembly.h)
// with f the traction of the fluid on the object (minus the membrane load for a capsule, eq. 2.6).
// A uniform normal traction on a closed surface makes no velocity, so the container system is
// bordered: u = ... + lambda_C n on C and integral of f_C . n dS = 0.
// The disturbance pressure tends to constants at both ends; the additional pressure drop is
//   Delta p = -(mean f_x over disc-) - (mean f_x over disc+),
// in units of mu Q/(pi R^3), since the disc normals are +e_x and -e_x.
//
// Because C moves with the object, its operator never changes: ContainerSolver factors it once.
#ifndef CAPFIT_FORWARD_TUBE_H_
#define CAPFIT_FORWARD_TUBE_H_

#include <Eigen/Core>
#include <Eigen/LU>
#include <string>

#include "forward/boundary.h"
#include "forward/layer_assembly.h"

namespace capfit {

// Poiseuille flow of the infinite tube in units R = 1, V = 1 (centreline velocity 2).
inline Eigen::Vector2d PoiseuilleVelocity(const Eigen::Vector2d& x) {
  return Eigen::Vector2d(2.0 * (1.0 - x.y() * x.y()), 0.0);
}
inline constexpr double kPoiseuillePressureGradient = -8.0;  // dp/dx, mu V / R^2
inline constexpr double kPoiseuilleWallShear = 4.0;          // wall shear stress, mu V / R

struct TubeOptions {
  double end_gap = 4.0;       // axial distance from the object's extent to each disc
  double wall_h = 0.1;        // wall element length alongside the object
  double wall_h_max = 0.5;    // largest wall element length, towards the discs
  double wall_growth = 1.2;   // ratio of neighbouring wall element lengths away from the object
  int disc_elements = 6;
  int nodes_per_element = 3;

  bool IsValid(std::string* error) const;
  // Every field equal: the same tube discretisation (a capsule solve reuses a warm start's tube
  // factorisation only then). A field added above is compared in tube.cc.
  bool operator==(const TubeOptions& o) const;
  bool operator!=(const TubeOptions& o) const { return !(*this == o); }
};

struct TubeContainer {
  Boundary boundary;     // disc-, wall, disc+ in this order along the curve
  int wall_first = 0;    // first wall node
  int wall_end = 0;      // one past the last wall node (then disc+)
  double x_min = 0.0, x_max = 0.0;  // positions of the discs
};

// Container around an object occupying [object_min, object_max] along the axis.
TubeContainer MakeTubeContainer(double object_min, double object_max, const TubeOptions& options);

// Mean axial traction over the upstream and downstream discs and the pressure drop they imply.
double ContainerPressureDrop(const TubeContainer& c, const Eigen::VectorXd& f_container);

// Bordered container system [-S_CC, n; (w n)^T, 0], factored once.
class ContainerSolver {
 public:
  ContainerSolver(const TubeContainer& container, const QuadratureOptions& quadrature);
  // targets() point into the owned container: not copyable or movable.
  ContainerSolver(const ContainerSolver&) = delete;
  ContainerSolver& operator=(const ContainerSolver&) = delete;

  // f_C such that -S_CC f_C + lambda n = rhs on C and integral f_C . n = 0 (columnwise).
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& rhs) const;

  const TubeContainer& container() const { return container_; }
  const QuadratureOptions& quadrature() const { return quadrature_; }
  const std::vector<Target>& targets() const { return targets_; }

 private:
  TubeContainer container_;
  QuadratureOptions quadrature_;
  std::vector<Target> targets_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

// An object (its nodal tractions f stacked (f_x, f_sigma)) inside the container: the velocity at
// the object's nodes is u = u_P - G f, and the container traction it causes is f_C = response f.
// G = S_PP - S_PC S_CC^-1 S_CP is the Schur complement through the factored container block.
struct ObjectOperator {
  Eigen::MatrixXd G;
  Eigen::MatrixXd response;
};
ObjectOperator MakeObjectOperator(const ContainerSolver& container, const Boundary& object);

// Bordering rows shared by every single-layer solve: row of the constraint integral f . n dS = 0
// for nodal tractions stacked (f_x, f_sigma) per node.
Eigen::RowVectorXd NormalFluxRow(const Boundary& b);
// Column of stacked node normals.
Eigen::VectorXd NormalColumn(const Boundary& b);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_TUBE_H_
