// Trigonometric (Chebyshev) interpolation along a capsule meridian in the material polar angle.
//
// The series live on the spectral angle phi, with nodes phi_i = pi i/N, i = 0..N. The membrane's
// material points sit at polar angles theta_i = g(phi_i) on the unstressed sphere (theta = 0 the
// front pole, theta = pi the rear pole), g a smooth clustering map (material_map.h; the identity
// by default, theta = phi). Every interpolant and derivative below is in phi; membrane.h applies
// the chain rule where the material angle enters. Mirrored about the axis, the meridian is a
// closed 2 pi-periodic curve on which an axisymmetric surface makes x and every scalar field
// (stretches, tensions, curvatures, moments) even about both poles and r odd:
//   even:  f(theta) = sum_{k=0}^{N}   a_k cos(k theta)   (a DCT-I of the N + 1 nodal values),
//   odd:   g(theta) = sum_{k=1}^{N-1} b_k sin(k theta)   (a DST-I of the N - 1 interior values).
// The even interpolant is the polynomial interpolant in z = cos(theta) at the Chebyshev-Lobatto
// points, so derivatives converge spectrally (exponentially for analytic shapes), the poles need
// no special treatment, and the parities hold exactly: first derivatives of even fields vanish at
// the poles, odd fields vanish there. This replaces the paper's cubic B-splines, whose curvature
// error is O(h^2); see docs/model.md.
//
// Cost: O(N^2) per transform (tables of cos and sin at the nodes); fine for N <= 512.
// Thread safety: const methods are safe to call concurrently.
#ifndef CAPFIT_FORWARD_MERIDIAN_SPECTRAL_H_
#define CAPFIT_FORWARD_MERIDIAN_SPECTRAL_H_

#include <Eigen/Core>

#include "forward/material_map.h"

namespace capfit {

enum class Parity { kEven, kOdd };

class MeridianSpectral {
 public:
  explicit MeridianSpectral(int intervals, const MaterialMap& map = {});  // N >= 2

  int intervals() const { return n_; }
  const MaterialMap& map() const { return map_; }
  const Eigen::VectorXd& theta() const { return theta_; }  // spectral angles phi_i
  const Eigen::VectorXd& material_angle() const { return material_angle_; }  // g(phi_i)
  const Eigen::VectorXd& material_angle_rate() const { return material_rate_; }  // g'(phi_i)

  // Coefficients (size N + 1) of the interpolant of nodal values (size N + 1; for odd fields the
  // pole values are ignored, since they are zero by parity).
  Eigen::VectorXd Coefficients(const Eigen::VectorXd& values, Parity parity) const;
  // d^order/dtheta^order of the interpolant at the nodes (order >= 0). The result has the
  // parity of the input when order is even, the other parity when odd.
  Eigen::VectorXd Derivative(const Eigen::VectorXd& values, Parity parity, int order) const;
  // d^order/dtheta^order of the interpolant with these coefficients at any theta.
  static double Evaluate(const Eigen::VectorXd& coefficients, Parity parity, double theta,
                         int order);

 private:
  int n_;
  MaterialMap map_;
  Eigen::VectorXd theta_, material_angle_, material_rate_;
  Eigen::MatrixXd cos_;  // cos(k theta_i), rows i, columns k
  Eigen::MatrixXd sin_;
};

}  // namespace capfit

#endif  // CAPFIT_FORWARD_MERIDIAN_SPECTRAL_H_
