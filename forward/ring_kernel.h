// Axisymmetric free-space Stokes kernels: the 3-D Oseen tensor and stress tensor integrated over
// the azimuth, in meridian coordinates (x axial, sigma radial).
//
// Single layer (ring Stokeslet, Pozrikidis 1992, "Boundary integral and singularity methods", 2.4):
//   u_a(x0) = 1/(8 pi mu) * integral over the meridian curve of M_ab(x0, x) f_b(x) dl(x),
// M includes the ring radius sigma, i.e. M_ab = sigma * int_0^2pi J_ab dphi with the Oseen tensor
// J = I/r + d d/r^3 (paper eq. 2.21) projected on (e_x, e_sigma). With xh = x - x0,
// rho^2 = xh^2 + (sigma + sigma0)^2, m = 4 sigma sigma0 / rho^2, dd = xh^2 + (sigma - sigma0)^2 and
// w = (sigma - sigma0)^2 / dd, the azimuthal integrals reduce to (derived for this code and checked
// against direct quadrature of J in the tests):
//   M_xx   = (4 sigma/rho) [K + (1 - w) E]
//   M_xs   = (4 sigma xh/rho) [(sigma - sigma0) E/dd + 2 sigma0 D/rho^2]
//   M_sx   = (4 sigma xh/rho) [(sigma - sigma0) E/dd - 2 sigma  D/rho^2]
//   M_ss   = (16 sigma^2 sigma0/rho^3) [(2 - w) DB - (1 - w) D]
// in terms of the combinations of elliptic.h. Written this way no term cancels catastrophically,
// neither near the axis (m -> 0) nor near the ring (mc = dd/rho^2 -> 0). Near the ring
// M_aa ~ -2 ln|x - x0|.
//
// Double layer of a flat disc normal to the axis carrying an axial velocity u_x(sigma): with the
// stress tensor T_ijk = -6 d_i d_j d_k / r^5 (d = x - x0) and normal n = n_x e_x,
//   u_a(x0) += 1/(8 pi) * integral over the disc of u_x n_x Q_a(x0, x) dl(x),
//   Q_x = -6 sigma xh^3 A5,  Q_s = -6 sigma xh^2 (sigma C5 - sigma0 A5),
// A5 = int dphi/r^5, C5 = int cos(phi) dphi/r^5 (closed forms in ring_kernel.cc). Used only for
// total-flow problems with inflow and outflow sections; its principal value on its own disc is zero.
#ifndef CAPFIT_FORWARD_RING_KERNEL_H_
#define CAPFIT_FORWARD_RING_KERNEL_H_

#include <Eigen/Core>

#include "forward/elliptic.h"

namespace capfit {

// field = (x0, sigma0), source ring = (x, sigma); both sigma >= 0, field != source.
Eigen::Matrix2d RingStokeslet(const Eigen::Vector2d& field, const Eigen::Vector2d& source);

// RingStokeslet from one field point to many source rings at once, each scaled by its weight:
// the far-field samples of a layer assembly, evaluated on arrays (EvaluateCompleteElliptics) so
// that they vectorise. Entry i of xx, xs, sx, ss is M(field, (x[i], sigma[i])) * weight[i], the
// same as RingStokeslet to round-off (tested). The arrays are reused between calls.
struct RingSources {
  Eigen::ArrayXd x, sigma, weight;
};
struct RingStokeslets {
  Eigen::ArrayXd xx, xs, sx, ss;
  CompleteElliptics elliptic;  // workspace
};
void EvaluateRingStokeslets(const Eigen::Vector2d& field, const RingSources& sources,
                            RingStokeslets* out);

Eigen::Vector2d DiscDoubleLayer(const Eigen::Vector2d& field, const Eigen::Vector2d& source);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_RING_KERNEL_H_
