// Validation of the tube boundary-integral solver against analytic and published results.
// Resolutions are the defaults of RigidSphereOptions / TubeOptions (the "standard" preset);
// tolerances follow from the convergence study in convergence_test.cc and docs/numerics.md.
#include <gtest/gtest.h>

#include <cmath>

#include "forward/rigid_sphere.h"
#include "forward/tube.h"
#include "tests/forward/test_util.h"

namespace capfit {
namespace {

using testing::AxialForce;
using testing::SolveDirichlet;
using testing::UniformAxial;

// Sphere translating with U in unbounded fluid (Stokes 1851): the traction is uniform,
// f = -3 mu U/(2a) e_x, and the drag 6 pi mu a U. Uniform traction is reproduced exactly by the
// elements, so only quadrature error remains: 1e-6 is generous by two orders.
TEST(TubeValidation, TranslatingSphereUnbounded) {
  const double a = 0.7, U = 1.3;
  const Boundary sphere = MakeSphere(a, 0.0, 16, 3);
  const Eigen::VectorXd f = SolveDirichlet({&sphere}, {UniformAxial(sphere, U)})[0];
  for (int i = 0; i < sphere.num_nodes(); ++i) {
    EXPECT_NEAR(f[2 * i], -1.5 * U / a, 1e-6 * 1.5 * U / a);
    EXPECT_NEAR(f[2 * i + 1], 0.0, 1e-6 * 1.5 * U / a);
  }
  EXPECT_NEAR(AxialForce(sphere, f), -6.0 * M_PI * a * U, 1e-6 * 6.0 * M_PI * a * U);
}

// Sphere translating at the centre of a fixed spherical container (Happel & Brenner 1965, 4-22;
// Haberman & Sayre 1958): drag = 6 pi mu a U K, K = (1 - l^5)/(1 - 9l/4 + 5l^3/2 - 9l^5/4 + l^6),
// l = a/R_container. At l = 0.5, K = 5.2... With 16 elements on each sphere the error is 7e-7
// (order-5 convergence, convergence_test.cc), within the required 1e-5.
TEST(TubeValidation, SphereInSphericalContainer) {
  const double l = 0.5;
  const Boundary inner = MakeSphere(l, 0.0, 16, 3);
  const Boundary outer = MakeSphericalContainer(1.0, 16, 3);
  const auto f = SolveDirichlet({&inner, &outer},
                                {UniformAxial(inner, 1.0), UniformAxial(outer, 0.0)});
  const double K = (1 - std::pow(l, 5)) /
                   (1 - 9 * l / 4 + 5 * std::pow(l, 3) / 2 - 9 * std::pow(l, 5) / 4 + std::pow(l, 6));
  EXPECT_NEAR(-AxialForce(inner, f[0]) / (6.0 * M_PI * l), K, 1e-5 * K);
}

// Empty tube, total flow (not the disturbance): no slip on the wall, the Poiseuille profile
// u = 2(1 - sigma^2) e_x on both end discs, and the double layer of the discs (which vanishes on
// the wall's own plane but not across the tube). The traction recovered on the wall must be the
// Poiseuille one: shear f_x = 4 mu V/R and f_sigma = p(x) with dp/dx = -8 mu V/R^2.
TEST(TubeValidation, EmptyTubePoiseuille) {
  const TubeContainer c = MakeTubeContainer(-0.5, 0.5, TubeOptions{});
  const Boundary& C = c.boundary;
  // The discs alone, as separate boundaries, for their double layer.
  std::vector<std::shared_ptr<const MeridianElement>> up, down;
  const TubeOptions o;
  for (int i = 0; i < o.disc_elements; ++i) {
    up.push_back(std::make_shared<SegmentElement>(Eigen::Vector2d(c.x_min, double(i) / o.disc_elements),
                                                  Eigen::Vector2d(c.x_min, double(i + 1) / o.disc_elements)));
    down.push_back(std::make_shared<SegmentElement>(
        Eigen::Vector2d(c.x_max, double(o.disc_elements - i) / o.disc_elements),
        Eigen::Vector2d(c.x_max, double(o.disc_elements - i - 1) / o.disc_elements)));
  }
  const std::vector<Target> targets = NodeTargets(C);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * C.num_nodes());
  for (int i = 0; i < C.num_nodes(); ++i)
    if (i < c.wall_first || i >= c.wall_end) rhs.segment<2>(2 * i) = 0.5 * PoiseuilleVelocity(C.node(i).x);
  for (const auto& els : {up, down}) {
    const Boundary disc(els, o.nodes_per_element);
    Eigen::VectorXd ux(disc.num_nodes());
    for (int j = 0; j < disc.num_nodes(); ++j) ux[j] = PoiseuilleVelocity(disc.node(j).x).x();
    rhs -= AssembleDiscDoubleLayer(targets, disc) * ux;
  }
  const Eigen::VectorXd f = SolveDirichlet({&C}, {rhs})[0];
  // Wall shear, and the pressure gradient from a least-squares line through f_sigma = p(x).
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0, max_shear_error = 0;
  for (int i = c.wall_first; i < c.wall_end; ++i) {
    const double x = C.node(i).x.x(), p = f[2 * i + 1];
    max_shear_error = std::max(max_shear_error, std::abs(f[2 * i] - kPoiseuilleWallShear));
    sx += x; sy += p; sxx += x * x; sxy += x * p; n += 1;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_LT(max_shear_error, 1e-5 * kPoiseuilleWallShear);
  EXPECT_NEAR(slope, kPoiseuillePressureGradient, 1e-5 * 8.0);
  // The end discs carry the total pressure drop 8 * length (normal traction -p n).
  EXPECT_NEAR(ContainerPressureDrop(c, f), 8.0 * (c.x_max - c.x_min), 1e-5 * 8.0 * (c.x_max - c.x_min));
}

RigidSphereResult Solve(double size) {
  RigidSphereOptions o;
  o.size = size;
  RigidSphereResult r = SolveRigidSphereInTube(o);
  EXPECT_EQ(r.status, SolveStatus::kSteady) << r.message;
  return r;
}

// Haberman & Sayre (1958), free sphere on the axis: U/V0 = (1 - 2l^2/3 - 0.20217 l^5)/
// (1 - 0.75857 l^5), V0 = 2V the centreline velocity. The fit formula itself is good to about
// 0.1% for l <= 0.2 and 0.15% at l = 0.3; our solution converges to 1e-8 (convergence_test.cc).
TEST(TubeValidation, FreeSphereHabermanSayre) {
  for (auto [l, tol] : {std::pair{0.1, 1e-3}, {0.2, 1e-3}, {0.3, 1.5e-3}}) {
    const double hs = 2.0 * (1 - 2 * l * l / 3 - 0.20217 * std::pow(l, 5)) / (1 - 0.75857 * std::pow(l, 5));
    const RigidSphereResult r = Solve(l);
    EXPECT_NEAR(r.U, hs, tol * hs) << "l = " << l;
    EXPECT_NEAR(r.net_force, 0.0, 1e-10);
  }
}

// Small spheres: Delta p ~ 8 l^5 mu V0/R (Haberman & Sayre 1958), i.e. dp = 16 l^5 in units of
// mu Q/(pi R^3). The relative correction is higher order in l (measured 1.8e-5 at l = 0.1 and
// 5.5e-4 at l = 0.2), so the ratio must approach 1 as l decreases.
TEST(TubeValidation, SmallSpherePressureDrop) {
  const double r1 = Solve(0.1).dp / (16.0 * std::pow(0.1, 5));
  const double r2 = Solve(0.2).dp / (16.0 * std::pow(0.2, 5));
  EXPECT_NEAR(r1, 1.0, 1e-4);
  EXPECT_NEAR(r2, 1.0, 2e-3);
  EXPECT_LT(std::abs(r1 - 1.0), std::abs(r2 - 1.0));
}

// Near-filling spheres, lubrication: U/V -> 1 + (4/3)(1 - l) as l -> 1. The ratio
// (U/V - 1)/((4/3)(1 - l)) tends to 1 with an error O(1 - l) (1.017, 1.008, 1.003 at l = 0.9,
// 0.95, 0.98 with a resolved film).
TEST(TubeValidation, LubricationLimit) {
  double previous = 1.0;
  for (double l : {0.9, 0.95, 0.98}) {
    RigidSphereOptions o;
    o.size = l;
    o.sphere_elements = 48;
    o.tube.wall_h = 0.03;
    const RigidSphereResult r = SolveRigidSphereInTube(o);
    const double deviation = std::abs((r.U - 1.0) / (4.0 / 3.0 * (1.0 - l)) - 1.0);
    EXPECT_LT(deviation, 0.3 * (1.0 - l)) << "l = " << l;
    EXPECT_LT(deviation, previous);
    previous = deviation;
  }
}

// Reciprocal theorem: Delta p = (1/Q) int_sphere u_P . f dS must equal the pressure drop read off
// the end discs; both come from independent parts of the solution (sphere vs container traction).
TEST(TubeValidation, ReciprocalIdentity) {
  for (double l : {0.3, 0.5, 0.8}) {
    const RigidSphereResult r = Solve(l);
    EXPECT_NEAR(r.dp_reciprocal, r.dp, 1e-5 * r.dp) << "l = " << l;
  }
}

// The disturbance decays like exp(-4.4663 x/R): moving the end discs from 3 R to 6 R beyond the
// sphere changes U and dp by less than exp(-4.47 * 3) ~ 1.5e-6.
TEST(TubeValidation, IndependentOfTruncation) {
  RigidSphereOptions o;
  o.size = 0.8;
  o.tube.end_gap = 6.0;
  const RigidSphereResult far = SolveRigidSphereInTube(o);
  for (double gap : {3.0, 4.0}) {
    o.tube.end_gap = gap;
    const RigidSphereResult r = SolveRigidSphereInTube(o);
    EXPECT_NEAR(r.U, far.U, 1e-6 * far.U) << gap;
    EXPECT_NEAR(r.dp, far.dp, 1e-5 * far.dp) << gap;
  }
}

TEST(TubeValidation, RejectsSphereWiderThanTube) {
  RigidSphereOptions o;
  o.size = 1.0;
  const RigidSphereResult r = SolveRigidSphereInTube(o);
  EXPECT_EQ(r.status, SolveStatus::kNotConverged);
  EXPECT_NE(r.message.find("size"), std::string::npos);
}

}  // namespace
}  // namespace capfit
