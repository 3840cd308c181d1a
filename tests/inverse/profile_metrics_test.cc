// Profile distances (inverse/profile_metrics.h): properties every metric must have, and exact
// values for a sphere against a larger one. Shapes: tests/inverse/shapes.h.
#include "inverse/profile_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "forward/capsule.h"
#include "inverse/profile_geometry.h"
#include "tests/inverse/shapes.h"

namespace capfit {
namespace {

using test::Meridian;

const std::vector<ProfileMetric> kShapeMetrics{
    ProfileMetric::kRmsClosestPoint, ProfileMetric::kSymmetricRms, ProfileMetric::kHausdorff,
    ProfileMetric::kSymmetricDifferenceArea};

ProfileDistance Distance(const Eigen::Matrix2Xd& measured, const Eigen::Matrix2Xd& model,
                         ProfileMetric metric) {
  ProfileDistanceOptions o;
  o.metric = metric;
  const ProfileDistance d = ComputeProfileDistance(measured, model, o);
  EXPECT_EQ(d.status, ProfileStatus::kOk) << ToString(metric) << ": " << d.message;
  return d;
}

// d(M, S + dx) at a fixed dx.
double DistanceAt(const Eigen::Matrix2Xd& measured, const Eigen::Matrix2Xd& model,
                  ProfileMetric metric, double dx) {
  ProfileDistanceOptions o;
  o.metric = metric;
  o.optimise_offset = false;
  o.offset = dx;
  return ComputeProfileDistance(measured, model, o).value;
}

Eigen::Matrix2Xd Shifted(Eigen::Matrix2Xd p, double dx) {
  p.row(0).array() += dx;
  return p;
}

// A curve against itself: every metric vanishes at dx = 0. Brent stops within 1e-8 of the
// optimum, where the RMS metrics grow quadratically and Hausdorff and the area linearly (slope
// <= 1 and <= Ly), so 1e-7 bounds the value and the offset.
TEST(ProfileMetrics, IdenticalCurvesAreAtZeroDistance) {
  const Eigen::Matrix2Xd p = Shifted(test::Parachute().Profile(100), 0.3);
  for (ProfileMetric m : kShapeMetrics) {
    const ProfileDistance d = Distance(p, p, m);
    EXPECT_LT(d.value, 1e-7) << ToString(m);
    EXPECT_NEAR(d.offset, 0.0, 1e-7) << ToString(m);
  }
  EXPECT_EQ(Distance(p, p, ProfileMetric::kDescriptors).value, 0.0);
}

// The symmetric metrics do not care which profile is measured: the same value, and opposite
// offsets, to Brent's tolerance (values 1e-7 as above, offsets 1e-6 allowing for the flatter
// quadratic minima). The one-sided RMS differs (by 9.5% here), so the check can tell.
TEST(ProfileMetrics, SymmetricMetricsAreSymmetric) {
  const Eigen::Matrix2Xd a = test::Parachute().Profile(80);
  const Eigen::Matrix2Xd b = Shifted(Meridian{0.6, 0.7, 0.0}.Profile(120), -0.2);
  for (ProfileMetric m : {ProfileMetric::kSymmetricRms, ProfileMetric::kHausdorff,
                          ProfileMetric::kSymmetricDifferenceArea, ProfileMetric::kDescriptors}) {
    const ProfileDistance ab = Distance(a, b, m), ba = Distance(b, a, m);
    EXPECT_NEAR(ab.value, ba.value, 1e-7) << ToString(m);
    EXPECT_NEAR(ab.offset, -ba.offset, 1e-6) << ToString(m);
  }
  const double ab = Distance(a, b, ProfileMetric::kRmsClosestPoint).value;
  const double ba = Distance(b, a, ProfileMetric::kRmsClosestPoint).value;
  EXPECT_GT(std::abs(ab - ba), 0.05 * ab);
}

// Reversed point order (rear pole first) changes nothing but round-off.
TEST(ProfileMetrics, InsensitiveToPointOrder) {
  const Eigen::Matrix2Xd a = test::Parachute().Profile(80);
  const Eigen::Matrix2Xd b = Meridian{0.6, 0.7, 0.0}.Profile(120);
  for (ProfileMetric m : kShapeMetrics) {
    for (double dx : {-0.1, 0.0, 0.13}) {
      const double v = DistanceAt(a, b, m, dx);
      EXPECT_NEAR(DistanceAt(test::Reversed(a), b, m, dx), v, 1e-12) << ToString(m);
      EXPECT_NEAR(DistanceAt(a, test::Reversed(b), m, dx), v, 1e-12) << ToString(m);
    }
  }
  const double v = Distance(a, b, ProfileMetric::kDescriptors).value;
  EXPECT_NEAR(Distance(test::Reversed(a), test::Reversed(b), ProfileMetric::kDescriptors).value, v,
              1e-12);
}

// The measured parachute sampled at n = 50, 100, 200, 400 intervals against a fixed spheroid
// model (2000 intervals): the values converge at second order (the trapezoid rule on the
// measured points, and the polygon areas), so they are independent of the sampling up to
// O(h^2). Observed orders log2(|v_50 - v_100|/|v_100 - v_200|) and the next 2 within 0.15
// (measured 1.96-2.00).
TEST(ProfileMetrics, InsensitiveToResamplingAtSecondOrder) {
  const Eigen::Matrix2Xd model = Meridian{0.6, 0.7, 0.0}.Profile(2000);
  for (ProfileMetric m : {ProfileMetric::kRmsClosestPoint, ProfileMetric::kSymmetricRms,
                          ProfileMetric::kSymmetricDifferenceArea}) {
    std::vector<double> v;
    for (int n : {50, 100, 200, 400})
      v.push_back(DistanceAt(test::Parachute().Profile(n), model, m, 0.05));
    EXPECT_NEAR(std::log2(std::abs(v[0] - v[1]) / std::abs(v[1] - v[2])), 2.0, 0.15) << ToString(m);
    EXPECT_NEAR(std::log2(std::abs(v[1] - v[2]) / std::abs(v[2] - v[3])), 2.0, 0.15) << ToString(m);
  }
}

// The measured parachute is the model moved by dx = 0.137 and sampled elsewhere (97 intervals
// at other parameters than the model's 400): the offset comes back to the sampling error and
// the distance is the two polylines' O(h^2) gap, h^2/8 = 7e-5 at the measured spacing h = 0.024
// (measured offset errors 5e-6 to 7e-5; values 4e-6 (RMS), 5e-5 (symmetric RMS), 1e-4 (area,
// R^2), 2.2e-4 (Hausdorff, the sagitta at the rim's tight bend); tolerance 5e-4 for both).
TEST(ProfileMetrics, RecoversAKnownOffset) {
  const Meridian m = test::Parachute();
  const Eigen::Matrix2Xd model = m.Profile(400);
  const Eigen::Matrix2Xd measured = Shifted(m.Interleaved(97), 0.137);
  for (ProfileMetric metric : kShapeMetrics) {
    const ProfileDistance d = Distance(measured, model, metric);
    EXPECT_NEAR(d.offset, 0.137, 5e-4) << ToString(metric);
    EXPECT_LT(d.value, 5e-4) << ToString(metric);
  }
}

// Brent's result against a scan of d(dx) at 2001 offsets over the search range (spacing 5e-4):
// the parachute against a sphere of radius 0.7, whose best offset is not the extent alignment
// dx0 (checked: more than 10 spacings away; measured 0.009 to 0.15). The optimum is at least as good as the best scanned value and
// within one spacing of it.
TEST(ProfileMetrics, OffsetIsTheMinimumOfAScan) {
  const Eigen::Matrix2Xd measured = test::Parachute().Profile(120);
  const Eigen::Matrix2Xd model = test::Sphere(0.7).Profile(150);
  const double dx0 = 0.5 * (measured.row(0).maxCoeff() + measured.row(0).minCoeff());
  for (ProfileMetric m : kShapeMetrics) {
    double best = 1e300, best_dx = 0.0;
    for (int k = 0; k <= 2000; ++k) {
      const double dx = dx0 - 0.5 + k * 5e-4, v = DistanceAt(measured, model, m, dx);
      if (v < best) best = v, best_dx = dx;
    }
    const ProfileDistance d = Distance(measured, model, m);
    EXPECT_GT(std::abs(d.offset - dx0), 5e-3) << ToString(m);
    EXPECT_LE(d.value, best + 1e-12) << ToString(m);
    EXPECT_NEAR(d.offset, best_dx, 5e-4) << ToString(m);
  }
}

// Sphere a = 0.8 (model) and a + d = 0.85 (measured), both with n equal chords (angle h = pi/n).
// Continuum: the closest-point distance is d everywhere (radial), so RMS = symmetric RMS =
// Hausdorff = d, and the regions' symmetric difference is the half annulus pi/2 ((a + d)^2 - a^2).
// The polygons, at dx = 0, exactly: an outer vertex is d from the inner polygon (which lies in
// the inner disc); an inner vertex is d cos(h/2) from the outer chords; so RMS = Hausdorff = d
// and symmetric RMS = d sqrt((1 + cos^2(h/2))/2); the polygons nest, so the area is
// |B| - |A| = n/2 sin h ((a + d)^2 - a^2). All to round-off (1e-12). Optimised over dx the
// values stay within the polygons' O(h^2) of the continuum (the sagitta (a + d) h^2/8 bounds
// it), symmetric RMS converging at observed order 2.000 (tolerance 0.05); the RMS metrics' f(dx)
// is even with a ripple of period ~ one spacing, so the optimal |dx| is a small fraction of a
// spacing (measured 0.013 for the symmetric RMS, 0 for the others; tolerance 0.1), and the area
// is flat over the nested offsets |dx| <= d.
TEST(ProfileMetrics, SphereAgainstALargerSphere) {
  const double a = 0.8, d = 0.05;
  std::vector<double> symmetric_error;
  for (int n : {64, 128, 256}) {
    const double h = M_PI / n, sag = (a + d) * h * h / 8;
    const Eigen::Matrix2Xd model = test::Sphere(a).Profile(n);
    const Eigen::Matrix2Xd measured = test::Sphere(a + d).Profile(n);
    const double symmetric = d * std::sqrt((1 + std::pow(std::cos(h / 2), 2)) / 2);
    const double area = 0.5 * n * std::sin(h) * (std::pow(a + d, 2) - a * a);
    EXPECT_NEAR(DistanceAt(measured, model, ProfileMetric::kRmsClosestPoint, 0.0), d, 1e-12);
    EXPECT_NEAR(DistanceAt(measured, model, ProfileMetric::kHausdorff, 0.0), d, 1e-12);
    EXPECT_NEAR(DistanceAt(measured, model, ProfileMetric::kSymmetricRms, 0.0), symmetric, 1e-12);
    EXPECT_NEAR(DistanceAt(measured, model, ProfileMetric::kSymmetricDifferenceArea, 0.0), area,
                1e-12);
    for (ProfileMetric m : {ProfileMetric::kRmsClosestPoint, ProfileMetric::kSymmetricRms,
                            ProfileMetric::kHausdorff}) {
      const ProfileDistance r = Distance(measured, model, m);
      EXPECT_NEAR(r.value, d, sag) << ToString(m) << " n " << n;
      EXPECT_LT(std::abs(r.offset), 0.1 * a * h) << ToString(m) << " n " << n;
    }
    symmetric_error.push_back(d - Distance(measured, model, ProfileMetric::kSymmetricRms).value);
    const ProfileDistance r = Distance(measured, model, ProfileMetric::kSymmetricDifferenceArea);
    EXPECT_NEAR(r.value, area, 1e-12) << n;
    EXPECT_NEAR(r.value, M_PI / 2 * (std::pow(a + d, 2) - a * a), sag) << n;
    EXPECT_LE(std::abs(r.offset), d + 1e-9) << n;
  }
  EXPECT_NEAR(std::log2(symmetric_error[0] / symmetric_error[1]), 2.0, 0.05);
  EXPECT_NEAR(std::log2(symmetric_error[1] / symmetric_error[2]), 2.0, 0.05);
}

// Descriptors of the analytic parachute (shapes.h): Lfr = 2A, Ly = 2B exactly (sampled points),
// Lx = A + g + A^2/(4g) to the sampling of the rim (measured 5e-7; tolerance 1e-5, h^2 at 400
// intervals), Cr = (A - 2g)/B^2 = -1.778 to the fit's truncation, O(window^4) from the r^6 term
// (measured 4e-4 relative; tolerance 1e-3). The sphere gives Cr = 1/a (measured 9e-4 relative,
// about the r^6 term's 1/(16 a^5) w^4 projected on r^2 for w = 0.28; tolerance 2e-3); the
// descriptor distance of spheres a and a + d is sqrt(3 (2d)^2 + (1/a - 1/(a + d))^2) with unit
// weights (measured 1.4e-4 relative; tolerance 2e-3).
TEST(ProfileMetrics, DescriptorsOfAnalyticShapes) {
  const Meridian m = test::Parachute();
  const ProfileDescriptors p = ComputeDescriptors(m.Profile(400));
  ASSERT_EQ(p.status, ProfileStatus::kOk) << p.message;
  EXPECT_NEAR(p.Lfr, 2 * m.A, 1e-15);
  EXPECT_NEAR(p.Ly, 2 * m.B, 1e-15);
  EXPECT_NEAR(p.Lx, m.Lx(), 1e-5);
  EXPECT_NEAR(p.Cr, m.Cr(), 1e-3 * std::abs(m.Cr()));
  EXPECT_NEAR(ComputeDescriptors(test::Reversed(m.Profile(400))).Cr, p.Cr, 1e-12);

  const double a = 0.8, d = 0.05;
  const ProfileDescriptors s = ComputeDescriptors(test::Sphere(a).Profile(200));
  ASSERT_EQ(s.status, ProfileStatus::kOk) << s.message;
  EXPECT_NEAR(s.Cr, 1 / a, 2e-3 / a);
  const double expected = std::sqrt(3 * std::pow(2 * d, 2) + std::pow(1 / a - 1 / (a + d), 2));
  EXPECT_NEAR(Distance(test::Sphere(a + d).Profile(200), test::Sphere(a).Profile(200),
                       ProfileMetric::kDescriptors).value,
              expected, 2e-3 * expected);
}

// The descriptors of the forward solver's steady shapes (Sk, alpha 0.025, a/R 0.8, N = 32) from
// the 33 nodes alone, against the solver's own (spectral) values: Lfr is a node value (1e-12);
// Ly's and the parachute's Lx's extremes lie between nodes (measured 5e-6 and 5e-4 for Ly, 0
// and 5e-4 for Lx; tolerance 2e-3); Cr from the 4-point pole fit (measured 1.3e-4 and 7.6e-3
// relative, the parachute's dimple being the coarser fit; tolerance 2e-2).
TEST(ProfileMetrics, DescriptorsOfForwardSolverShapes) {
  for (const CapsuleSolution& s : test::ForwardSolverShapes()) {
    const double eps = s.parameters.eps;
    ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
    const ProfileDescriptors d = ComputeDescriptors(s.nodes);
    ASSERT_EQ(d.status, ProfileStatus::kOk) << d.message;
    EXPECT_NEAR(d.Lfr, s.Lfr, 1e-12) << eps;
    EXPECT_NEAR(d.Ly, s.Ly, 2e-3) << eps;
    EXPECT_NEAR(d.Lx, s.Lx, 2e-3) << eps;
    EXPECT_NEAR(d.Cr, s.Cr, 2e-2 * std::abs(s.Cr)) << eps;
  }
}

// Degenerate input and options come back as statuses, never as numbers.
TEST(ProfileMetrics, Statuses) {
  const Eigen::Matrix2Xd good = test::Parachute().Profile(40);
  Eigen::Matrix2Xd nan = good;
  nan(0, 3) = std::nan("");
  Eigen::Matrix2Xd axis = good;
  axis.row(1).setZero();
  Eigen::Matrix2Xd eight(2, 5);
  eight << 1.0, -0.5, 0.5, -1.0, -1.0,
           0.0, 0.6, 0.6, 0.2, 0.0;
  ProfileDistanceOptions o;
  EXPECT_EQ(ComputeProfileDistance(nan, good, o).status, ProfileStatus::kNonFinite);
  EXPECT_EQ(ComputeProfileDistance(good, good.leftCols(2), o).status, ProfileStatus::kTooFewPoints);
  EXPECT_EQ(ComputeProfileDistance(axis, good, o).status, ProfileStatus::kOnAxis);
  EXPECT_EQ(ComputeProfileDistance(eight, good, o).status, ProfileStatus::kOk);  // curves only
  o.metric = ProfileMetric::kSymmetricDifferenceArea;
  const ProfileDistance not_simple = ComputeProfileDistance(good, eight, o);
  EXPECT_EQ(not_simple.status, ProfileStatus::kNotSimple);
  EXPECT_TRUE(std::isnan(not_simple.value));
  o.crossing_scale = -1.0;
  EXPECT_EQ(ComputeProfileDistance(good, good, o).status, ProfileStatus::kInvalidOptions);
  o.crossing_scale = 0.0;
  o.coarse_samples = 4;
  EXPECT_EQ(ComputeProfileDistance(good, good, o).status, ProfileStatus::kInvalidOptions);
  o = {};
  o.descriptors.weight_Cr = -1;
  EXPECT_EQ(ComputeProfileDistance(good, good, o).status, ProfileStatus::kInvalidOptions);
  o = {};
  o.metric = ProfileMetric::kDescriptors;
  o.descriptors.pole_fit_fraction = 0.01;  // no point but the pole in the window
  EXPECT_EQ(ComputeProfileDistance(good, good, o).status, ProfileStatus::kTooFewPoints);
  // The parachute-sphere optimum lies > 0.01 from dx0 (OffsetIsTheMinimumOfAScan): a range of
  // 0.005 cannot hold it.
  o = {};
  o.offset_range = 0.005;
  const ProfileDistance edge =
      ComputeProfileDistance(test::Parachute().Profile(120), test::Sphere(0.7).Profile(150), o);
  EXPECT_EQ(edge.status, ProfileStatus::kNotConverged);
  EXPECT_NE(edge.message.find("edge"), std::string::npos) << edge.message;
}

// The area metric for a meridian that crosses itself within its crossing scale (a noisy
// outline's loops): the integral of |w_M - w_S| is exact with the polygon's own crossings among
// the slabs' abscissae. S: the semicircle of radius 0.8 through 41 points; M: the same with its
// apex replaced by a twist 2 rho = 0.02 wide about x0 = 0.005 (off S's apex vertex at x = 0),
// A (x0 + rho, 0.8), B (x0 - rho, 0.82), C (x0 + rho, 0.82), D (x0 - rho, 0.8), whose edges AB
// and CD cross at X (x0, 0.81). M's region exceeds S's by the sliver under A and D (winding +1)
// and by the loop XBC (winding -1, area rho^2), so the integral is A(M) - A(S) + 2 rho^2, A the
// signed (shoelace) areas of the closed meridian polygons, at the model's offset 0. Without X
// among the abscissae the slab (0, x0 + rho) is summed at its mid-point, across the kink at X.
// Refused with crossing scale 0, accepted at 0.05.
TEST(ProfileMetrics, AreaCountsLoopsWithinTheCrossingScaleExactly) {
  const double rho = 0.01, x0 = 0.005;
  Eigen::Matrix2Xd circle(2, 41);
  std::vector<Eigen::Vector2d> m;
  for (int j = 0; j <= 40; ++j) {
    circle.col(j) << 0.8 * std::cos(M_PI * j / 40), 0.8 * std::sin(M_PI * j / 40);
    if (j != 20) {
      m.push_back(circle.col(j));
      continue;
    }
    for (const Eigen::Vector2d& q :
         {Eigen::Vector2d(x0 + rho, 0.8), Eigen::Vector2d(x0 - rho, 0.8 + 2 * rho),
          Eigen::Vector2d(x0 + rho, 0.8 + 2 * rho), Eigen::Vector2d(x0 - rho, 0.8)})
      m.push_back(q);
  }
  Eigen::Matrix2Xd twisted(2, m.size());
  for (size_t k = 0; k < m.size(); ++k) twisted.col(k) = m[k];
  const auto signed_area = [](const Eigen::Matrix2Xd& p) {  // closed along the axis
    double twice = 0.0;
    for (Eigen::Index i = 0; i < p.cols(); ++i) {
      const Eigen::Index k = (i + 1) % p.cols();
      twice += p(0, i) * p(1, k) - p(0, k) * p(1, i);
    }
    return 0.5 * twice;
  };
  const double expected = signed_area(twisted) - signed_area(circle) + 2 * rho * rho;
  ProfileDistanceOptions o;
  o.metric = ProfileMetric::kSymmetricDifferenceArea;
  o.optimise_offset = false;
  EXPECT_EQ(ComputeProfileDistance(twisted, circle, o).status, ProfileStatus::kNotSimple);
  o.crossing_scale = 0.05;
  const ProfileDistance d = ComputeProfileDistance(twisted, circle, o);
  ASSERT_EQ(d.status, ProfileStatus::kOk) << d.message;
  EXPECT_NEAR(d.value, expected, 1e-12);
}

// PointDistances passes over runs of segments by their bounding boxes (profile_metrics.cc): its
// distances must equal the brute-force least distance over every segment to the last bit, on a
// parachute meridian and on a random walk whose far-apart segments lie close (no ordering to
// exploit), for points on, near and far from the curve.
TEST(ProfileMetrics, PointDistancesAreTheLeastOverEverySegment) {
  std::mt19937 rng(7);
  std::normal_distribution<double> step(0.0, 0.05);
  Eigen::Matrix2Xd walk(2, 400);
  walk.col(0).setZero();
  for (Eigen::Index j = 1; j < walk.cols(); ++j)
    walk.col(j) = walk.col(j - 1) + Eigen::Vector2d(step(rng), step(rng));
  const auto brute = [](const Eigen::Vector2d& p, const Eigen::Matrix2Xd& c) {
    double d = (p - c.col(0)).norm();
    for (Eigen::Index j = 0; j + 1 < c.cols(); ++j) {
      const Eigen::Vector2d a = c.col(j), ab = c.col(j + 1) - a;
      const double l2 = ab.squaredNorm();
      const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      d = std::min(d, (a + t * ab - p).norm());
    }
    return d;
  };
  for (const Eigen::Matrix2Xd& curve : {test::Parachute().Profile(399), walk}) {
    std::uniform_int_distribution<Eigen::Index> vertex(0, curve.cols() - 1);
    Eigen::Matrix2Xd points(2, 600);
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const double scale = i < 200 ? 0.0 : i < 400 ? 1e-3 : 0.5;  // on, near, far
      points.col(i) = curve.col(vertex(rng)) + scale * Eigen::Vector2d(step(rng), step(rng)) / 0.05;
    }
    const Eigen::VectorXd d = PointDistances(points, curve, 0.0);
    for (Eigen::Index i = 0; i < points.cols(); ++i)
      ASSERT_EQ(d[i], brute(points.col(i), curve)) << "point " << i;
  }
}

}  // namespace
}  // namespace capfit
