#include "forward/ring_kernel.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/forward/test_util.h"

namespace capfit {
namespace {

// Reference values from the issue (convention u = 1/(8 pi mu) int M f dl), order Mxx Mxs Msx Mss.
TEST(RingStokeslet, PublishedCheckValues) {
  struct Case {
    Eigen::Vector2d field, ring;
    double M[4];
  } cases[] = {
      {{0.0, 0.9}, {0.34, 1.48}, {7.318717155712, 1.621897235971, 0.419190114411, 1.443863301365}},
      {{0.3, 0.5}, {-0.2, 0.7}, {7.164087818832, -1.759351080844, 0.397333243210, -0.190808504392}},
  };
  for (const Case& c : cases) {
    const Eigen::Matrix2d M = RingStokeslet(c.field, c.ring);
    EXPECT_NEAR(M(0, 0), c.M[0], 1e-11);
    EXPECT_NEAR(M(0, 1), c.M[1], 1e-11);
    EXPECT_NEAR(M(1, 0), c.M[2], 1e-11);
    EXPECT_NEAR(M(1, 1), c.M[3], 1e-11);
  }
}

// Independent reference: M_ab = sigma * int_0^2pi J_ij(x0 - y(phi)) e_a,i e_b,j(phi) dphi with the
// 3-D Oseen tensor J = I/r + d d/r^3, field point at azimuth 0, ring point
// y = (x, sigma cos phi, sigma sin phi), e_sigma(phi) = (0, cos phi, sin phi). Integrated
// adaptively on [0, pi] (the integrands are even in phi) with breakpoints clustered at phi = 0,
// where the integrand peaks when the field point is near the ring.
Eigen::Matrix2d OseenRingQuadrature(const Eigen::Vector2d& f, const Eigen::Vector2d& r) {
  Eigen::Matrix2d M;
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      auto integrand = [&](double phi) {
        const Eigen::Vector3d d(f.x() - r.x(), f.y() - r.y() * std::cos(phi),
                                -r.y() * std::sin(phi));
        const double dist = d.norm();
        const Eigen::Matrix3d J =
            Eigen::Matrix3d::Identity() / dist + d * d.transpose() / (dist * dist * dist);
        const Eigen::Vector3d ea = a == 0 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
        const Eigen::Vector3d eb = b == 0 ? Eigen::Vector3d(1, 0, 0)
                                          : Eigen::Vector3d(0, std::cos(phi), std::sin(phi));
        return ea.dot(J * eb);
      };
      const double gap = std::max((f - r).norm(), 1e-12);
      std::vector<double> pts{0.0};
      for (double p = gap; p < 1.0; p *= 10.0) pts.push_back(p);
      pts.push_back(M_PI);
      M(a, b) = 2.0 * r.y() * testing::AdaptiveIntegral(integrand, pts);
    }
  }
  return M;
}

TEST(RingStokeslet, MatchesAzimuthalQuadratureOfOseenTensor) {
  const Eigen::Vector2d pairs[][2] = {
      {{0.0, 0.9}, {0.34, 1.48}},     {{0.3, 0.5}, {-0.2, 0.7}},     {{1.0, 1.0}, {-2.0, 0.3}},
      {{0.0, 1e-7}, {0.2, 0.5}},      {{0.0, 0.6}, {0.3, 1e-7}},     {{0.1, 1e-6}, {0.0, 2e-6}},
      {{0.5, 0.0}, {0.2, 0.8}},       {{0.0, 0.7}, {1e-3, 0.7}},     {{0.0, 0.7}, {0.0, 0.70001}},
      {{0.2, 0.9}, {0.2 + 3e-5, 0.9 - 4e-5}}, {{-1.0, 0.05}, {-1.0, 0.0501}},
  };
  for (const auto& p : pairs) {
    const Eigen::Matrix2d M = RingStokeslet(p[0], p[1]);
    const Eigen::Matrix2d ref = OseenRingQuadrature(p[0], p[1]);
    const double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
    EXPECT_LE((M - ref).cwiseAbs().maxCoeff(), 1e-10 * scale)
        << "field " << p[0].transpose() << " ring " << p[1].transpose() << "\n"
        << M << "\nvs\n" << ref;
  }
}

// On the axis the radial velocity vanishes by symmetry (to round-off: the kernel is accurate in
// absolute, not relative, terms there), and a ring of vanishing radius carries no force:
// M -> 0 linearly in sigma.
TEST(RingStokeslet, AxisSymmetry) {
  const Eigen::Matrix2d on_axis = RingStokeslet({0.0, 0.0}, {0.4, 0.6});
  EXPECT_NEAR(on_axis(1, 0), 0.0, 1e-14);
  EXPECT_NEAR(on_axis(1, 1), 0.0, 1e-14);
  EXPECT_GT(on_axis(0, 0), 0.0);
  const Eigen::Matrix2d ring1 = RingStokeslet({0.0, 0.5}, {0.4, 1e-9});
  const Eigen::Matrix2d ring2 = RingStokeslet({0.0, 0.5}, {0.4, 2e-9});
  EXPECT_LT(ring1.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((ring2 - 2.0 * ring1).cwiseAbs().maxCoeff(), 1e-6 * ring1.cwiseAbs().maxCoeff());
}

// Near the ring the kernel is logarithmic, M_aa ~ -2 ln|x - x0| + O(1) (the 2-D Stokeslet):
// halving the distance adds 2 ln 2.
TEST(RingStokeslet, LogarithmicNearRing) {
  const Eigen::Vector2d ring(0.0, 0.8);
  const Eigen::Vector2d dir = Eigen::Vector2d(1.0, 0.0);
  const Eigen::Matrix2d a = RingStokeslet(ring + 1e-6 * dir, ring);
  const Eigen::Matrix2d b = RingStokeslet(ring + 0.5e-6 * dir, ring);
  EXPECT_NEAR(b(0, 0) - a(0, 0), 2.0 * std::log(2.0), 1e-5);
  EXPECT_NEAR(b(1, 1) - a(1, 1), 2.0 * std::log(2.0), 1e-5);
}

// Disc double layer against direct quadrature of the stress tensor T_ijk = -6 d_i d_j d_k / r^5
// (d = y - x0) with n = e_x and u = e_x: Q_a = sigma int T_x a x dphi.
TEST(DiscDoubleLayer, MatchesAzimuthalQuadratureOfStressTensor) {
  const Eigen::Vector2d pairs[][2] = {
      {{0.0, 0.9}, {0.34, 0.48}}, {{0.3, 0.5}, {-0.2, 0.7}}, {{1.0, 0.99}, {0.9, 0.95}},
      {{0.2, 1e-7}, {0.0, 0.5}},  {{0.1, 0.3}, {0.0, 0.3}},
  };
  for (const auto& p : pairs) {
    const Eigen::Vector2d Q = DiscDoubleLayer(p[0], p[1]);
    for (int a = 0; a < 2; ++a) {
      auto integrand = [&](double phi) {
        const Eigen::Vector3d d(p[1].x() - p[0].x(), p[1].y() * std::cos(phi) - p[0].y(),
                                p[1].y() * std::sin(phi));
        const double r = d.norm();
        return -6.0 * d.x() * d.x() * d[a] / std::pow(r, 5);
      };
      const double ref = 2.0 * p[1].y() * testing::AdaptiveIntegral(integrand, {0.0, 0.1, 1.0, M_PI});
      EXPECT_NEAR(Q[a], ref, 1e-10 * std::max(1.0, std::abs(ref))) << p[0].transpose();
    }
  }
}

// The batched evaluation (EvaluateRingStokeslets, the far samples of the assemblies) against
// RingStokeslet times the weight, source by source: sources near and far from the field point, on
// the axis (the series branch) and off it, in one call. Both evaluate the same expressions, the
// elliptic part to 1e-14 (Elliptic.ArraysMatchOneAtATime): 1e-13 of the largest entry.
TEST(RingStokeslet, BatchMatchesOneAtATime) {
  const Eigen::Vector2d field(0.1, 0.9);
  RingSources sources;
  sources.x = (Eigen::ArrayXd(7) << 0.34, -0.2, -2.0, 0.2, 5.0, 0.1, 0.1 + 1e-4).finished();
  sources.sigma = (Eigen::ArrayXd(7) << 1.48, 0.7, 0.3, 1e-7, 0.5, 0.0, 0.9).finished();
  sources.weight = (Eigen::ArrayXd(7) << 1.0, 0.5, 2.0, 0.1, 1.0, 0.3, 1e-3).finished();
  RingStokeslets batch;
  EvaluateRingStokeslets(field, sources, &batch);
  for (Eigen::Index i = 0; i < sources.x.size(); ++i) {
    const Eigen::Matrix2d one =
        RingStokeslet(field, Eigen::Vector2d(sources.x[i], sources.sigma[i])) * sources.weight[i];
    Eigen::Matrix2d got;
    got << batch.xx[i], batch.xs[i], batch.sx[i], batch.ss[i];
    EXPECT_LE((got - one).cwiseAbs().maxCoeff(), 1e-13 * one.cwiseAbs().maxCoeff())
        << "source " << i << "\n" << got << "\nvs\n" << one;
  }
}

}  // namespace
}  // namespace capfit
