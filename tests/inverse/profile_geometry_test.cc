// Profile geometry (inverse/profile_geometry.h) against analytic shapes (tests/inverse/shapes.h)
// and the forward solver's steady shapes, whose volume is imposed: 4/3 pi a^3.
#include "inverse/profile_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "forward/capsule.h"
#include "inverse/contour_order.h"
#include "inverse/profile_metrics.h"
#include "tests/inverse/shapes.h"

namespace capfit {
namespace {

using test::Meridian;

double RelativeVolumeError(const Eigen::Matrix2Xd& p, double exact) {
  const VolumeResult v = MeridianVolume(p);
  EXPECT_EQ(v.status, ProfileStatus::kOk) << v.message;
  return std::abs(v.volume - exact) / exact;
}

// Observed order log2(e(n)/e(2n)) of the polyline volume, n = 64 -> 128.
double ObservedVolumeOrder(const Meridian& m) {
  return std::log2(RelativeVolumeError(m.Profile(64), m.Volume()) /
                   RelativeVolumeError(m.Profile(128), m.Volume()));
}

// File coordinates of a known half-profile (scale 250 px/R, axis at Y = 300, Y down, flow
// towards -X) come back exactly (to round-off).
TEST(ProfileGeometry, FrameTransformInvertsTheDigitisation) {
  const Eigen::Matrix2Xd p = test::Parachute().Profile(20);
  Eigen::Matrix2Xd raw(2, p.cols());
  raw.row(0) = -250.0 * p.row(0);
  raw.row(1) = (300.0 - 250.0 * p.row(1).array()).matrix();
  FrameTransform frame;
  frame.scale = 250.0;
  frame.axis_y = 300.0;
  frame.y_down = true;
  frame.flow_direction = -1;
  Eigen::Matrix2Xd out;
  std::string message;
  ASSERT_EQ(ToTubeFrame(raw, frame, &out, &message), ProfileStatus::kOk) << message;
  EXPECT_LT((out - p).cwiseAbs().maxCoeff(), 1e-13);

  frame.scale = 0.0;
  EXPECT_EQ(ToTubeFrame(raw, frame, &out, &message), ProfileStatus::kInvalidOptions);
  EXPECT_EQ(out.cols(), 0);
  frame.scale = 1.0;
  frame.flow_direction = 0;
  EXPECT_EQ(ToTubeFrame(raw, frame, &out, &message), ProfileStatus::kInvalidOptions);
}

// Sphere a = 0.8, V = 4/3 pi a^3. The polyline inscribed with n equal chords (angle h = pi/n)
// misses, per unit arc length, the circular segment (2/3 chord x sagitta = a^2 h^3/12) revolved
// about the axis (Pappus), i.e. a relative volume deficit of h^2/4 + O(h^4); measured 0.9998 and
// 0.99999 times h^2/4 at n = 64 and 256 (the O(h^4) rest), so 0.1% is the tolerance.
TEST(ProfileGeometry, SphereVolumeHasTheChordDeficit) {
  const Meridian sphere = test::Sphere(0.8);
  for (int n : {64, 256}) {
    const double h = M_PI / n;
    const VolumeResult v = MeridianVolume(sphere.Profile(n));
    ASSERT_EQ(v.status, ProfileStatus::kOk) << v.message;
    EXPECT_LT(v.volume, sphere.Volume());
    EXPECT_NEAR((sphere.Volume() - v.volume) / sphere.Volume(), h * h / 4, 1e-3 * h * h / 4);
    EXPECT_NEAR(v.radius, 0.8 * std::cbrt(1 - h * h / 4), 1e-3 * 0.8 * h * h / 12);
  }
}

// Prolate (A = 1.2, B = 0.6) and oblate (A = 0.5, B = 0.9) spheroids, V = 4/3 pi A B^2, and the
// parachute (A = 0.4, B = 0.75, g = 0.7), V = 4/3 pi A B^2 too (shapes.h derives it; x is not
// monotone along it, checked here so that the case is the one meant). Sampled uniformly in t,
// the spheroids' polylines are affine images of the sphere's inscribed polygon, so their
// relative error is the sphere's h^2/4 + O(h^4), h = pi/n; so is the parachute's, whose g term
// cancels between the segments at t and pi - t (Delta sin^2 t is odd about pi/2, the r terms
// even), but only if segments running towards +x (the rim) count with their sign. Measured
// 0.2500 h^2 at n = 512 (tolerance 0.001 h^2) and observed order 1.9998 from n = 64 to 128
// (tolerance 0.01).
TEST(ProfileGeometry, SpheroidAndParachuteVolumesConvergeAtSecondOrder) {
  const Eigen::Matrix2Xd parachute = test::Parachute().Profile(100);
  const Eigen::VectorXd dx = parachute.row(0).tail(100) - parachute.row(0).head(100);
  ASSERT_LT(dx.minCoeff(), 0.0);
  ASSERT_GT(dx.maxCoeff(), 0.0);
  for (const Meridian& m : {Meridian{1.2, 0.6, 0.0}, Meridian{0.5, 0.9, 0.0}, test::Parachute()}) {
    const double h = M_PI / 512;
    EXPECT_NEAR(RelativeVolumeError(m.Profile(512), m.Volume()), 0.25 * h * h, 1e-3 * h * h)
        << m.A << " " << m.g;
    EXPECT_NEAR(ObservedVolumeOrder(m), 2.0, 0.01) << m.A << " " << m.g;
  }
  EXPECT_NEAR(ObservedVolumeOrder(test::Sphere(0.8)), 2.0, 0.01);
}

// The volume ignores the orientation and is undefined for a self-intersecting meridian (a
// figure eight) or degenerate input, which come back as statuses.
TEST(ProfileGeometry, VolumeStatuses) {
  const Eigen::Matrix2Xd p = test::Parachute().Profile(64);
  EXPECT_NEAR(MeridianVolume(test::Reversed(p)).volume, MeridianVolume(p).volume, 1e-15);
  Eigen::Matrix2Xd eight(2, 5);
  eight << 1.0, -0.5, 0.5, -1.0, -1.0,
           0.0, 0.6, 0.6, 0.2, 0.0;
  EXPECT_FALSE(IsSimpleMeridian(eight));
  EXPECT_EQ(MeridianVolume(eight).status, ProfileStatus::kNotSimple);
  EXPECT_TRUE(IsSimpleMeridian(p));
  EXPECT_EQ(MeridianVolume(p.leftCols(2)).status, ProfileStatus::kTooFewPoints);
  Eigen::Matrix2Xd bad = p;
  bad(1, 10) = std::nan("");
  EXPECT_EQ(MeridianVolume(bad).status, ProfileStatus::kNonFinite);
  Eigen::Matrix2Xd axis = p;
  axis.row(1).setZero();
  EXPECT_EQ(MeridianVolume(axis).status, ProfileStatus::kOnAxis);
  EXPECT_EQ(MeridianVolume(Eigen::Matrix2Xd::Ones(2, 4)).status, ProfileStatus::kTooFewPoints);
}

// Largest distance from the circle of radius a of the sphere's n-interval polygon resampled
// by arc length to 1025 points.
double ResampledSphereError(int n, double a) {
  const ResampledProfile rs = ResampleByArcLength(test::Sphere(a).Profile(n), 1025);
  EXPECT_EQ(rs.status, ProfileStatus::kOk) << rs.message;
  return (rs.points.colwise().norm().array() - a).abs().maxCoeff();
}

// Arc-length resampling of the 33-point sphere (a = 0.8) to 1025 points: equal steps (measured
// spread 7e-7 of a step; tolerance 1e-5), points on the circle to the cubic spline's O(h^4)
// (measured max |r - a| 1.9e-7, observed order 4.00 from 33 to 65 points: the mirrored
// continuation keeps the poles interior; tolerances 1e-6 and 0.2), and so the volume to the
// 1025-point polyline's h^2/4 = 2.4e-6 plus 3 |r - a|/a (measured 2.7e-6; tolerance 1e-5)
// instead of the 33-point polyline's 2.4e-3.
TEST(ProfileGeometry, ResamplingFollowsTheCurve) {
  const Meridian sphere = test::Sphere(0.8);
  const ResampledProfile rs = ResampleByArcLength(sphere.Profile(32), 1025);
  ASSERT_EQ(rs.status, ProfileStatus::kOk) << rs.message;
  ASSERT_EQ(rs.points.cols(), 1025);
  EXPECT_EQ(rs.points.col(0), sphere.Profile(32).col(0));
  EXPECT_EQ(rs.points.col(1024), sphere.Profile(32).col(32));
  const Eigen::VectorXd steps = (rs.points.rightCols(1024) - rs.points.leftCols(1024)).colwise().norm();
  EXPECT_LT(steps.maxCoeff() - steps.minCoeff(), 1e-5 * steps.mean());
  EXPECT_LT(ResampledSphereError(32, 0.8), 1e-6);
  EXPECT_NEAR(std::log2(ResampledSphereError(32, 0.8) / ResampledSphereError(64, 0.8)), 4.0, 0.2);
  EXPECT_LT(RelativeVolumeError(rs.points, sphere.Volume()), 1e-5);

  EXPECT_EQ(ResampleByArcLength(sphere.Profile(32), 1).status, ProfileStatus::kInvalidOptions);
  Eigen::Matrix2Xd repeated(2, 4);
  repeated << 0, 0, 1, 1,
              0, 0, 1, 1;
  EXPECT_EQ(ResampleByArcLength(repeated, 10).status, ProfileStatus::kTooFewPoints);
}

// Unwrapped angle of the points about their centroid: monotone along the contour exactly when
// the contour is star-shaped about the centroid (and angle ordering would work).
bool StarShapedAboutCentroid(const Eigen::Matrix2Xd& p) {
  const Eigen::Vector2d c = p.rowwise().mean();
  double previous = std::atan2(p(1, 0) - c.y(), p(0, 0) - c.x()), sign = 0.0;
  for (Eigen::Index i = 1; i < p.cols(); ++i) {
    double a = std::atan2(p(1, i) - c.y(), p(0, i) - c.x());
    const double step = std::remainder(a - previous, 2 * M_PI);
    if (sign == 0.0) sign = step > 0 ? 1 : -1;
    if (step * sign < 0) return false;
    previous = a;
  }
  return true;
}

// Is a the cycle b, up to the starting point and the direction?
bool SameCycle(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  const Eigen::Index n = b.cols();
  if (a.cols() != n) return false;
  Eigen::Index start = 0;
  while (start < n && a.col(start) != b.col(0)) ++start;
  if (start == n) return false;
  for (int direction : {1, -1}) {
    bool same = true;
    for (Eigen::Index k = 0; k < n && same; ++k)
      same = a.col(((start + direction * k) % n + n) % n) == b.col(k);
    if (same) return true;
  }
  return false;
}

// Shuffled points of parachutes that are not star-shaped about their centroid (checked) come
// back in contour order: the same points in the same order (exact, they are only permuted), as
// a half-profile (the cup) and as a closed full outline (the parachute).
TEST(ProfileGeometry, OrdersShuffledParachutes) {
  const Eigen::Matrix2Xd half = test::Cup().Profile(150);
  const Eigen::Matrix2Xd parachute = test::Parachute().Profile(150);
  const Eigen::Matrix2Xd full = test::FullOutline(parachute, parachute);
  ASSERT_FALSE(StarShapedAboutCentroid(half));
  ASSERT_FALSE(StarShapedAboutCentroid(full));
  ASSERT_TRUE(StarShapedAboutCentroid(test::Sphere(0.8).Profile(150)));
  for (unsigned seed : {1u, 2u, 3u}) {
    HalfProfileOptions o;
    const HalfProfileResult r = MakeHalfProfile(test::Shuffled(half, seed), o);
    ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
    EXPECT_FALSE(r.folded);
    EXPECT_EQ(r.profile, half) << "seed " << seed;

    const Eigen::Matrix2Xd shuffled = test::Shuffled(full, seed);
    const std::vector<int> order = ContourOrder(shuffled, true);
    Eigen::Matrix2Xd ring(2, order.size());
    for (size_t k = 0; k < order.size(); ++k) ring.col(k) = shuffled.col(order[k]);
    // A closed tour is the outline up to rotation and direction.
    EXPECT_TRUE(SameCycle(ring, full)) << "seed " << seed;
  }
}

// A full outline is folded onto the mean of its halves. Sphere a = 0.8 above the axis, a(1 + eta)
// below (eta = 0.05): both halves are semicircles sampled at equal angles, so matching by
// normalised arc length matches equal angles, the halves are eta a = 0.04 apart everywhere
// (RMS = max = 0.04) and the mean is the semicircle of radius a(1 + eta/2) = 0.82, all to the
// spline's error on 129 points resampled to 200 (measured 8e-10, the O(h^4) of the resampling
// test; tolerance 1e-6).
TEST(ProfileGeometry, FoldsAnAsymmetricOutline) {
  const Eigen::Matrix2Xd upper = test::Sphere(0.8).Profile(128);
  const Eigen::Matrix2Xd lower = test::Sphere(0.84).Profile(128);
  HalfProfileOptions o;
  o.resample_points = 200;
  const HalfProfileResult r = MakeHalfProfile(test::Shuffled(test::FullOutline(upper, lower), 7), o);
  ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
  EXPECT_TRUE(r.folded);
  EXPECT_NEAR(r.fold_rms, 0.04, 1e-6);
  EXPECT_NEAR(r.fold_max, 0.04, 1e-6);
  EXPECT_EQ(r.profile.cols(), 200);
  EXPECT_GT(r.profile(0, 0), 0.0);  // front pole first
  EXPECT_LT((r.profile.colwise().norm().array() - 0.82).abs().maxCoeff(), 1e-6);
}

// The parachute outline with its lower half sampled between the upper half's points (and
// shuffled): the halves are the same curve, so they disagree by the spline error only (measured
// 7e-7 max; tolerance 1e-5), and the folded profile's volume is the analytic 4/3 pi A B^2 to
// the polyline error of 601 points (measured 1.7e-5 relative; tolerance 1e-4).
TEST(ProfileGeometry, FoldsASymmetricParachuteOutline) {
  const Meridian m = test::Parachute();
  HalfProfileOptions o;
  o.resample_points = 601;
  const HalfProfileResult r =
      MakeHalfProfile(test::Shuffled(test::FullOutline(m.Profile(150), m.Interleaved(150)), 11), o);
  ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
  EXPECT_TRUE(r.folded);
  EXPECT_LT(r.fold_max, 1e-5);
  EXPECT_EQ(r.profile.cols(), 601);
  EXPECT_LT(RelativeVolumeError(r.profile, m.Volume()), 1e-4);
}

// The parachute's full outline as an edge detector gives it at R = 100 px: 1 px between points
// (601 per half, its half arc length being 5.7 R) and 0.5 px = 0.005 R of independent Gaussian
// noise in x and in y, shuffled.
Eigen::Matrix2Xd DenseNoisyParachute(unsigned seed) {
  const Eigen::Matrix2Xd half = test::Parachute().Profile(600);
  Eigen::Matrix2Xd full = test::FullOutline(half, half);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.005);
  for (Eigen::Index k = 0; k < full.cols(); ++k) full.col(k) += Eigen::Vector2d(noise(rng), noise(rng));
  return test::Shuffled(full, seed);
}

// Largest distance of the points from the dense analytic curve.
double LargestDistanceFromTheCurve(const Eigen::Matrix2Xd& points, const Meridian& m) {
  return PointDistances(points, m.Profile(20000), 0.0).cwiseAbs().maxCoeff();
}

// Dense noisy outlines fold: ordered by their skeleton at the noise's scale (0.045 R, what the
// loader sets for sigma = 0.5 px at 100 px per R), the poles' back-and-forth crossings of the
// axis are noise, and the halves keep every measured point. Five noise seeds:
// - the mean of the halves lies within 0.0105 to 0.0142 R of the curve at worst (2 to 3 sigma;
//   the mean of two points has sigma/sqrt(2)); tolerance 0.02 R = 4 sigma;
// - its volume is 4/3 pi A B^2 to -0.36% ... +0.11%. The polyline through noisy points has a
//   volume error of its own: the r noise times the spacing, 2 pi sum r dx dr, has a standard
//   deviation of about sqrt(600) 2 (0.6)(0.01)(0.005) / 0.3 = 0.5% of V/pi per half (the halves
//   alone were measured 0.3% apart); tolerance 0.6%;
// - without the noise scale the same points are refused: the ring changes side 4 times.
TEST(ProfileGeometry, FoldsADenseNoisyOutline) {
  const Meridian m = test::Parachute();
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    const Eigen::Matrix2Xd points = DenseNoisyParachute(seed);
    HalfProfileOptions o;
    o.noise_scale = 0.045;
    const HalfProfileResult r = MakeHalfProfile(points, o);
    ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
    EXPECT_TRUE(r.folded);
    ASSERT_EQ(r.samples.cols(), points.cols()) << "every measured point kept";
    EXPECT_GE(r.samples.row(1).minCoeff(), 0.0);
    EXPECT_LT(LargestDistanceFromTheCurve(r.profile, m), 0.02) << "seed " << seed;
    EXPECT_TRUE(IsSimpleMeridian(r.profile, o.noise_scale));
    const VolumeResult v = MeridianVolume(r.profile, o.noise_scale);
    ASSERT_EQ(v.status, ProfileStatus::kOk) << v.message;
    EXPECT_LT(std::abs(v.volume / m.Volume() - 1), 0.006) << "seed " << seed;
    EXPECT_EQ(MakeHalfProfile(points).status, ProfileStatus::kBadOutline) << "seed " << seed;
  }
}

// The noise scale forgives loops at its own scale only: a contour that crosses itself at the
// capsule's scale is still not simple.
TEST(ProfileGeometry, CrossingsAtTheCapsuleScaleAreNotNoise) {
  Eigen::Matrix2Xd eight(2, 5);
  eight << 1.0, -0.5, 0.5, -1.0, -1.0,
           0.0, 0.6, 0.6, 0.2, 0.0;
  EXPECT_FALSE(IsSimpleMeridian(eight, 0.045));
  EXPECT_EQ(MeridianVolume(eight, 0.045).status, ProfileStatus::kNotSimple);
  // A loop of 0.02 R in a sphere's profile is noise at 0.045 R, a crossing without it.
  Eigen::Matrix2Xd loop = test::Sphere(0.8).Profile(200);
  loop.col(100) = loop.col(99) + Eigen::Vector2d(0.02, 0.0);
  loop.col(101) = loop.col(99) + Eigen::Vector2d(0.01, 0.01);
  loop.col(102) = loop.col(99) + Eigen::Vector2d(0.01, -0.01);
  EXPECT_FALSE(IsSimpleMeridian(loop));
  EXPECT_TRUE(IsSimpleMeridian(loop, 0.045));
}

// An outline that changes side four times (two lobes below the axis) is refused.
TEST(ProfileGeometry, RefusesAnOutlineCrossingTheAxisFourTimes) {
  Eigen::Matrix2Xd ring = test::FullOutline(test::Sphere(0.8).Profile(64), test::Sphere(0.8).Profile(64));
  ring(1, 32) = -0.8;  // the top of the upper half pulled through the axis
  HalfProfileOptions o;
  o.reorder = false;
  const HalfProfileResult r = MakeHalfProfile(ring, o);
  EXPECT_EQ(r.status, ProfileStatus::kBadOutline);
  EXPECT_NE(r.message.find("4 times"), std::string::npos) << r.message;
  o.resample_points = 1;
  EXPECT_EQ(MakeHalfProfile(ring, o).status, ProfileStatus::kInvalidOptions);
}

// Half-profiles given rear first are turned round; noise just below the axis near the poles is
// not taken for a lower half, and is clipped to r = 0.
TEST(ProfileGeometry, OrientsHalfProfilesFrontFirst) {
  Eigen::Matrix2Xd p = test::Reversed(test::Parachute().Profile(40));
  p(1, 0) = -0.01;
  HalfProfileOptions o;
  o.reorder = false;
  const HalfProfileResult r = MakeHalfProfile(p, o);
  ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
  EXPECT_FALSE(r.folded);
  EXPECT_DOUBLE_EQ(r.profile(0, 0), 0.4);
  EXPECT_EQ(r.profile(1, 40), 0.0);
}

// A gap: the sphere's outline (65-point halves, spacing 0.8 pi/64 = 0.039) with an arc of the
// upper half removed leaves one edge across it, more than gap_ratio (4) times its neighbours;
// the whole outline has none, and a half-profile's open path none either.
TEST(ProfileGeometry, ReportsTheGapOfAnIncompleteOutline) {
  const Eigen::Matrix2Xd half = test::Sphere(0.8).Profile(64);
  const Eigen::Matrix2Xd full = test::FullOutline(half, half);
  HalfProfileResult r = MakeHalfProfile(test::Shuffled(full, 3));
  ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
  EXPECT_EQ(r.gap_length, 0.0);
  EXPECT_EQ(r.gap_from, -1);
  EXPECT_EQ(MakeHalfProfile(half).gap_length, 0.0);
  // Upper-half points 20..29 removed: the edge from 19 to 30 spans 11 intervals of the 64.
  Eigen::Matrix2Xd cut(2, full.cols() - 10);
  cut << full.leftCols(20), full.rightCols(full.cols() - 30);
  r = MakeHalfProfile(cut);
  ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
  EXPECT_NEAR(r.gap_length, 2 * 0.8 * std::sin(11 * M_PI / 128), 1e-12);  // the chord
  EXPECT_EQ(std::min(r.gap_from, r.gap_to), 19);  // the points either side of the cut
  EXPECT_EQ(std::max(r.gap_from, r.gap_to), 20);
  EXPECT_NEAR(MakeHalfProfile(test::Shuffled(cut, 3)).gap_length, r.gap_length, 1e-12);
  HalfProfileOptions o;
  o.gap_ratio = 1.0;
  EXPECT_EQ(MakeHalfProfile(cut, o).status, ProfileStatus::kInvalidOptions);
}

// Three spheres a = 0.79, 0.80, 0.81 at n = 64: each polyline volume carries the same relative
// deficit, so every radius is a_i k with one k, and the spread is exact: std = 0.01 k, relative
// range = 0.02 k / (k cbrt(mean a_i^3)) = 0.02/cbrt(mean a_i^3).
TEST(ProfileGeometry, CapsuleRadiusFromTheMeanVolume) {
  std::vector<Eigen::Matrix2Xd> profiles;
  for (double a : {0.79, 0.80, 0.81}) profiles.push_back(test::Sphere(a).Profile(64));
  const CapsuleRadiusResult r = CapsuleRadius(profiles);
  ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
  const double k = r.radii[1] / 0.8;
  const double mean_cube = (std::pow(0.79, 3) + std::pow(0.8, 3) + std::pow(0.81, 3)) / 3;
  EXPECT_NEAR(r.radius, k * std::cbrt(mean_cube), 1e-14);
  EXPECT_NEAR(r.radius_std, 0.01 * k, 1e-14);
  EXPECT_NEAR(r.radius_relative_range, 0.02 / std::cbrt(mean_cube), 1e-14);
  profiles.push_back(Eigen::Matrix2Xd::Zero(2, 2));
  const CapsuleRadiusResult bad = CapsuleRadius(profiles);
  EXPECT_EQ(bad.status, ProfileStatus::kTooFewPoints);
  EXPECT_NE(bad.message.find("profile 3"), std::string::npos) << bad.message;
  EXPECT_EQ(CapsuleRadius({}).status, ProfileStatus::kTooFewPoints);
}

// Steady Skalak capsules (alpha 0.025, a/R 0.8, N = 32) at eps = 0.02 (convex rear) and 0.06
// (parachute, x not monotone), whose volume is 4/3 pi 0.8^3 to the reported volume_error
// (< 1e-10). The 33 material nodes' polyline misses O(h^2) (measured 2.4e-3 and 2.7e-3, close
// to the sphere's h^2/4 = 2.4e-3; tolerance 4e-3); the nodes resampled by arc length to 1025
// points miss 2.8e-6 and 4.0e-6 (of which the 1025-point polyline's h^2/4 is 2.4e-6: the spline
// through 33 nodes is good to ~1e-6; tolerance 1e-5). The capsule's radius from both profiles
// is then 0.8 within 1e-5/3 relative.
TEST(ProfileGeometry, ForwardSolverShapesHaveTheImposedVolume) {
  const double v0 = 4.0 / 3.0 * M_PI * std::pow(0.8, 3);
  std::vector<Eigen::Matrix2Xd> resampled;
  for (const CapsuleSolution& s : test::ForwardSolverShapes()) {
    const double eps = s.parameters.eps;
    ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
    ASSERT_LT(s.volume_error, 1e-10);
    EXPECT_LT(RelativeVolumeError(s.nodes, v0), 4e-3) << "eps " << eps;
    const ResampledProfile rs = ResampleByArcLength(s.nodes, 1025);
    ASSERT_EQ(rs.status, ProfileStatus::kOk) << rs.message;
    EXPECT_LT(RelativeVolumeError(rs.points, v0), 1e-5) << "eps " << eps;
    resampled.push_back(rs.points);
  }
  const CapsuleRadiusResult r = CapsuleRadius(resampled);
  ASSERT_EQ(r.status, ProfileStatus::kOk) << r.message;
  EXPECT_NEAR(r.radius, 0.8, 0.8 * 1e-5 / 3);
  EXPECT_LT(r.radius_relative_range, 1e-5 / 3);
}

}  // namespace
}  // namespace capfit
