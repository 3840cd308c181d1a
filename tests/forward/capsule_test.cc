// The steady capsule solver (capsule.h) against the rigid limit, exact limits, its own
// convergence, and the qualitative findings of Lefebvre & Barthes-Biesel (2007). Most cases use
// N = 32 (the fast preset): descriptors other than the rear curvature are converged to about
// 1e-4 there (docs/accuracy.md). The large-deformation, extreme-parameter and path cases, which
// take tens of seconds each, are in capsule_extremes_test.cc (label slow, docs/testing.md).
#include "forward/capsule.h"
#include "forward/presets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "forward/rigid_sphere.h"
#include "tests/forward/capsule_test_support.h"

namespace capfit {
namespace {

using test_support::Capsule;
using test_support::Options;
using test_support::Skalak;
using test_support::SolveSteady;

// eps -> 0: the membrane is infinitely stiff and the capsule a rigid sphere: U and dp within
// 0.5% of the rigid-sphere solver (measured 1e-7 and 1e-6 at eps = 1e-4).
TEST(Capsule, SmallEpsIsRigidSphere) {
  const CapsuleSolution s = SolveSteady(Skalak(0.025, 0.8, 1e-4));
  RigidSphereOptions ro;
  ro.size = 0.8;
  const RigidSphereResult r = SolveRigidSphereInTube(ro);
  EXPECT_NEAR(s.U, r.U, 5e-3 * r.U);
  EXPECT_NEAR(s.dp, r.dp, 5e-3 * r.dp);
  EXPECT_NEAR(s.Lx, 1.6, 1e-3);
  EXPECT_NEAR(s.Cr, 1.25, 1e-2);
}

// eps = 0 is the inflated sphere exactly: the computed membrane state has T = T0(alpha) =
// (l^2 - 1) + l^2 (l^4 - 1) (Sk C = 1, l = 1 + alpha) and C = 1/a at the poles, and the volume
// is 4/3 pi a^3; U is the rigid sphere's.
TEST(Capsule, ZeroEpsIsInflatedSphere) {
  const CapsuleSolution s = SolveSteady(Skalak(0.05, 0.7, 0.0));
  const double l = 1.05, T0 = (l * l - 1) + l * l * (std::pow(l, 4) - 1);
  EXPECT_NEAR(s.Lx, 1.4, 1e-14);
  EXPECT_NEAR(s.Cr, 1.0 / 0.7, 1e-10);
  EXPECT_NEAR(s.Cf, 1.0 / 0.7, 1e-10);
  EXPECT_NEAR(s.T1max, T0, 1e-12);
  EXPECT_NEAR(s.T1r, T0, 1e-12);
  EXPECT_NEAR(s.lambda1_max, l, 1e-12);
  for (int i = 0; i < s.nodes.cols(); ++i) EXPECT_NEAR(s.nodes.col(i).norm(), 0.7, 1e-15);
  RigidSphereOptions ro;
  ro.size = 0.7;
  EXPECT_NEAR(s.U, SolveRigidSphereInTube(ro).U, 1e-6);
}

// The tube truncation: end gap 3 R against 5 R beyond the capsule (disturbance decay
// exp(-4.47 gap)): descriptors agree to 1e-5.
TEST(Capsule, IndependentOfTruncation) {
  CapsuleSolverOptions o = Options();
  o.tube.end_gap = 3.0;
  CapsuleSolver near_ends(o);
  o.tube.end_gap = 5.0;
  CapsuleSolver far_ends(o);
  const CapsuleParameters p = Skalak(0.025, 0.8, 0.03);
  const CapsuleSolution a = near_ends.Solve(p), b = far_ends.Solve(p);
  ASSERT_EQ(a.status, SolveStatus::kSteady);
  ASSERT_EQ(b.status, SolveStatus::kSteady);
  EXPECT_NEAR(a.Lx, b.Lx, 1e-6);
  EXPECT_NEAR(a.Cr, b.Cr, 1e-5);
  EXPECT_NEAR(a.U, b.U, 1e-5);
  EXPECT_NEAR(a.dp, b.dp, 1e-4 * b.dp);
}

// Spectral convergence with the number of membrane nodes (Sk C = 1, alpha = 2.5%, a/R = 0.8,
// eps = 0.03): against N = 64, the errors of Lx and Cr fall by more than 10x from N = 24 to 32
// and Cr keeps falling to N = 40, while Lx reaches the floor set by the solver tolerance
// (measured: Lx 8.2e-6, 1.5e-8, 5.0e-9; Cr 6.2e-3, 2.8e-4, 4.9e-5). Uniform material nodes
// (no clustering), so that N alone sets the resolution.
TEST(Capsule, SpectralConvergenceInNodes) {
  const CapsuleParameters p = Skalak(0.025, 0.8, 0.03);
  const CapsuleSolution ref = SolveSteady(p, 64, false);
  double previous_lx = 1.0, previous_cr = 1.0;
  for (int n : {24, 32, 40}) {
    const CapsuleSolution s = SolveSteady(p, n, false);
    const double elx = std::abs(s.Lx - ref.Lx), ecr = std::abs(s.Cr - ref.Cr);
    std::printf("N = %d: |dLx| = %.2e, |dCr| = %.2e\n", n, elx, ecr);
    if (n == 32) {
      EXPECT_LT(elx, previous_lx / 10.0);
      EXPECT_LT(ecr, previous_cr / 10.0);
    }
    if (n == 40) {
      EXPECT_LT(elx, 1e-7);
      EXPECT_LT(ecr, previous_cr / 2.0);
    }
    previous_lx = elx;
    previous_cr = ecr;
  }
}

// Paper, section 4.2 (a/R = 0.8, eps = 0.012): 2.5% pre-inflation prevents the curvature
// inversion (convex rear), and by eps = 0.06 the 2.5% capsule has a concave rear.
TEST(Capsule, PreInflationDelaysParachute) {
  EXPECT_GT(SolveSteady(Skalak(0.025, 0.8, 0.012)).Cr, 0.0);
  CapsuleSolution s = SolveSteady(Skalak(0.025, 0.8, 0.06), 48);
  EXPECT_LT(s.Cr, 0.0);
  EXPECT_GT(s.Lx - s.Lfr, 0.0);  // the rim reaches behind the rear pole
  // A steady result's evidence is its own shape: resolved, its tensions and curvature.
  ASSERT_TRUE(s.last_shape.valid());
  EXPECT_EQ(s.last_shape.eps, 0.06);
  EXPECT_LE(s.last_shape.tail_score, 1.0);
  EXPECT_EQ(s.last_shape.min_T1, s.membrane.T1.minCoeff());
  EXPECT_EQ(s.last_shape.max_C1, s.membrane.C1.maxCoeff());
}

// Paper, section 4.2: an unstressed capsule (alpha = 0, a/R = 0.8) has a concave rear at
// eps = 0.012. The branch from the sphere is compressed and buckles there (critical_test.cc); the
// parachute is reached along the solver's second route (CapsuleRouteOptions::parachute),
// stable and resolved. At eps = 0.012 that takes N = 64 (`capfit solve --alpha 0 --eps 0.012
// --preset fine`: Cr = -1.228); here eps = 0.05 at N = 32 (Cr = -1.239; -1.220 at N = 48).
TEST(Capsule, UnstressedCapsuleHasAConcaveRear) {
  const CapsuleSolution s = SolveSteady(Skalak(0.0, 0.8, 0.05));
  EXPECT_LT(s.Cr, -1.0);
  EXPECT_GT(s.Lx - s.Lfr, 0.0);
  EXPECT_FALSE(s.max_growth_rate > 0.0);  // NaN when no tension is compressive
}

// Paper, section 4.1: B = 0 and B = 1e-5 profiles of a Sk capsule superimpose: every material
// node within 1e-3 R.
TEST(Capsule, SmallBendingDoesNotChangeTheProfile) {
  CapsuleParameters p = Skalak(0.025, 0.8, 0.06);
  const CapsuleSolution with = SolveSteady(p);
  p.bending = 0.0;
  const CapsuleSolution without = SolveSteady(p);
  EXPECT_LT((with.nodes - without.nodes).cwiseAbs().maxCoeff(), 1e-3);
}

// Paper, section 4.4: the front tension T1f is below T1max by at most about 8%.
TEST(Capsule, FrontTensionIsNearTheMaximum) {
  for (double eps : {0.06, 0.1}) {
    const CapsuleSolution s = SolveSteady(Skalak(0.025, 0.8, eps), 48);
    std::printf("eps %.2f: T1f/T1max = %.4f\n", eps, s.T1f / s.T1max);
    EXPECT_LE(s.T1f, s.T1max + 1e-12);
    EXPECT_GE(s.T1f, 0.92 * s.T1max) << "eps " << eps;
  }
}

// Paper, section 4.4: the additional pressure drop increases with a/R and, for a given capsule,
// with the flow strength. For a given capsule (fixed G_s) Delta p is dp * eps in units of G_s/R
// (dp itself is Delta p pi R^3/(mu Q), which falls slightly as the capsule narrows).
TEST(Capsule, PressureDropGrowsWithSizeAndFlow) {
  double previous = 0.0;
  for (double size : {0.7, 0.8, 0.9}) {
    const double dp = SolveSteady(Skalak(0.025, size, 0.05)).dp;
    EXPECT_GT(dp, previous) << "a/R " << size;
    previous = dp;
  }
  previous = 0.0;
  CapsuleSolver solver(Options());
  CapsuleSolution s;
  for (double eps : {0.02, 0.04, 0.06}) {
    s = solver.Solve(Skalak(0.025, 0.8, eps), s);
    ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
    EXPECT_NEAR(s.dp_reciprocal, s.dp, 1e-4 * s.dp);
    EXPECT_GT(s.dp * eps, previous) << "eps " << eps;
    previous = s.dp * eps;
  }
}

// A solve from a neighbouring steady solution needs fewer iterations than from the sphere.
TEST(Capsule, WarmStartIsCheaper) {
  CapsuleSolver solver(Options());
  const CapsuleSolution a = solver.Solve(Skalak(0.025, 0.8, 0.05));
  ASSERT_EQ(a.status, SolveStatus::kSteady);
  const CapsuleSolution b = solver.Solve(Skalak(0.025, 0.8, 0.055), a);
  ASSERT_EQ(b.status, SolveStatus::kSteady);
  EXPECT_LT(b.iterations, a.iterations / 3);
  EXPECT_EQ(b.continuation_steps, 1);
}

// An Evans-Skalak shape with a compressed membrane, stable: every solve of it runs the stability
// check.
CapsuleParameters CompressedEvansSkalak() {
  return Capsule(EvansSkalakLaw{2.35}, 0.025, 0.83, 0.0286);
}

// A stability check next to the solver's previous one reuses that check's measured shape
// sensitivity, as a fit's forward differences ask for (capsule.cc, CheckedSensitivity). The ES
// fit of data/examples/sk_c1_a083 ends near A = 2.35, alpha 2.5%, a/R 0.83, where its eps =
// 0.0286 profile has a compressive tension and a stable shape (largest rate -1.26 V/R at N = 32).
// Solved again from it at eps (1 + 1e-4), the fit's difference step, the check costs no operator
// evaluation (a measurement costs 4N/3 = 42; 3 evaluations in all, measured), and the rate agrees
// with a fresh solver's measurement to 4.7e-5 relative (measured: about half the relative change
// of eps, from 1e-6 to 3e-3; 5e-4 asserted, the error at the reuse radius 1e-3). At eps
// (1 + 1e-2), beyond the radius, the check measures again: the rate is a fresh solver's, to
// 1e-5 relative (the two shapes agree to the velocity tolerance).
TEST(Capsule, StabilityCheckReusesANearbySensitivity) {
  CapsuleParameters p = CompressedEvansSkalak();
  CapsuleSolver solver(Options());
  const CapsuleSolution first = solver.Solve(p);
  ASSERT_EQ(first.status, SolveStatus::kSteady) << first.message;
  ASSERT_LT(first.max_growth_rate, 0.0);  // checked, so compressed, and stable
  const int measurement = 4 * 32 / 3;
  p.eps *= 1.0 + 1e-4;
  const CapsuleSolution near = solver.Solve(p, first);
  ASSERT_EQ(near.status, SolveStatus::kSteady) << near.message;
  EXPECT_LT(near.operator_evaluations, measurement);
  EXPECT_EQ(near.cost.sensitivity_evaluations, 0);
  const CapsuleSolution fresh = CapsuleSolver(Options()).Solve(p);
  ASSERT_EQ(fresh.status, SolveStatus::kSteady) << fresh.message;
  EXPECT_NEAR(near.max_growth_rate, fresh.max_growth_rate, 5e-4 * std::abs(fresh.max_growth_rate));
  p.eps *= 1.0 + 1e-2;
  const CapsuleSolution farther = solver.Solve(p, near);
  ASSERT_EQ(farther.status, SolveStatus::kSteady) << farther.message;
  EXPECT_GE(farther.operator_evaluations, measurement);
  EXPECT_GE(farther.cost.sensitivity_evaluations, measurement);
  const CapsuleSolution farther_fresh = CapsuleSolver(Options()).Solve(p);
  ASSERT_TRUE(std::isfinite(farther.max_growth_rate));  // the check ran
  EXPECT_NEAR(farther.max_growth_rate, farther_fresh.max_growth_rate,
              1e-5 * std::abs(farther_fresh.max_growth_rate));
}

// The matrix-free Newton steps (newton.krylov_from_intervals <= N) reach the steady shape the
// measured full Jacobian (the default at the presets' N) reaches, with fewer operator
// evaluations: the unstressed parachute at eps 0.05 (N = 32), whose continuation converges slowly
// on the compressed branch. Both converge to 1e-8 V on the same node map here; the descriptors
// agree to that order (1e-6 allows for the condition of the shape on the residual).
TEST(Capsule, KrylovStepsReachTheSameShape) {
  const CapsuleParameters p = Skalak(0.0, 0.8, 0.05);
  CapsuleSolverOptions o = Options();
  ASSERT_GT(o.newton.krylov_from_intervals, o.resolution.membrane_intervals);  // measured
  const CapsuleSolution measured = CapsuleSolver(o).Solve(p);
  o.newton.krylov_from_intervals = 0;
  const CapsuleSolution krylov = CapsuleSolver(o).Solve(p);
  ASSERT_EQ(measured.status, SolveStatus::kSteady) << measured.message;
  ASSERT_EQ(krylov.status, SolveStatus::kSteady) << krylov.message;
  EXPECT_NEAR(krylov.Lx, measured.Lx, 1e-6);
  EXPECT_NEAR(krylov.Cr, measured.Cr, 1e-6);
  EXPECT_NEAR(krylov.dp, measured.dp, 1e-6 * measured.dp);
  EXPECT_GT(krylov.cost.sensitivity_evaluations, 0);  // GMRES ran
  EXPECT_LT(krylov.operator_evaluations, measured.operator_evaluations);
  std::printf("evaluations: measured %d (%d sensitivity), matrix-free %d (%d); Lx %.9f %.9f\n",
              measured.operator_evaluations, measured.cost.sensitivity_evaluations,
              krylov.operator_evaluations, krylov.cost.sensitivity_evaluations, measured.Lx,
              krylov.Lx);
}

// The solve's wall time by component (forward/solve_cost.h) covers the whole solve, with a share
// for each part the compressed Evans-Skalak shape above needs: mechanics, the boundary integrals,
// the tube, the Jacobian, the Newton systems and its stability check.
TEST(Capsule, CostCoversTheSolve) {
  const CapsuleSolution s = CapsuleSolver(Options()).Solve(CompressedEvansSkalak());
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  ASSERT_TRUE(std::isfinite(s.max_growth_rate));  // the check ran
  for (int c = 0; c < kSolveComponents; ++c)
    EXPECT_GT(s.cost.seconds[c], 0.0) << ToString(static_cast<SolveComponent>(c));
  // The meter runs inside the solve's clock: its total is the wall time less what precedes it
  // (argument checks) and follows it (the sums of the counters), microseconds.
  EXPECT_LE(s.cost.Total(), s.wall_seconds);
  EXPECT_GE(s.cost.Total(), 0.99 * s.wall_seconds);
  EXPECT_GT(s.cost.sensitivity_evaluations, 0);
  EXPECT_LT(s.cost.sensitivity_evaluations, s.operator_evaluations);
}

// A parachute too sharp for the nodes is reported, not printed as steady (at eps = 0.6 the
// N = 32 solution keeps more than 5e-4 of its geometry and 5e-3 of its tension spectrum in the
// top third of the modes, even with its nodes clustered at the rim).
TEST(Capsule, UnderResolvedShapeIsNotSteady) {
  CapsuleSolver solver(Options(32));
  const CapsuleSolution s = solver.Solve(Skalak(0.025, 0.8, 0.6));
  EXPECT_EQ(s.status, SolveStatus::kNotConverged);
  EXPECT_EQ(s.failure, SolveFailure::kUnderResolved);
  EXPECT_TRUE(std::isnan(s.fold_eps));
  EXPECT_EQ(s.membrane_intervals, 32);
  EXPECT_EQ(s.message.rfind("converged but under-resolved", 0), 0u) << s.message;
}

// Adaptive resolution at the fast preset (N = 32, refined up to 48): the shape N = 32 cannot
// resolve (the test above) is handed to N = 48 with its node map and is steady there.
// Reference: the extra preset (N = 96), Lx 1.9272 and Cr -1.1974 (docs/accuracy.md); measured
// at N = 48: Lx 1.92745, Cr -1.20651 (0.8%), hence 1e-3 R and 2% (the rim's Cr depends to about
// 1% on the node maps, docs/accuracy.md).
TEST(Capsule, UnderResolvedShapeIsRefined) {
  CapsuleSolverOptions o;
  ASSERT_TRUE(ApplyPreset("fast", &o, nullptr));
  ASSERT_EQ(o.resolution.max_membrane_intervals, 48);
  const CapsuleSolution s = CapsuleSolver(o).Solve(Skalak(0.025, 0.8, 0.6));
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_EQ(s.membrane_intervals, 48);
  EXPECT_EQ(s.nodes.cols(), 49);
  EXPECT_NEAR(s.Lx, 1.9272, 1e-3);
  EXPECT_NEAR(s.Cr, -1.1974, 0.02 * 1.1974);
}

// Clustered material nodes resolve a parachute's rim that uniform ones cannot (Sk C = 1,
// alpha = 2.5%, a/R = 0.8, eps = 0.12). Reference: uniform N = 96 (Lx 1.5911947, Cr -0.958779,
// dp 6.833568); clustered N = 48 agrees with it to 2e-6 in Lx and 3e-4 in Cr, clustered N = 32
// to 3e-5 and 1.7e-3 (measured), hence the tolerances, about 3 times those. The node maps follow
// the continuation's steps: since its intermediate points' volume tolerance changed
// (docs/model.md), N = 32 agrees to 1e-6 and 9e-4, N = 48 to 1e-6 and 3e-4; the tolerances are
// kept for the path dependence the old maps showed.
TEST(Capsule, ClusteredNodesResolveTheRim) {
  const CapsuleParameters p = Skalak(0.025, 0.8, 0.12);
  CapsuleSolver uniform(Options(32, false));
  const CapsuleSolution u = uniform.Solve(p);
  EXPECT_EQ(u.status, SolveStatus::kNotConverged);
  EXPECT_EQ(u.message.rfind("converged but under-resolved", 0), 0u) << u.message;
  const CapsuleSolution s = SolveSteady(p);
  EXPECT_GT(s.map.strength, 0.0);
  EXPECT_GT(s.map.MaterialAngle(s.map.center), M_PI / 2);  // behind the equator: the rim
  EXPECT_NEAR(s.Lx, 1.5911947, 1e-4);
  EXPECT_NEAR(s.Cr, -0.958779, 5e-3);
  EXPECT_NEAR(s.dp, 6.833568, 1e-4);
}

// A solve from the sphere in a reused solver is the fresh solver's, node for node: earlier
// solves leave no measured sensitivity, stability check or lengthened tube behind (the critical
// search's cold solves past a buckling onset, where two equilibria lie close together, found
// either one, depending on the solves before).
TEST(Capsule, SolveFromTheSphereForgetsEarlierSolves) {
  const CapsuleParameters p = Skalak(0.025, 0.8, 0.03);
  CapsuleSolver fresh(Options()), reused(Options());
  const CapsuleSolution a = fresh.Solve(p);
  ASSERT_EQ(reused.Solve(Skalak(0.1, 0.8, 0.1)).status, SolveStatus::kSteady);
  const CapsuleSolution b = reused.Solve(p);
  ASSERT_EQ(a.status, SolveStatus::kSteady) << a.message;
  ASSERT_EQ(b.status, SolveStatus::kSteady) << b.message;
  EXPECT_EQ(a.operator_evaluations, b.operator_evaluations);
  EXPECT_EQ((a.nodes - b.nodes).cwiseAbs().maxCoeff(), 0.0);
  // Nor the last stability check: two compressed slugs (alpha 0) 1e-4 apart in eps, inside the
  // check's reuse radius (1e-3).
  const CapsuleParameters c = Skalak(0.0, 0.8, 0.00125);
  CapsuleParameters c_near = c;
  c_near.eps *= 1.0 + 1e-4;
  CapsuleSolver fresh_c(Options()), reused_c(Options());
  ASSERT_EQ(reused_c.Solve(c).status, SolveStatus::kSteady);
  const CapsuleSolution d = fresh_c.Solve(c_near), e = reused_c.Solve(c_near);
  ASSERT_EQ(d.status, SolveStatus::kSteady) << d.message;
  ASSERT_TRUE(std::isfinite(d.max_growth_rate));
  EXPECT_EQ(d.max_growth_rate, e.max_growth_rate);
}

// A warm start depends on its start only (CapsuleWarmState): from the same steady solution, a
// solver that has solved other capsules in between, and a fresh one, reach the same shape node
// for node with the same operator evaluations. The start's state is used: from the start
// stripped of it (its Broyden-corrected sensitivity) Newton takes other steps to the same shape.
// And a state from another tube discretisation is ignored (the same solve as from the stripped
// start).
TEST(Capsule, WarmStartDependsOnItsStartOnly) {
  CapsuleSolver first(Options());
  const CapsuleSolution a = first.Solve(Skalak(0.025, 0.8, 0.05));
  ASSERT_EQ(a.status, SolveStatus::kSteady) << a.message;
  ASSERT_NE(a.warm, nullptr);
  const CapsuleParameters p = Skalak(0.025, 0.8, 0.055);
  ASSERT_EQ(first.Solve(Skalak(0.1, 0.8, 0.1)).status, SolveStatus::kSteady);
  const CapsuleSolution reused = first.Solve(p, a);
  CapsuleSolver other(Options());
  const CapsuleSolution fresh = other.Solve(p, a);
  ASSERT_EQ(reused.status, SolveStatus::kSteady) << reused.message;
  ASSERT_EQ(fresh.status, SolveStatus::kSteady) << fresh.message;
  EXPECT_EQ(reused.operator_evaluations, fresh.operator_evaluations);
  EXPECT_EQ((reused.nodes - fresh.nodes).cwiseAbs().maxCoeff(), 0.0);

  CapsuleSolution stripped = a;
  stripped.warm.reset();
  const CapsuleSolution cold_state = CapsuleSolver(Options()).Solve(p, stripped);
  ASSERT_EQ(cold_state.status, SolveStatus::kSteady) << cold_state.message;
  // Both converged to the velocity tolerance 1e-8 V: the same shape to about that level, by
  // other iterates.
  const double moved = (cold_state.nodes - fresh.nodes).cwiseAbs().maxCoeff();
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 1e-6);

  CapsuleSolverOptions coarse_wall = Options();
  coarse_wall.tube.wall_h *= 2.0;
  CapsuleSolver coarse(coarse_wall);
  const CapsuleSolution other_tube = coarse.Solve(p, a), other_tube_stripped =
                                                            coarse.Solve(p, stripped);
  ASSERT_EQ(other_tube.status, SolveStatus::kSteady) << other_tube.message;
  EXPECT_EQ(other_tube.operator_evaluations, other_tube_stripped.operator_evaluations);
  EXPECT_EQ((other_tube.nodes - other_tube_stripped.nodes).cwiseAbs().maxCoeff(), 0.0);
}

// Without pre-inflation the rear is compressed (paper section 4.1): at a/R = 0.8, eps = 0.005 the
// iteration converges to a convex-rear equilibrium with negative rear tension, whose linearised
// shape dynamics has growing modes (largest rate measured 17.9 V/R at N = 32), while the
// pre-inflated shapes of the other tests have all rates negative. It is reported, not printed as
// steady.
TEST(Capsule, UnstableCompressedEquilibriumIsNotSteady) {
  CapsuleSolverOptions o = Options();
  o.routes.parachute = false;  // the check itself, not the second route
  CapsuleSolver solver(o);
  const CapsuleSolution s = solver.Solve(Skalak(0.0, 0.8, 0.005));
  EXPECT_EQ(s.status, SolveStatus::kNotConverged);
  EXPECT_EQ(s.failure, SolveFailure::kUnstable);
  EXPECT_NE(s.message.find("unstable"), std::string::npos) << s.message;
  EXPECT_GT(s.max_growth_rate, 0.0);
}

// The film at the wall (CapsuleResolutionOptions::min_wall_h, max_wall_to_film): Sk C = 5,
// alpha 15%, a/R 1.0, eps 0.002 runs on a film of about 0.008 R (docs/accuracy.md, "The film at
// the wall"). At the fast preset (wall 0.2 R, refined down to 0.1, at most 6 film thicknesses) no
// wall it allows resolves it: under-resolved, typed, on the finest wall tried. Allowed down to
// 0.025 R at 3 film thicknesses, the shape is solved again on 0.025 and steady there, and a warm
// start from it keeps that wall (its tube factorisation and sensitivity). A capsule far from the
// wall keeps the preset's.
TEST(Capsule, ThinFilmAtTheWallRefinesTheWall) {
  CapsuleSolverOptions o;
  ASSERT_TRUE(ApplyPreset("fast", &o, nullptr));
  const CapsuleParameters p = Capsule(SkalakLaw{5.0}, 0.15, 1.0, 0.002);
  const CapsuleSolution fast = CapsuleSolver(o).Solve(p);
  EXPECT_EQ(fast.status, SolveStatus::kNotConverged);
  EXPECT_EQ(fast.failure, SolveFailure::kUnderResolved) << fast.message;
  EXPECT_EQ(fast.wall_h, 0.1);
  EXPECT_NE(fast.message.find("film at the wall"), std::string::npos) << fast.message;

  o.resolution.min_wall_h = 0.025;
  o.resolution.max_wall_to_film = 3.0;
  CapsuleSolver solver(o);
  const CapsuleSolution s = solver.Solve(p);
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_EQ(s.wall_h, 0.025);
  EXPECT_LE(s.wall_h, 3.0 * (1.0 - 0.5 * s.Ly));
  CapsuleParameters next = p;
  next.eps = 0.0022;
  const CapsuleSolution warm = solver.Solve(next, s);
  ASSERT_EQ(warm.status, SolveStatus::kSteady) << warm.message;
  EXPECT_EQ(warm.wall_h, 0.025);

  const CapsuleSolution narrow = solver.Solve(Skalak(0.025, 0.8, 0.03));
  ASSERT_EQ(narrow.status, SolveStatus::kSteady) << narrow.message;
  EXPECT_EQ(narrow.wall_h, 0.2);
}

TEST(Capsule, RejectsParametersOutOfRange) {
  CapsuleSolver solver(Options());
  for (CapsuleParameters p : {Skalak(-0.01, 0.8, 0.1), Skalak(0.0, 0.8, -1.0), Skalak(0.0, 1.2, 0.1)}) {
    const CapsuleSolution s = solver.Solve(p);
    EXPECT_EQ(s.status, SolveStatus::kNotConverged);
    EXPECT_EQ(s.failure, SolveFailure::kInvalidInput);
    EXPECT_FALSE(s.message.empty());
  }
  CapsuleParameters p = Skalak(0.0, 0.8, 0.1);
  for (MembraneLaw law : {MembraneLaw(SkalakLaw{-1.0}), MembraneLaw(EvansSkalakLaw{0.0}),
                          MembraneLaw(MooneyRivlinLaw{1.5})}) {
    p.law = law;
    EXPECT_EQ(solver.Solve(p).status, SolveStatus::kNotConverged);
  }
}

}  // namespace
}  // namespace capfit
