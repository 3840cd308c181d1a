// Membrane mechanics of an axisymmetric capsule (Lefebvre & Barthes-Biesel 2007, section 2.2):
// from the positions of the membrane's material points on a meridian to stretches, curvatures,
// tensions, bending moments and the load Delta f the membrane exerts on the fluid.
//
// Material points: node i sits at polar angle theta_i = g(phi_i), phi_i = pi i/N, on the
// unstressed sphere of radius a0 = a/(1 + alpha) (reference arc length xi = a0 theta; g the
// clustering map of meridian_spectral.h, the identity by default; node 0 the front (downstream)
// pole, node N the rear pole). X is 2 x (N + 1), rows (x, r), with r = 0 at both poles. Geometry and
// fields are interpolated spectrally with the parity of an axisymmetric surface
// (meridian_spectral.h); the poles take the finite limits of the 0/0 terms.
//
//   lambda1 = ds/dxi = (ds/dphi)/(a0 g'),  lambda2 = r/rho  (rho = a0 sin theta)      (2.7)
//   C1 = -dtau/ds . n,  C2 = n_r/r  (C2 -> C1 and lambda2 -> lambda1 at the poles)    (2.8)
//   T1, T2 from the law (membrane_law.h), in units of G_s                  (2.9)-(2.13)
//   m1 = B/lambda2 [lambda1 C1 - C0 + nu (lambda2 C2 - C0)], m2 likewise (1 <-> 2),
//     C0 = 1/a0 the unstressed curvatures, B = B_s/(G_s R^2)                           (2.14)
//   Q = (1/r) [r_s m2 - (r m1)_s]  (transverse shear; 0 at the poles)
//   Delta f . tau = dT1/ds + (r_s/r)(T1 - T2) - C1 Q                                  (2.15)
//   Delta f . n   = -C1 T1 - C2 T2 - (1/r) d(r Q)/ds                                   (2.16)
// Conventions (docs/model.md): n = (dr/ds, -dx/ds) points into the suspending fluid; tau = dX/ds
// runs from the front to the rear pole; C1 > 0 on a sphere, C1 < 0 at a concave (parachute) rear.
// The load is in units of G_s/R; the fluid traction jump is (sigma1 - sigma2) . n = -Delta f
// (eq. 2.6). With B = 0 no bending work is done at all.
#ifndef CAPFIT_FORWARD_MEMBRANE_H_
#define CAPFIT_FORWARD_MEMBRANE_H_

#include <Eigen/Core>
#include <string>

#include "forward/membrane_law.h"
#include "forward/meridian_spectral.h"

namespace capfit {

struct MembraneState {
  Eigen::VectorXd lambda1, lambda2, C1, C2, T1, T2, m1, m2;  // per node
  Eigen::Matrix2Xd tangent, normal;  // unit vectors (x, r)
  Eigen::VectorXd load_tangential, load_normal;  // Delta f . tau, Delta f . n
  Eigen::Matrix2Xd load;                         // Delta f, components (x, r)
};

struct MembraneModel {
  MembraneLaw law = SkalakLaw{};
  double a0 = 1.0;       // unstressed radius, in R
  double bending = 1e-5;  // B = B_s/(G_s R^2), the paper's value; 0 disables bending

  bool IsValid(std::string* error) const;
};

// Why ComputeMembraneState failed.
enum class MembraneFailure { kNone, kInvalidModel, kDegenerate, kNonFinite };

// Computes the state of the membrane at the nodes X (2 x (N + 1)) with the transforms of
// `spectral` (N intervals). Returns false with *error naming the node, and *failure (when given)
// the kind: an invalid model; degenerate input (a pole off the axis, an interior node on or
// beyond the axis, coincident or reversed neighbouring nodes: vanishing stretch); non-finite
// positions or load.
bool ComputeMembraneState(const Eigen::Matrix2Xd& X, const MembraneModel& model,
                          const MeridianSpectral& spectral, MembraneState* state,
                          std::string* error, MembraneFailure* failure = nullptr);

// Nodes of the sphere of radius a centred at the origin, at the material angles of `spectral`.
Eigen::Matrix2Xd SphereNodes(double a, const MeridianSpectral& spectral);
// Nodes of the prolate spheroid of the sphere's volume with equatorial radius b <= a (the node at
// material angle theta at (c cos theta, b sin theta), c = a^3/b^2).
Eigen::Matrix2Xd SpheroidNodes(double a, double b, const MeridianSpectral& spectral);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_MEMBRANE_H_
