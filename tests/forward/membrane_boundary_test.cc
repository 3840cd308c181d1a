#include "forward/membrane_boundary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "forward/membrane.h"
#include "forward/ring_kernel.h"
#include "forward/validation.h"
#include "tests/forward/test_util.h"

namespace capfit {
namespace {

Eigen::Matrix2Xd Concave(const MeridianSpectral& sp) { return ConcaveRearNodes(sp); }

// The cardinal functions reproduce the basis: cos(k t), k <= N (even) and sin(k t), k < N (odd),
// anywhere in [0, pi], and the geometry series reproduces the shape between nodes.
TEST(MembraneBoundary, CardinalFunctionsAndGeometry) {
  const int n = 20;
  const MeridianSpectral sp(n);
  const MembraneBoundary m(Concave(sp), sp);
  std::vector<double> even(n + 1), odd(n + 1);
  for (double t : {0.0, 0.01, 0.7, M_PI / n, 2.0, M_PI - 1e-3, M_PI}) {
    m.Cardinal(t, even.data(), odd.data());
    for (int k : {0, 1, 5, n - 1, n}) {
      double fe = 0.0, fo = 0.0;
      for (int j = 0; j <= n; ++j) {
        fe += even[j] * std::cos(k * sp.theta()[j]);
        fo += odd[j] * std::sin(k * sp.theta()[j]);
      }
      EXPECT_NEAR(fe, std::cos(k * t), 1e-12) << "k " << k << " t " << t;
      if (k < n) {
        EXPECT_NEAR(fo, std::sin(k * t), 1e-12) << "k " << k << " t " << t;
      }
    }
    const CurvePoint p = m.At(t);
    EXPECT_NEAR(p.x.x(), 0.85 * (std::cos(t) + 0.35 * std::cos(2 * t)), 1e-13);
    EXPECT_NEAR(p.x.y(), 0.85 * std::sin(t), 1e-13);
    EXPECT_NEAR(p.dx.x(), -0.85 * (std::sin(t) + 0.7 * std::sin(2 * t)), 1e-12);
  }
}

// Volumes: sphere 4/3 pi a^3, and the parachute shape against adaptive quadrature of
// -pi int r^2 x'(t) dt (valid although x is not monotone along the contour). The gradient is
// checked against central differences of Volume().
TEST(MembraneBoundary, VolumeAndGradient) {
  const MeridianSpectral sp(32);
  EXPECT_NEAR(MembraneBoundary(SphereNodes(0.8, sp), sp).Volume(), 4.0 / 3.0 * M_PI * 0.512, 1e-13);
  const Eigen::Matrix2Xd X = Concave(sp);
  const MembraneBoundary m(X, sp);
  const double ref = testing::AdaptiveIntegral(
      [](double t) {
        const double r = 0.85 * std::sin(t), xt = -0.85 * (std::sin(t) + 0.7 * std::sin(2 * t));
        return -M_PI * r * r * xt;
      },
      {0.0, M_PI});
  EXPECT_NEAR(m.Volume(), ref, 1e-13);
  const Eigen::VectorXd g = m.VolumeGradient();
  for (int j : {0, 3, 16, 31}) {
    for (int c = 0; c < 2; ++c) {
      if (c == 1 && j == 0) continue;
      const double h = 1e-6;
      Eigen::Matrix2Xd Xp = X, Xm = X;
      Xp(c, j) += h;
      Xm(c, j) -= h;
      const double fd = (MembraneBoundary(Xp, sp).Volume() - MembraneBoundary(Xm, sp).Volume()) / (2 * h);
      EXPECT_NEAR(g[2 * j + c], fd, 1e-8) << "node " << j << " component " << c;
    }
  }
}

// A sphere translating in unbounded fluid carries the uniform traction -3U/(2a) e_x: its single
// layer at every node, poles included, is the velocity U e_x (Stokes 1851).
TEST(MembraneBoundary, TranslatingSphereVelocity) {
  for (int n : {16, 48}) {
    const MeridianSpectral sp(n);
    const MembraneBoundary m(SphereNodes(0.7, sp), sp);
    std::vector<Eigen::Vector2d> targets;
    std::vector<int> node;
    for (int j = 0; j <= n; ++j) {
      targets.push_back(m.nodes().col(j));
      node.push_back(j);
    }
    const Eigen::MatrixXd S = AssembleMembraneSingleLayer(targets, node, m, QuadratureOptions{});
    Eigen::VectorXd f = Eigen::VectorXd::Zero(2 * (n + 1));
    for (int j = 0; j <= n; ++j) f[2 * j] = -1.5 / 0.7;
    const Eigen::VectorXd u = -S * f;
    for (int j = 0; j <= n; ++j) {
      EXPECT_NEAR(u[2 * j], 1.0, 1e-9) << "node " << j;
      EXPECT_NEAR(u[2 * j + 1], 0.0, 1e-9) << "node " << j;
    }
  }
}

// The log-singular row of a node: entries of the membrane single layer at node 5 of the parachute
// shape (N = 16) against adaptive GSL quadrature (QAGP, breakpoints at the element ends) of
// (1/8 pi) int M(x_5, x(theta)) w_j(theta) |x'(theta)| dtheta, w_j the cardinal functions.
// Measured: 2.7e-11 of the largest entry on the self node's entries with the substituted self
// rule (layer_assembly.h), as with the geometric grading it replaced, and 4.3e-11 at worst, on a
// far node (the far rule's 6 points against a cardinal function); asserted: 1e-10.
TEST(MembraneBoundary, SelfRowMatchesAdaptiveQuadrature) {
  const int n = 16, node = 5;
  const MeridianSpectral sp(n);
  const Eigen::Matrix2Xd X = Concave(sp);
  const MembraneBoundary m(X, sp);
  const Eigen::Vector2d x0 = X.col(node);
  const Eigen::MatrixXd S = AssembleMembraneSingleLayer({x0}, {node}, m, QuadratureOptions{});
  std::vector<double> breaks;
  for (int e = 0; e <= n; ++e) breaks.push_back(M_PI * e / n);
  // QAGP alone misses some of the singular entries by 1e-8: breakpoints graded towards the node.
  for (double f = 0.1; f >= 1e-10; f *= 0.1) {
    breaks.push_back(M_PI * (node + f) / n);
    breaks.push_back(M_PI * (node - f) / n);
  }
  std::sort(breaks.begin(), breaks.end());
  const double scale = S.cwiseAbs().maxCoeff();
  for (int j : {0, 4, 5, 6, 12})
    for (int row = 0; row < 2; ++row)
      for (int col = 0; col < 2; ++col) {
        auto integrand = [&](double theta) {
          std::vector<double> even(n + 1), odd(n + 1);
          m.Cardinal(theta, even.data(), odd.data());
          const CurvePoint p = m.At(theta);
          return RingStokeslet(x0, p.x)(row, col) * (col == 0 ? even[j] : odd[j]) * p.dx.norm() /
                 (8.0 * M_PI);
        };
        const double ref = testing::AdaptiveIntegral(integrand, breaks, 1e-13);
        EXPECT_NEAR(S(row, 2 * j + col), ref, 1e-10 * scale)
            << "node " << j << " entry " << row << col;
      }
}

// The single layer of the normal vanishes on and off a closed surface; on the parachute shape
// the normal is a smooth field, so the spectral density makes the residual fall fast with N.
TEST(MembraneBoundary, SingleLayerOfNormalVanishes) {
  double previous = 1.0;
  for (int n : {16, 32, 64}) {
    const MeridianSpectral sp(n);
    const Eigen::Matrix2Xd X = Concave(sp);
    MembraneState s;
    ASSERT_TRUE(ComputeMembraneState(X, {SkalakLaw{1.0}, 0.8, 0.0}, sp, &s, nullptr));
    const MembraneBoundary m(X, sp);
    std::vector<Eigen::Vector2d> targets;
    std::vector<int> node;
    for (int j = 0; j <= n; ++j) {
      targets.push_back(X.col(j));
      node.push_back(j);
    }
    targets.push_back({0.1, 0.2});
    node.push_back(-1);
    targets.push_back({0.0, 1.5});
    node.push_back(-1);
    const Eigen::MatrixXd S = AssembleMembraneSingleLayer(targets, node, m, QuadratureOptions{});
    Eigen::VectorXd normal(2 * (n + 1)), axial = Eigen::VectorXd::Zero(2 * (n + 1));
    for (int j = 0; j <= n; ++j) {
      normal.segment<2>(2 * j) = s.normal.col(j);
      axial[2 * j] = 1.0;
    }
    const double residual = (S * normal).cwiseAbs().maxCoeff() / (S * axial).cwiseAbs().maxCoeff();
    std::printf("N = %d: single layer of n, relative residual %.2e\n", n, residual);
    EXPECT_LT(residual, 0.05 * previous);
    previous = residual;
  }
  EXPECT_LT(previous, 1e-9);
}

}  // namespace
}  // namespace capfit
