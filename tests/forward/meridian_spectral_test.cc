#include "forward/meridian_spectral.h"

#include <gtest/gtest.h>

#include <cmath>

namespace capfit {
namespace {

Eigen::VectorXd Sample(const MeridianSpectral& sp, double (*f)(double)) {
  Eigen::VectorXd v(sp.intervals() + 1);
  for (int i = 0; i <= sp.intervals(); ++i) v[i] = f(sp.theta()[i]);
  return v;
}

// Trigonometric polynomials within the basis are reproduced exactly, with all derivatives:
// f = cos 3t + 0.5 cos t (even): f' = -3 sin 3t - 0.5 sin t, f'' = -9 cos 3t - 0.5 cos t;
// g = sin 2t - 0.25 sin 5t (odd): g' = 2 cos 2t - 1.25 cos 5t, g''' = -8 cos 2t + 31.25 cos 5t.
TEST(MeridianSpectral, ExactForTrigonometricPolynomials) {
  const MeridianSpectral sp(12);
  const Eigen::VectorXd f = Sample(sp, [](double t) { return std::cos(3 * t) + 0.5 * std::cos(t); });
  const Eigen::VectorXd g = Sample(sp, [](double t) { return std::sin(2 * t) - 0.25 * std::sin(5 * t); });
  const Eigen::VectorXd f1 = sp.Derivative(f, Parity::kEven, 1);
  const Eigen::VectorXd f2 = sp.Derivative(f, Parity::kEven, 2);
  const Eigen::VectorXd g1 = sp.Derivative(g, Parity::kOdd, 1);
  const Eigen::VectorXd g3 = sp.Derivative(g, Parity::kOdd, 3);
  for (int i = 0; i <= 12; ++i) {
    const double t = sp.theta()[i];
    EXPECT_NEAR(f1[i], -3 * std::sin(3 * t) - 0.5 * std::sin(t), 1e-13);
    EXPECT_NEAR(f2[i], -9 * std::cos(3 * t) - 0.5 * std::cos(t), 1e-12);
    EXPECT_NEAR(g1[i], 2 * std::cos(2 * t) - 1.25 * std::cos(5 * t), 1e-13);
    EXPECT_NEAR(g3[i], -8 * std::cos(2 * t) + 31.25 * std::cos(5 * t), 1e-11);
  }
  // Parities hold exactly at the poles.
  EXPECT_EQ(f1[0], 0.0);
  EXPECT_EQ(f1[12], 0.0);
  // Evaluation between nodes.
  const Eigen::VectorXd a = sp.Coefficients(f, Parity::kEven);
  EXPECT_NEAR(MeridianSpectral::Evaluate(a, Parity::kEven, 0.123, 0),
              std::cos(3 * 0.123) + 0.5 * std::cos(0.123), 1e-14);
  EXPECT_NEAR(MeridianSpectral::Evaluate(a, Parity::kEven, 0.123, 1),
              -3 * std::sin(3 * 0.123) - 0.5 * std::sin(0.123), 1e-13);
}

// Analytic, non-polynomial fields converge exponentially: for f = exp(cos t), f' = -sin t f,
// the error of f' falls below 1e-13 by N = 24 and by orders of magnitude per step before that.
TEST(MeridianSpectral, SpectralConvergence) {
  double previous = 1.0;
  for (int n : {6, 12, 24}) {
    const MeridianSpectral sp(n);
    const Eigen::VectorXd f = Sample(sp, [](double t) { return std::exp(std::cos(t)); });
    const Eigen::VectorXd d = sp.Derivative(f, Parity::kEven, 1);
    double err = 0.0;
    for (int i = 0; i <= n; ++i)
      err = std::max(err, std::abs(d[i] + std::sin(sp.theta()[i]) * f[i]));
    if (n == 12) {
      EXPECT_LT(err, 1e-3 * previous);
    }
    if (n == 24) {
      EXPECT_LT(err, 1e-13);
    }
    previous = err;
  }
}

TEST(MeridianSpectral, RejectsWrongSizes) {
  const MeridianSpectral sp(8);
  EXPECT_THROW(sp.Derivative(Eigen::VectorXd::Zero(5), Parity::kEven, 1), std::invalid_argument);
  EXPECT_THROW(MeridianSpectral(1), std::invalid_argument);
}

}  // namespace
}  // namespace capfit
