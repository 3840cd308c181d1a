#include "forward/elliptic.h"

#include <gsl/gsl_sf_ellint.h>
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace capfit {
namespace {

// K and E against GSL's Legendre forms gsl_sf_ellint_Kcomp/Ecomp (modulus k = sqrt(m)), where
// those are accurate (away from k -> 1, where 1 - k^2 loses digits inside GSL).
TEST(Elliptic, MatchesGslLegendreForms) {
  for (double m : {1e-12, 1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const CompleteElliptic e = EvaluateCompleteElliptic(m, 1.0 - m);
    const double k = std::sqrt(m);
    EXPECT_NEAR(e.K, gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE), 1e-14 * e.K) << m;
    EXPECT_NEAR(e.E, gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE), 1e-14 * e.E) << m;
    // Definitions: D = (K - E)/m, B = (E - (1 - m) K)/m.
    if (m > 1e-3) {
      EXPECT_NEAR(e.D, (e.K - e.E) / m, 1e-12);
      EXPECT_NEAR(e.B, (e.E - (1.0 - m) * e.K) / m, 1e-12);
    }
  }
}

// Small-m limits (A&S 17.3.11-12): K = pi/2 (1 + m/4 + 9m^2/64), E = pi/2 (1 - m/4 - 3m^2/64),
// hence D -> pi/4, B -> pi/4 and DB = ((2 - m)K - 2E)/m^2 -> pi/16.
TEST(Elliptic, AxisLimits) {
  const CompleteElliptic e = EvaluateCompleteElliptic(0.0, 1.0);
  EXPECT_NEAR(e.K, M_PI_2, 1e-15);
  EXPECT_NEAR(e.E, M_PI_2, 1e-15);
  EXPECT_NEAR(e.D, M_PI_4, 1e-15);
  EXPECT_NEAR(e.B, M_PI_4, 1e-15);
  EXPECT_NEAR(e.DB, M_PI / 16.0, 1e-15);
}

// The two branches of DB agree where both are accurate: the closed form loses about
// eps * K / m^2 (< 1e-13 for m >= 0.05), the series truncation is below 1e-15 for m <= 0.3.
TEST(Elliptic, SeriesMatchesClosedFormInOverlap) {
  for (double m = 0.05; m <= 0.3; m += 0.025) {
    const CompleteElliptic e = EvaluateCompleteEllipticGsl(m, 1.0 - m);
    const double closed = ((2.0 - m) * e.K - 2.0 * e.E) / (m * m);
    EXPECT_NEAR(EllipticDBSeries(m), closed, 2e-13) << m;
  }
}

// The fast evaluation (series below m = 0.1, AGM above) against the GSL Carlson reference over
// the whole range the kernels use, including both sides of the branch switch and mc -> 1e-16
// (field point 1e-8 R from the ring): 1e-14 relative.
TEST(Elliptic, FastMatchesGslReference) {
  std::vector<std::pair<double, double>> cases;
  for (double m : {0.0, 1e-10, 1e-4, 0.01, 0.05, 0.0999999, 0.1, 0.1000001, 0.2, 0.5, 0.8, 0.95, 0.99})
    cases.push_back({m, 1.0 - m});
  for (double mc : {1e-4, 1e-8, 1e-12, 1e-16}) cases.push_back({1.0 - mc, mc});
  for (auto [m, mc] : cases) {
    const CompleteElliptic f = EvaluateCompleteElliptic(m, mc);
    const CompleteElliptic g = EvaluateCompleteEllipticGsl(m, mc);
    EXPECT_NEAR(f.K, g.K, 1e-14 * g.K) << m;
    EXPECT_NEAR(f.E, g.E, 1e-14 * g.E) << m;
    EXPECT_NEAR(f.D, g.D, 1e-14 * g.D) << m;
    EXPECT_NEAR(f.B, g.B, 1e-14 * g.B) << m;
    EXPECT_NEAR(f.DB, g.DB, 1e-13 * std::abs(g.DB)) << m;
  }
}

// Near the ring mc -> 0 with mc given exactly: K ~ ln(4/sqrt(mc)) + O(mc ln mc) (A&S 17.3.26),
// E -> 1.
TEST(Elliptic, RingLimit) {
  for (double mc : {1e-8, 1e-12, 1e-16}) {
    const CompleteElliptic e = EvaluateCompleteElliptic(1.0 - mc, mc);
    EXPECT_NEAR(e.K, std::log(4.0 / std::sqrt(mc)), 1e-6);
    EXPECT_NEAR(e.E, 1.0, 1e-6);
    EXPECT_TRUE(std::isfinite(e.DB));
  }
}

// The array evaluation (the far-field samples of a layer assembly) against the one-at-a-time one,
// entry by entry, over the parameters the kernels meet: both branches in one call, the switch at
// kEllipticSeriesBelow, and mc down to 1e-16 beside mc near 1 (where the AGM takes the most and
// the fewest steps, so that converged entries take further steps). A converged AGM step changes
// nothing at double precision, but the compiler fuses multiply-adds (FMA, CAPFIT_ARCH) in the
// scalar and the array loops differently: a few ulp apart (5 ulp seen at x86-64-v3), so 1e-14
// relative (DB, a difference over m, 1e-13).
TEST(Elliptic, ArraysMatchOneAtATime) {
  std::vector<double> ms, mcs;
  for (double m : {0.0, 1e-10, 0.03, 0.0999999, 0.1, 0.1000001, 0.3, 0.6, 0.9}) {
    ms.push_back(m);
    mcs.push_back(1.0 - m);
  }
  for (double mc : {1e-3, 1e-8, 1e-16}) {
    ms.push_back(1.0 - mc);
    mcs.push_back(mc);
  }
  const Eigen::ArrayXd m = Eigen::Map<const Eigen::ArrayXd>(ms.data(), ms.size());
  const Eigen::ArrayXd mc = Eigen::Map<const Eigen::ArrayXd>(mcs.data(), mcs.size());
  CompleteElliptics all;
  EvaluateCompleteElliptics(m, mc, &all);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const CompleteElliptic one = EvaluateCompleteElliptic(m[i], mc[i]);
    EXPECT_NEAR(all.K[i], one.K, 1e-14 * one.K) << m[i];
    EXPECT_NEAR(all.E[i], one.E, 1e-14 * one.E) << m[i];
    EXPECT_NEAR(all.D[i], one.D, 1e-14 * one.D) << m[i];
    EXPECT_NEAR(all.B[i], one.B, 1e-14 * one.B) << m[i];
    EXPECT_NEAR(all.DB[i], one.DB, 1e-13 * std::abs(one.DB)) << m[i];
  }
}

}  // namespace
}  // namespace capfit
