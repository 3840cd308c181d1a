// Analytic validation cases of the boundary-integral core, as library functions so that the tests
// (which assert tolerances) and bench/numerics_tables (which prints docs/numerics.md) measure the
// same thing. References:
//  - sphere translating in unbounded fluid (Stokes 1851): traction -3 mu U/(2a) e_x;
//  - sphere at the centre of a spherical container (Happel & Brenner 1965, eq. 4-22):
//    drag = 6 pi mu a U K, K = (1 - l^5)/(1 - 9l/4 + 5l^3/2 - 9l^5/4 + l^6), l = a/R_c;
//  - empty tube, total flow with the Poiseuille profile on both end discs: wall shear 4 mu V/R and
//    dp/dx = -8 mu V/R^2 (uses the disc double layer, layer_assembly.h).
#ifndef CAPFIT_FORWARD_VALIDATION_H_
#define CAPFIT_FORWARD_VALIDATION_H_

#include <Eigen/Core>
#include <vector>

#include "forward/boundary.h"
#include "forward/meridian_spectral.h"
#include "forward/tube.h"

namespace capfit {

// Solves sum_b -S[a <- b] f_b + lambda_a n_a = velocity_a at the nodes of every boundary a, with
// integral f_a . n_a dS = 0 per boundary (each closed surface has the null vector n).
std::vector<Eigen::VectorXd> SolveSingleLayerDirichlet(const std::vector<const Boundary*>& bs,
                                                       const std::vector<Eigen::VectorXd>& velocity);

// Stacked nodal values (v, 0): a uniform axial velocity v.
Eigen::VectorXd UniformAxial(const Boundary& b, double v);
// Integral of f_x dS.
double AxialForce(const Boundary& b, const Eigen::VectorXd& f);

// Largest relative deviation of the traction from -3U/(2a) e_x (a = 0.7, U = 1), and the
// relative drag error.
struct UnboundedSphereCheck {
  double traction_error, drag_error;
};
UnboundedSphereCheck TranslatingSphereUnbounded(int elements, int nodes_per_element);

double HappelBrennerDragFactor(double l);
// Relative error of the computed drag factor for l = a/R_c.
double SphericalContainerDragError(double l, int elements, int nodes_per_element);

struct PoiseuilleCheck {
  double wall_shear_error;     // largest |f_x - 4| / 4 over wall nodes
  double pressure_gradient;    // least-squares slope of p = f_sigma along the wall
  double disc_pressure_drop;   // from the end discs
  double tube_length;          // between the discs, so that the exact drop is 8 * tube_length
};
PoiseuilleCheck EmptyTubePoiseuille(const TubeOptions& options);

// An analytic parachute-like shape at the material nodes of `spectral`:
// x = 0.85 (cos t + 0.35 cos 2t), r = 0.85 sin t (rear pole curvature -0.4/0.85, rim behind it).
Eigen::Matrix2Xd ConcaveRearNodes(const MeridianSpectral& spectral);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_VALIDATION_H_
