// Clustering of the membrane's material nodes: a smooth map theta = g(phi) from the spectral
// angle phi (uniform nodes phi_i = pi i/N, on which the Chebyshev series of meridian_spectral.h
// live) to the material polar angle theta on the unstressed sphere.
//
// At large capillary numbers a parachute's rim is a narrow band of high curvature (|C1| R ~ 10
// at eps = 0.2, a/R = 0.8) that uniform material nodes cannot resolve; nodes concentrated there
// resolve it without raising N for the whole meridian. The map is
//   g'(phi) = [1 - s P(phi)] / [1 - s m],  P = [P_q(phi - phi_c) + P_q(phi + phi_c)] / c,
//   P_q(t) = (1 - q)^2 / (1 - 2 q cos t + q^2)   (a Poisson kernel with peak 1, width ~ 1 - q),
// c = 1 + P_q(2 phi_c) so that P(phi_c) = 1, m = 2 (1 - q)/((1 + q) c) the mean of P over a
// period, so that g(0) = 0 and g(pi) = pi. g' is even
// and 2 pi-periodic, hence g(phi) - phi is odd about both poles: fields keep their parities in
// phi, and the poles stay regular. s in [0, 1) sets the node density at the rim, 1/g'(phi_c) =
// (1 - s m)/(1 - s); s = 0 is the identity. g is analytic; its Fourier coefficients decay
// as q^k, so q must leave the map itself resolved by the 2N/3 shape modes.
// g in closed form: the integral of 1/(1 - 2 q cos t + q^2) is
//   (2/(1 - q^2)) [t/2 + atan((k - 1) sin t / ((k + 1) + (1 - k) cos t))],  k = (1 + q)/(1 - q),
// continuous in t.
#ifndef CAPFIT_FORWARD_MATERIAL_MAP_H_
#define CAPFIT_FORWARD_MATERIAL_MAP_H_

#include <string>

namespace capfit {

struct MaterialMap {
  double strength = 0.0;  // s in [0, 1); 0: identity, uniform material nodes
  double center = 0.0;    // phi_c in [0, pi], the spectral angle of densest nodes
  double width = 0.3;     // 1 - q in (0, 1)

  bool IsIdentity() const { return strength == 0.0; }
  bool IsValid(std::string* error) const;

  double MaterialAngle(double phi) const;      // g(phi)
  double MaterialAngleRate(double phi) const;  // g'(phi)
  // g^-1(theta) for theta in [0, pi] (GSL Brent on the monotone g).
  double SpectralAngle(double theta) const;

  // The map of this strength and width whose densest nodes sit at material angle theta_c.
  static MaterialMap ClusteredAt(double theta_c, double strength, double width);
};

}  // namespace capfit

#endif  // CAPFIT_FORWARD_MATERIAL_MAP_H_
