// Validation of the tube boundary-integral solver against analytic and published results.
// Resolutions are the defaults of RigidSphereOptions / TubeOptions (the "standard" preset);
// tolerances follow from the convergence study in convergence_test.cc and docs/numerics.md.
#include <gtest/gtest.h>

#include <cmath>

#include "forward/rigid_sphere.h"
#include "forward/tube.h"
#include "forward/validation.h"

namespace capfit {
namespace {

// Sphere translating in unbounded fluid (Stokes 1851): the traction is uniform,
// f = -3 mu U/(2a) e_x, and the drag 6 pi mu a U. Uniform traction is reproduced exactly by the
// elements, so only quadrature error remains: 1e-6 is generous by orders.
TEST(TubeValidation, TranslatingSphereUnbounded) {
  const UnboundedSphereCheck c = TranslatingSphereUnbounded(16, 3);
  EXPECT_LT(c.traction_error, 1e-6);
  EXPECT_LT(c.drag_error, 1e-6);
}

// Sphere at the centre of a spherical container (Happel & Brenner 1965, 4-22): drag factor K(l),
// 7.294 at l = 0.5. With 16 elements on each sphere the error is 7e-7 (order-5 convergence,
// docs/numerics.md), within the required 1e-5.
TEST(TubeValidation, SphereInSphericalContainer) {
  EXPECT_LT(SphericalContainerDragError(0.5, 16, 3), 1e-5);
}

// Empty tube, total flow (not the disturbance): no slip on the wall, the Poiseuille profile on
// both end discs, with the discs' double layer. The wall traction must be Poiseuille's, shear
// 4 mu V/R and f_sigma = p(x) with dp/dx = -8 mu V/R^2, and the discs carry the whole drop.
TEST(TubeValidation, EmptyTubePoiseuille) {
  const PoiseuilleCheck c = EmptyTubePoiseuille(TubeOptions{});
  EXPECT_LT(c.wall_shear_error, 1e-5);
  EXPECT_NEAR(c.pressure_gradient, kPoiseuillePressureGradient, 1e-5 * 8.0);
  EXPECT_NEAR(c.disc_pressure_drop, 8.0 * c.tube_length, 1e-5 * 8.0 * c.tube_length);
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

// The disturbance decays like exp(-4.4663 x/R) (exp(-4.47 * 3) ~ 1.5e-6): moving the end discs
// from 3 R or 4 R to 6 R beyond the sphere changes U by 5e-10 and 2e-11, dp by 2e-6 and 6e-9
// (docs/numerics.md).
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
