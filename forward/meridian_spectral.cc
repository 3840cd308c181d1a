#include "forward/meridian_spectral.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace capfit {

MeridianSpectral::MeridianSpectral(int n, const MaterialMap& map) : n_(n), map_(map) {
  if (n < 2) throw std::invalid_argument("MeridianSpectral needs at least 2 intervals");
  std::string error;
  if (!map.IsValid(&error)) throw std::invalid_argument("MeridianSpectral: " + error);
  theta_.resize(n + 1);
  material_angle_.resize(n + 1);
  material_rate_.resize(n + 1);
  cos_.resize(n + 1, n + 1);
  sin_.resize(n + 1, n + 1);
  for (int i = 0; i <= n; ++i) {
    theta_[i] = M_PI * i / n;
    material_angle_[i] = (i == 0 || i == n) ? theta_[i] : map.MaterialAngle(theta_[i]);
    material_rate_[i] = map.MaterialAngleRate(theta_[i]);
    for (int k = 0; k <= n; ++k) {
      // Exact values at the poles and for k i multiples of N keep parities exact.
      const long ki = static_cast<long>(k) * i;
      cos_(i, k) = (ki % n == 0) ? ((ki / n) % 2 == 0 ? 1.0 : -1.0) : std::cos(M_PI * ki / n);
      sin_(i, k) = (ki % n == 0) ? 0.0 : std::sin(M_PI * ki / n);
    }
  }
}

Eigen::VectorXd MeridianSpectral::Coefficients(const Eigen::VectorXd& v, Parity parity) const {
  if (v.size() != n_ + 1) throw std::invalid_argument("MeridianSpectral: wrong number of values");
  Eigen::VectorXd c;
  if (parity == Parity::kEven) {
    Eigen::VectorXd w = v;  // DCT-I: half weight on the two end samples and the two end modes
    w[0] *= 0.5;
    w[n_] *= 0.5;
    c = (2.0 / n_) * (cos_.transpose() * w);
    c[0] *= 0.5;
    c[n_] *= 0.5;
  } else {
    Eigen::VectorXd w = v;
    w[0] = w[n_] = 0.0;
    c = (2.0 / n_) * (sin_.transpose() * w);
    c[0] = c[n_] = 0.0;
  }
  return c;
}

namespace {
// d^o/dtheta^o of cos(k t) = k^o cos(k t + o pi/2), of sin(k t) = k^o sin(k t + o pi/2): which
// table (cos or sin) and which sign.
void DerivativeForm(Parity parity, int order, bool* use_cos, double* sign) {
  const int quarter = order % 4;  // phase shift o pi/2
  if (parity == Parity::kEven) {
    static constexpr double kSign[4] = {1, -1, -1, 1};  // cos, -sin, -cos, sin
    *use_cos = quarter % 2 == 0;
    *sign = kSign[quarter];
  } else {
    static constexpr double kSign[4] = {1, 1, -1, -1};  // sin, cos, -sin, -cos
    *use_cos = quarter % 2 == 1;
    *sign = kSign[quarter];
  }
}
}  // namespace

Eigen::VectorXd MeridianSpectral::Derivative(const Eigen::VectorXd& v, Parity parity,
                                             int order) const {
  Eigen::VectorXd c = Coefficients(v, parity);
  // Coefficients at the round-off level of the transform (about sqrt(N) eps of the largest) are
  // noise; differentiation would amplify them by k^order (N^2 = 2.6e5 for the curvature at
  // N = 512), so they are dropped.
  const double floor = 4.0 * std::sqrt(double(n_)) * std::numeric_limits<double>::epsilon() *
                       c.cwiseAbs().maxCoeff();
  for (int k = 0; k <= n_; ++k) c[k] = std::abs(c[k]) <= floor ? 0.0 : c[k] * std::pow(double(k), order);
  bool use_cos;
  double sign;
  DerivativeForm(parity, order, &use_cos, &sign);
  return sign * (use_cos ? cos_ * c : sin_ * c);
}

double MeridianSpectral::Evaluate(const Eigen::VectorXd& c, Parity parity, double theta,
                                  int order) {
  bool use_cos;
  double sign;
  DerivativeForm(parity, order, &use_cos, &sign);
  double sum = 0.0;
  for (int k = 0; k < c.size(); ++k)
    sum += c[k] * std::pow(double(k), order) * (use_cos ? std::cos(k * theta) : std::sin(k * theta));
  return sign * sum;
}

}  // namespace capfit
