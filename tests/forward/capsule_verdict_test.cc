// Verdicts that do not depend on the path (forward/capsule.h, docs/model.md "Verdicts"): a
// no_steady_state only where the branch folds and runs away, every failure typed, a sweep's warm
// starts giving what a solve from the sphere gives, and under-resolved shapes refined. Slow
// (label slow): standard-preset solves of parachutes and of a tube-wide capsule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "forward/capsule.h"
#include "forward/presets.h"
#include "tests/forward/capsule_test_support.h"

namespace capfit {
namespace {

using test_support::Capsule;
using test_support::Options;
using test_support::Skalak;

CapsuleSolverOptions Preset(const char* name) {
  CapsuleSolverOptions o;
  EXPECT_TRUE(ApplyPreset(name, &o, nullptr));
  return o;
}

// MR Psi = 0, alpha 4%, a/R 0.9, eps 0.2 at the standard preset (bench/verdict_paths, docs/
// accuracy.md "Verdicts by path"): at N = 48 the solve from the sphere converges at the target
// but under-resolved, and that shape, re-sampled on N = 72 nodes, does not converge there
// (iteration stagnated). The solve used to end there, stalled, while a fit's warm start from
// the neighbour alpha 4.5%, Psi 0.05 was steady. The finer solver now starts again from the last
// shape N = 48 resolved: steady from both paths (N = 96 and 72), with Lx to 1e-4 R (measured
// 5e-6 R apart; up to 8e-5 R between paths on the sample) and Cr, which depends on the node maps
// at a sharp rim, to 3% (measured 0.4%; up to 0.058 on the sample).
TEST(Verdict, UnderResolvedTargetIsRefinedFromTheLastResolvedShape) {
  const CapsuleSolverOptions o = Preset("standard");
  CapsuleParameters p;
  p.law = MooneyRivlinLaw{0.0};
  p.alpha = 0.04;
  p.size = 0.9;
  p.eps = 0.2;
  CapsuleSolver solver(o);
  const CapsuleSolution sphere = solver.Solve(p);
  ASSERT_EQ(sphere.status, SolveStatus::kSteady) << sphere.message;
  CapsuleSolverOptions fit_options = o;
  fit_options.routes.cold_fallback = false;
  CapsuleSolver fit(fit_options);
  CapsuleParameters q = p;
  q.law = MooneyRivlinLaw{0.05};
  q.alpha = 0.045;
  const CapsuleSolution neighbour = fit.Solve(q);
  ASSERT_EQ(neighbour.status, SolveStatus::kSteady) << neighbour.message;
  const CapsuleSolution warm = fit.Solve(p, neighbour);
  ASSERT_EQ(warm.status, SolveStatus::kSteady) << warm.message;
  std::printf("sphere: N %d, Lx %.6f, Cr %.4f; warm: N %d, Lx %.6f, Cr %.4f\n",
              sphere.membrane_intervals, sphere.Lx, sphere.Cr, warm.membrane_intervals, warm.Lx,
              warm.Cr);
  EXPECT_NEAR(sphere.Lx, warm.Lx, 1e-4);
  EXPECT_NEAR(sphere.Cr, warm.Cr, 0.03 * std::abs(warm.Cr));
}

// Resolution before the search from the sphere (capsule.cc): Sk C = 1, alpha 0, a/R 0.8,
// eps 0.3 at the fast preset. The parachute route (alpha 2.5% to eps 0.3, then alpha taken
// back) ends under-resolved at N = 32; refined to N = 48 it is steady. It used to be refined
// only after the continuation from the sphere had been tried as well, which stalls on the
// compressed branch: the same shape (Cr -1.14317 both ways) for 1480 operator evaluations
// against 613 now (measured). Asserted: steady at N = 48 for fewer evaluations than the
// continuation from the sphere alone costs (routes.parachute off).
TEST(Verdict, UnderResolvedParachuteIsRefinedBeforeTheSearchFromTheSphere) {
  CapsuleSolverOptions o = Preset("fast");
  const CapsuleParameters p = Skalak(0.0, 0.8, 0.3);
  const CapsuleSolution s = CapsuleSolver(o).Solve(p);
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_EQ(s.membrane_intervals, 48);
  EXPECT_LT(s.Cr, -1.0);
  o.routes.parachute = false;
  const CapsuleSolution sphere = CapsuleSolver(o).Solve(p);
  std::printf(
      "with the refined parachute: %d evaluations; the sphere's continuation alone: %d (%s)\n",
      s.operator_evaluations, sphere.operator_evaluations, ToString(sphere.status));
  EXPECT_LT(s.operator_evaluations, sphere.operator_evaluations);
}

// The issue-20 regression: Sk C = 1, alpha 1%, a/R 0.85, swept in eps with warm starts at the
// standard preset. The sweep used to report not_converged at 0.02 and 0.06 and a false fold
// (no_steady_state, "eps* = 0.0277") from 0.15 on, while solves from the sphere found steady
// parachutes (and the paper finds Skalak steady up to eps 0.6). Every point is steady, and a solve
// from the sphere gives the same shape as the sweep's warm start. The paths differ in their node
// maps, and a parachute rim's Cr at N = 48 depends on them: measured 2.0% apart at eps 0.15
// (Lx 2e-5 R; printed below; equal at 0.3). Asserted at 0.15: Lx to 1e-4 R, Cr to 3%.
TEST(Verdict, SkalakSweepIsSteadyAtEveryFlowStrength) {
  const CapsuleSolverOptions o = Preset("standard");
  CapsuleSolver sweep(o);
  CapsuleSolution previous;
  for (double eps : {0.005, 0.02, 0.06, 0.15, 0.3, 0.5}) {
    const CapsuleSolution s = sweep.Solve(Skalak(0.01, 0.85, eps), previous);
    ASSERT_EQ(s.status, SolveStatus::kSteady) << "eps " << eps << ": " << s.message;
    EXPECT_EQ(s.failure, SolveFailure::kNone);
    if (eps == 0.15) {
      const CapsuleSolution cold = CapsuleSolver(o).Solve(Skalak(0.01, 0.85, eps));
      ASSERT_EQ(cold.status, SolveStatus::kSteady) << "eps " << eps << ": " << cold.message;
      std::printf("eps %g: sweep Lx %.7f Cr %.5f (N %d), cold Lx %.7f Cr %.5f (N %d)\n", eps, s.Lx,
                  s.Cr, s.membrane_intervals, cold.Lx, cold.Cr, cold.membrane_intervals);
      EXPECT_NEAR(s.Lx, cold.Lx, 1e-4);
      EXPECT_NEAR(s.Cr, cold.Cr, 3e-2 * std::abs(cold.Cr));
    }
    previous = s;
  }
}

// The paper's unstressed capsule in weak flow (section 4.1, figure 3a: alpha 0, a/R 0.8,
// eps 0.012) is a parachute with a concave rear. Its compressed rear is stable (a growing mode
// would make it unstable; measured rate -3.1 V/R). At N = 48 both routes end under-resolved: the
// continuation from the sphere on uniform nodes (tension tail 1.6e-2) and the parachute reached
// through pre-inflation, with clustered nodes (5.8e-3, the threshold 5e-3); the refinement takes
// over from the better one and is steady at N = 72. Reference: the extra preset (N = 96),
// Cr -1.2345; measured: standard -1.2272 (N = 72), fine -1.2280 (N = 64), so 1% (the issue's
// tolerance against the fine preset).
TEST(Verdict, UnstressedCapsuleIsAParachuteInWeakFlow) {
  const CapsuleSolution s = CapsuleSolver(Preset("standard")).Solve(Skalak(0.0, 0.8, 0.012));
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_EQ(s.membrane_intervals, 72);
  EXPECT_NEAR(s.Cr, -1.2345, 0.01 * 1.2345);
  ASSERT_TRUE(std::isfinite(s.max_growth_rate));  // compressed somewhere, so checked
  EXPECT_LT(s.max_growth_rate, 0.0);
}

// Evans-Skalak with K_s = G_s (A = 1, alpha 2.5%, a/R 0.8) at eps 0.02: the branch from the sphere
// stalls near its rear inversion (eps 0.016), and lowering A from 3 at eps 0.02 fails too; A
// lowered at routes.es_eps = 0.05 reaches the parachute, whose branch continues down to 0.02.
// Reference: the fine preset (N = 64), Cr -1.2599, Lx 1.49021; measured at the standard preset
// (N = 48) Cr -1.2651 (0.4%), Lx 1.490219; asserted: 1% (the tolerance) and 1e-4 R.
TEST(Verdict, SoftAreaParachuteIsReachedFromAbove) {
  const CapsuleSolution s =
      CapsuleSolver(Preset("standard")).Solve(Capsule(EvansSkalakLaw{1.0}, 0.025, 0.8, 0.02));
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_NEAR(s.Cr, -1.2599, 0.01 * 1.2599);
  EXPECT_NEAR(s.Lx, 1.49021, 1e-4);
}

// Sk C = 5, a/R 1.0, eps 0.002 at the standard preset, against its reference (N = 96, wall
// elements of 0.0125 R): steady on the wall the film check chose, on a film at least `film` thick
// (R), Lx and Cr within the tolerances.
struct FilmCase {
  double alpha, wall_h, film, Lx, Cr, Lx_tolerance, Cr_tolerance;
};
void ExpectResolvedFilm(const FilmCase& c) {
  const CapsuleSolution s =
      CapsuleSolver(Preset("standard")).Solve(Capsule(SkalakLaw{5.0}, c.alpha, 1.0, 0.002));
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_EQ(s.wall_h, c.wall_h);
  EXPECT_GT(1.0 - 0.5 * s.Ly, c.film);
  EXPECT_NEAR(s.Lx, c.Lx, c.Lx_tolerance);
  EXPECT_NEAR(s.Cr, c.Cr, c.Cr_tolerance);
}

// A capsule that fills the tube in weak flow (Sk C = 5, alpha 15%, a/R 1.0, eps 0.002; the
// film between membrane and wall about 0.009 R) used to be no_steady_state at the standard preset:
// past a fold at eps 0.00127 the branch followed thinned the film until the membrane reached the
// wall, which counted as a runaway. A film that closes is one the elements do not resolve
// (lubrication keeps a resolved film open), so it is under-resolved, and more nodes take over
// from the last shape N = 48 resolved before the fold. The steady shape's film then asks for wall
// elements of at most 3 film thicknesses, so it is solved again on a wall of 0.025 R. Reference:
// N = 96 with wall elements of 0.0125 R (docs/accuracy.md, "The film at the wall"), Lx 2.019446,
// Cr 0.994249, film 0.0089 R; measured at the standard preset (steady at N = 72, wall h 0.025)
// 8e-5 and 2.5e-5 off, film 0.0088 (on the preset's wall of 0.1 R they were 1.3e-3 and 1.1e-3);
// what is left is N = 72's (N = 64 on that wall is 2.6e-4 off), hence 2e-4.
TEST(Verdict, AClosingFilmIsNoFold) {
  ExpectResolvedFilm({0.15, 0.025, 0.008, 2.019446, 0.994249, 2e-4, 2e-4});
}

// The same capsule with alpha 8%: at N = 48 on the standard preset's wall elements (0.1 R) it is
// steady on a film of 0.0088 R, Lx 8.4e-3 R, Cr 7.4e-3 and dp 24% off the reference, so the film
// check solves it again on 0.05 R (from the sphere: Newton from that shape stagnates) and on
// 0.025 R. Reference: N = 96 on 0.0125 R, Lx 2.029793, Cr 0.988900, film 0.01372 R; measured at
// the standard preset (N = 48, wall h 0.025) 6.1e-4 and 1.7e-4 off, film 0.01326 (the rest is
// N = 48's: N = 72 on that wall is 1e-5 off in Lx); asserted to 1e-3 and 5e-4.
TEST(Verdict, AFilmTooThinForTheWallIsSolvedAgain) {
  ExpectResolvedFilm({0.08, 0.025, 0.013, 2.029793, 0.988900, 1e-3, 5e-4});
}

// A tube-wide capsule with little pre-inflation (NH, alpha 1%, a/R 1, eps 0.02) used to be
// no_steady_state: the parachute route (pre-inflated to 2.5% and continued to eps 0.2) folds at
// eps 0.09, and that detour's fold was reported as the verdict at eps 0.02. A detour's failure is
// no verdict: the other route finds the steady shape (a convex slug, Cr > 0: measured 0.244).
TEST(Verdict, DetourFoldIsNoVerdict) {
  const CapsuleSolution s =
      CapsuleSolver(Preset("standard")).Solve(Capsule(MooneyRivlinLaw{1.0}, 0.01, 1.0, 0.02));
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_GT(s.Cr, 0.0);
}

// A warm start that fails falls back to the solve from the sphere, and that starts empty: what
// the warm start's continuation left in the solvers it used (the start's sensitivities and tube,
// a remap it rejected, a shape it handed over) does not steer it. ES A = 3, alpha 2%, a/R 0.75
// at the standard preset, as a sweep reaches eps 0.6 from its steady shape at 0.4 (N = 72): the
// warm start fails, and the fallback used to go on from N = 72's state to N = 160 and end there
// (in the coverage grid stalled after 168 s; here not_converged after 10619 operator evaluations),
// while the solve from the sphere is steady at N = 112 (4677 evaluations, 96 s). With the solvers
// emptied the fallback is that solve, node for node (measured 2026-12-23; 163 s for the test).
TEST(Verdict, FailedWarmStartFallsBackToTheSolveFromTheSphere) {
  const CapsuleSolverOptions o = Preset("standard");
  const CapsuleParameters before = Capsule(EvansSkalakLaw{3.0}, 0.02, 0.75, 0.4),
                          p = Capsule(EvansSkalakLaw{3.0}, 0.02, 0.75, 0.6);
  CapsuleSolver sweep(o);
  const CapsuleSolution start = sweep.Solve(before);
  ASSERT_EQ(start.status, SolveStatus::kSteady) << start.message;
  const CapsuleSolution warm = sweep.Solve(p, start);
  const CapsuleSolution sphere = CapsuleSolver(o).Solve(p);
  std::printf("sweep: %s, N %d, Lx %.10f, %d evaluations; sphere: %s, N %d, Lx %.10f, %d\n",
              ToString(warm.status), warm.membrane_intervals, warm.Lx, warm.operator_evaluations,
              ToString(sphere.status), sphere.membrane_intervals, sphere.Lx,
              sphere.operator_evaluations);
  ASSERT_EQ(sphere.status, SolveStatus::kSteady) << sphere.message;
  ASSERT_EQ(warm.status, SolveStatus::kSteady) << warm.message;
  // The warm start's own evaluations come first: the fallback was taken.
  EXPECT_GT(warm.operator_evaluations, sphere.operator_evaluations);
  EXPECT_EQ(warm.membrane_intervals, sphere.membrane_intervals);
  ASSERT_EQ(warm.nodes.cols(), sphere.nodes.cols());
  EXPECT_EQ((warm.nodes - sphere.nodes).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(warm.Cr, sphere.Cr);
}

// A steady, stable shape with a compressed rim on n intervals, at a reference's Lx and Cr, to the
// tolerances the two tests below justify: 2e-5 R and 0.5%.
void ExpectStableCompressedRim(const CapsuleSolution& s, int n, double Lx, double Cr) {
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_EQ(s.membrane_intervals, n);
  EXPECT_NEAR(s.Lx, Lx, 2e-5);
  EXPECT_NEAR(s.Cr, Cr, 0.005 * std::abs(Cr));
  EXPECT_LT(s.max_growth_rate, 0.0);
  EXPECT_LT(s.last_shape.min_T1, 0.0);
  std::printf("N %d, Lx %.7f, Cr %.6f, growth rate %.4g V/R, min T1 %.4f G_s, %.1f s\n",
              s.membrane_intervals, s.Lx, s.Cr, s.max_growth_rate, s.last_shape.min_T1,
              s.wall_seconds);
}

// The stiffer-bending route (CapsuleRouteOptions::bending, set by the standard preset): ES A = 3,
// alpha 2%, a/R 0.9, eps 0.4 at N = 112 alone. Its continuation in eps from the sphere stalls at
// eps 0.353 on shapes the nodes do not resolve, and the parachute route is under-resolved at eps
// 0.4, so without this route the solve ends under_resolved (measured, 48 s). With B = 1e-3 the
// compressed rim is wide enough for the nodes, and B lowered at eps 0.4 reaches 1e-5: steady and
// stable. Reference: the same path at N = 160 (`bench/bending_path --eps 0.4 --A 3 --alpha 0.02
// --size 0.9 --intervals 160`): Lx 2.723423, Cr -1.164014, growth rate -0.0101 V/R. The bench's
// path (the route's steps) at N = 112 is 1e-6 R off in Lx and 0.13% in Cr, a route with other
// steps at N = 96 9e-6 R and 0.5%, and at N = 160 2e-6 R and 0.19%: tolerances 2e-5 R and 0.5%.
TEST(Verdict, CompressedRimIsReachedThroughAStifferBendingModulus) {
  CapsuleSolverOptions o = Preset("standard");
  o.resolution.membrane_intervals = 112;
  o.resolution.max_membrane_intervals = 0;
  ASSERT_GT(o.routes.bending, 0.0);
  ExpectStableCompressedRim(CapsuleSolver(o).Solve(Capsule(EvansSkalakLaw{3.0}, 0.02, 0.9, 0.4)),
                            112, 2.723423, -1.164014);
}

// The stiffer-bending route at the whole standard preset, against another path at another N:
// Sk C = 0.3 (the softest area modulus of the grid), alpha 0, a/R 0.9, eps 0.4. Its continuations
// stall: from the sphere at eps 0.0021 on N = 48, through the parachute route at eps 0.016, where
// its shape refined to N = 112 stalls too (without the route: `stalled`, 53 s, measured
// 2026-12-24). The route, on N = 112, is steady. Reference: B lowered from 1e-3 at eps 0.4 on
// N = 160 by the public warm starts (`bench/bending_path --eps 0.4 --C 0.3 --alpha 0 --size 0.9
// --intervals 160`): Lx 2.361158, Cr -1.091525, growth rate -0.0114 V/R. This solve was measured
// 6e-6 R and 0.14% from it (N = 112: Lx 2.3611517, Cr -1.090043, growth rate -0.0113). Between
// N and paths at such compressed rims Lx differs by up to 9e-6 R and Cr by up to 0.5% (the test
// above): tolerances 2e-5 R and 0.5%.
TEST(Verdict, SoftAreaCompressedRimAgreesWithTheBendingPathAtAFinerN) {
  ExpectStableCompressedRim(
      CapsuleSolver(Preset("standard")).Solve(Capsule(SkalakLaw{0.3}, 0.0, 0.9, 0.4)), 112,
      2.361158, -1.091525);
}

// The slug branch of Sk C = 1, alpha 1%, a/R 0.85 followed from the sphere (no parachute route,
// N = 48) turns back at a fold (rear inversion), located by arclength continuation where t_eps
// changes sign: just above the last eps the continuation in eps reached (measured: last steady
// 0.015135, fold 0.015187). Beyond it the branch needs more nodes than N before it runs away or
// turns again, so the fold is no verdict: not_converged, with the fold's eps reported. (At N = 64
// the continuation's shapes pass the resolution limit before the fold, at eps 0.01504: the rear
// inversion is sharp, docs/model.md.)
TEST(Verdict, SlugFoldIsLocatedButNoVerdict) {
  CapsuleSolverOptions o = Options(48);
  o.routes.parachute = false;
  const CapsuleSolution s = CapsuleSolver(o).Solve(Skalak(0.01, 0.85, 0.05));
  std::printf("fold at eps %.7f, last steady eps %.7f (%s), growth rate there %.6g V/R\n",
              s.fold_eps, s.eps, ToString(s.failure), s.last_shape.growth_rate);
  EXPECT_EQ(s.status, SolveStatus::kNotConverged) << s.message;
  EXPECT_NE(s.failure, SolveFailure::kFold) << s.message;
  ASSERT_TRUE(std::isfinite(s.fold_eps)) << s.message;
  EXPECT_GT(s.fold_eps, 0.015);
  EXPECT_LT(s.fold_eps, 0.0155);
  // The evidence: where the continuation in eps stalled, the growth rate from the full Jacobian
  // the arclength continuation measured there. The slug approaching this fold is unstable: the
  // stability check of the slug converged at that eps to the velocity tolerance (the
  // continuation's shape is converged to 1e-5 V only) gives +6.4627 V/R against the evidence's
  // +6.4604, 3.6e-4 apart (+6.41 at eps 0.01513, +4.81 at 0.0148; measured 2026-12-23).
  const ShapeEvidence& e = s.last_shape;
  ASSERT_TRUE(std::isfinite(e.growth_rate)) << s.message;
  const CapsuleSolution there = CapsuleSolver(o).Solve(Skalak(0.01, 0.85, e.eps));
  std::printf("at eps %.7f: %s, growth rate %.6g V/R\n", e.eps, ToString(there.failure),
              there.max_growth_rate);
  EXPECT_EQ(there.failure, SolveFailure::kUnstable) << there.message;
  EXPECT_NEAR(e.growth_rate, there.max_growth_rate, 1e-3 * std::abs(there.max_growth_rate));
}

}  // namespace
}  // namespace capfit
