// The steady capsule solver (capsule.h) at the extremes of its domain and along its harder
// paths: large flow, extreme laws and pre-inflation, tube-wide and unstressed capsules, the
// direct probe against the continuation, and the explicit reference. Each case takes from a few
// seconds to two and a half minutes in Release (label slow, docs/testing.md); the quick cases
// are in capsule_test.cc.
#include "forward/capsule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "forward/presets.h"
#include "tests/forward/capsule_test_support.h"

namespace capfit {
namespace {

using test_support::Options;
using test_support::Skalak;
using test_support::SolveSteady;

// The standard preset's solve of p, which must be a steady, stable parachute (Cr < -1) that
// needed more than `coarser_than` intervals; the wall-time limit is raised so that a loaded
// machine cannot fail it.
CapsuleSolution StableParachuteAtStandardPreset(const CapsuleParameters& p, int coarser_than) {
  CapsuleSolverOptions o;
  EXPECT_TRUE(ApplyPreset("standard", &o, nullptr));
  o.max_wall_seconds = 3600.0;
  CapsuleSolution s = CapsuleSolver(o).Solve(p);
  EXPECT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_LT(s.volume_error, 1e-10);
  EXPECT_GT(s.membrane_intervals, coarser_than);
  EXPECT_LT(s.Cr, -1.0);
  EXPECT_FALSE(s.max_growth_rate > 0.0);
  return s;
}

// Paper, section 4.1: an unstressed Sk capsule (alpha = 0, a/R = 0.8) reaches a steady shape up to
// eps = 0.6. Its parachute rim (curvature about 50/R) needs more than N = 48: the standard preset
// refines from 48, to N = 72 since a node map at its strength limit is re-centred on the rim
// (measured Lx = 1.96637, Cr = -1.1987, 27 s; before, N = 96, Lx = 1.96630, Cr = -1.168; the
// extra preset, N = 96 from the start, Lx = 1.9663, Cr = -1.210, docs/accuracy.md). Lx is held to
// the extra preset's within 3e-4 R, four times the largest of those differences; Cr moves by a
// few percent with the node map at this rim, so only its sign is asserted. Not run under
// AddressSanitizer, where it takes over ten minutes (the code it runs is that of the other tests
// at N = 32 to 64).
TEST(Capsule, UnstressedCapsuleIsSteadyAtLargeFlow) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "over ten minutes under AddressSanitizer";
#endif
  const CapsuleSolution s = StableParachuteAtStandardPreset(Skalak(0.0, 0.8, 0.6), 48);
  EXPECT_NEAR(s.Lx, 1.9663, 3e-4);
  EXPECT_GT(s.Lx - s.Lfr, 0.0);
}

// A capsule as wide as the tube with little pre-inflation starts from the squeezed spheroid,
// pre-inflated by 2.5% (routes.alpha), continued to eps and deflated there
// (TubeWideUnstressedCapsuleStartsPreInflated). Sk C = 1, alpha 2%, a/R 1.0, eps 0.6: that
// capsule's N = 48 shape at eps 0.6 is under-resolved, and N = 72 handed it stagnates; the
// refinement then starts again from the last shape N = 48 resolved on the same route and is
// steady at N = 112 (measured Lx 2.891349, Cr -1.0763, 136 s; the fine preset, N = 144: Lx
// 2.891381, Cr -1.0551). When only the target capsule's own shapes were restarted so, it ended
// `stalled` at N = 72. Lx is held to the fine preset's within 1e-4 R, three times their
// difference; Cr moves with the node map at this rim (above), so only its sign is asserted.
TEST(Capsule, TubeWideCapsuleIsSteadyAtLargeFlow) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "minutes under AddressSanitizer";
#endif
  const CapsuleSolution s = StableParachuteAtStandardPreset(Skalak(0.02, 1.0, 0.6), 72);
  EXPECT_NEAR(s.Lx, 2.89138, 1e-4);
}

// One capsule solved with the direct probe from the sphere (the default) and without it.
struct ProbePair {
  CapsuleSolution with, without;
};
ProbePair SolveWithAndWithoutProbe(const CapsuleParameters& p, int n) {
  CapsuleSolverOptions o = Options(n);
  ProbePair out;
  out.with = CapsuleSolver(o).Solve(p);
  o.newton.direct_iterations = 0;
  out.without = CapsuleSolver(o).Solve(p);
  return out;
}

// From the sphere the target is first solved directly (CapsuleNewtonOptions::direct_iterations).
// Kept, it is the continuation's shape on the same nodes: at a/R 0.8, eps 0.03 (a convex rear,
// N = 48), both converged to 1e-8 V, the nodes agree to 4e-11 R (measured; 1e-8 asserted, the
// velocity tolerance times a relaxation time of order 1), in 12 operator evaluations against 23.
// Discarded, it leaves no trace: at eps 0.06 (a parachute whose rim asks for clustered nodes)
// the continuation returns what it returns without the probe, node for node; and the
// neo-Hookean capsule beyond its fold (eps 0.24, N = 32) stalls at the same point with the same
// message, which says that its last steady shape is under-resolved at N = 32.
TEST(Capsule, DirectStartIsTheContinuationsShape) {
  const ProbePair small = SolveWithAndWithoutProbe(Skalak(0.025, 0.8, 0.03), 48);
  ASSERT_EQ(small.with.status, SolveStatus::kSteady) << small.with.message;
  ASSERT_EQ(small.without.status, SolveStatus::kSteady) << small.without.message;
  EXPECT_EQ(small.with.continuation_steps, 1);
  std::printf("eps 0.03: nodes %.1e R apart, %d operator evaluations against %d\n",
              (small.with.nodes - small.without.nodes).cwiseAbs().maxCoeff(),
              small.with.operator_evaluations, small.without.operator_evaluations);
  EXPECT_LT((small.with.nodes - small.without.nodes).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(small.with.operator_evaluations, small.without.operator_evaluations);

  const ProbePair parachute = SolveWithAndWithoutProbe(Skalak(0.025, 0.8, 0.06), 48);
  ASSERT_EQ(parachute.with.status, SolveStatus::kSteady) << parachute.with.message;
  ASSERT_EQ(parachute.without.status, SolveStatus::kSteady) << parachute.without.message;
  EXPECT_GT(parachute.with.continuation_steps, 1);
  EXPECT_EQ(parachute.with.continuation_steps, parachute.without.continuation_steps);
  EXPECT_EQ((parachute.with.nodes - parachute.without.nodes).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(parachute.with.operator_evaluations, parachute.without.operator_evaluations);

  CapsuleParameters nh = Skalak(0.03, 0.83, 0.24);
  nh.law = MooneyRivlinLaw{1.0};
  const ProbePair beyond = SolveWithAndWithoutProbe(nh, 32);
  EXPECT_NE(beyond.with.status, SolveStatus::kSteady);
  EXPECT_NE(beyond.with.message.find("the last steady shape is under-resolved"), std::string::npos)
      << beyond.with.message;
  EXPECT_EQ(beyond.with.status, beyond.without.status);
  EXPECT_EQ(beyond.with.message, beyond.without.message);
  EXPECT_EQ(beyond.with.continuation_steps, beyond.without.continuation_steps);
  EXPECT_GT(beyond.with.operator_evaluations, beyond.without.operator_evaluations);
}

// Large deformation at the standard resolution (N = 48): steady, resolved parachutes up to
// eps = 0.375, the largest capillary number of the paper's experimental profiles; the capsule
// keeps lengthening and its rear stays concave.
TEST(Capsule, LargeDeformationIsResolved) {
  CapsuleSolver solver(Options(48));
  CapsuleSolution previous;
  for (double eps : {0.2, 0.375}) {
    const CapsuleSolution s = solver.Solve(Skalak(0.025, 0.8, eps), previous);
    ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
    EXPECT_LT(s.volume_error, 1e-10);
    EXPECT_LT(s.Cr, 0.0);
    if (previous.status == SolveStatus::kSteady) {
      EXPECT_GT(s.Lx, previous.Lx + 0.05);
    }
    previous = s;
  }
}

// The paper (section 5): a neo-Hookean capsule with alpha = 3%, a/R = 0.83 has no steady shape
// for eps >= 0.24. Here its branch outgrows the nodes near eps 0.15 at every resolution: the
// continuation stalls at eps 0.14303, 0.15183, 0.15122 and 0.14994 at N = 32, 48, 64 and 96 with
// spectral tails 2 to 22 times the thresholds, and arclength continuation on those unresolved
// shapes finds turning points that move with N (eps 0.1431, 0.1519 and 0.1500 at N = 32, 48 and
// 96; measured 2026-12-20, docs/model.md). That is no located fold, so no verdict: not_converged,
// under-resolved, with the last steady eps on the way and no fold_eps. (From N = 112 on the
// branch is resolved up to its fold at eps 0.149727, which the standard preset reaches by
// refining: Verdict.NeoHookeanFoldIsLocatedAtTheStandardPreset.)
TEST(Capsule, NeoHookeanBranchOutgrowsTheNodesBeforeAFold) {
  CapsuleParameters p = Skalak(0.03, 0.83, 0.24);
  p.law = MooneyRivlinLaw{1.0};
  CapsuleSolver solver(Options(48));
  const CapsuleSolution s = solver.Solve(p);
  std::printf("%s\n", s.message.c_str());
  EXPECT_EQ(s.status, SolveStatus::kNotConverged) << s.message;
  EXPECT_EQ(s.failure, SolveFailure::kUnderResolved) << s.message;
  EXPECT_TRUE(std::isnan(s.fold_eps));
  EXPECT_GT(s.eps, 0.1);  // the last steady eps reached on the way
  EXPECT_LT(s.eps, 0.24);
  // The evidence: that shape, beyond the resolution, at the eps reported.
  ASSERT_TRUE(s.last_shape.valid());
  EXPECT_EQ(s.last_shape.eps, s.eps);
  EXPECT_GT(s.last_shape.tail_score, 1.0);
}

// The extremes of the parameter domain, at eps = 0.05 and N = 32: large pre-inflation (10%, 15%), a
// small capsule (a/R = 0.5), a nearly area-incompressible Skalak membrane (C = 10), Evans-Skalak
// with A = 10 and A = 1 (reached from A = 3 at eps, routes.es_A: its branch from the sphere
// stalls at eps 0.02), extreme Mooney-Rivlin (Psi = 0) and neo-Hookean (Psi = 1). Each reaches a
// steady, resolved shape with its volume kept; more pre-inflation makes the rear more convex, and
// a stiffer area modulus keeps Lx closer to the sphere's 2a.
TEST(Capsule, StableAtTheExtremes) {
  struct Case {
    MembraneLaw law;
    double alpha, size;
  };
  const std::vector<Case> cases = {
      {SkalakLaw{1.0}, 0.10, 0.8},       {SkalakLaw{1.0}, 0.15, 0.8},
      {SkalakLaw{1.0}, 0.025, 0.5},      {SkalakLaw{10.0}, 0.025, 0.8},
      {EvansSkalakLaw{10.0}, 0.025, 0.8}, {MooneyRivlinLaw{0.0}, 0.025, 0.8},
      {MooneyRivlinLaw{1.0}, 0.025, 0.8}, {SkalakLaw{1.0}, 0.025, 0.8},
      {SkalakLaw{1.0}, 0.025, 1.0},      {EvansSkalakLaw{1.0}, 0.025, 0.8}};
  std::vector<CapsuleSolution> out;
  for (const Case& c : cases) {
    CapsuleParameters p = Skalak(c.alpha, c.size, 0.05);
    p.law = c.law;
    out.push_back(SolveSteady(p));
    const CapsuleSolution& s = out.back();
    EXPECT_TRUE(std::isfinite(s.Lx) && std::isfinite(s.Cr) && std::isfinite(s.dp));
    EXPECT_LT(s.Ly, 2.0);
    EXPECT_GT(s.T1max, 0.0);
  }
  EXPECT_GT(out[1].Cr, out[0].Cr);  // 15% vs 10% pre-inflation
  EXPECT_LT(std::abs(out[3].Lx - 1.6), std::abs(out[7].Lx - 1.6));  // C = 10 vs C = 1
  EXPECT_LT(std::abs(out[4].Lx - 1.6), std::abs(out[9].Lx - 1.6));  // A = 10 vs A = 1
}

// A capsule as wide as the tube starts from a squeezed spheroid (continuation.max_start_radius)
// since its inflated sphere would touch the wall. The start does not select the steady shape: at
// a/R = 0.98, where the sphere start works too, both reach the same shape on the same (uniform)
// nodes (measured |dLx| 4e-9, |dCr| 4e-7, relative dp 1e-7: the Newton tolerance's level).
TEST(Capsule, SqueezedStartReachesTheSameShape) {
  const CapsuleParameters p = Skalak(0.025, 0.98, 0.03);
  CapsuleSolverOptions from_sphere = Options(48, false);
  from_sphere.continuation.max_start_radius = 1.0;
  CapsuleSolver sphere_solver(from_sphere), squeezed_solver(Options(48, false));
  const CapsuleSolution a = sphere_solver.Solve(p), b = squeezed_solver.Solve(p);
  ASSERT_EQ(a.status, SolveStatus::kSteady) << a.message;
  ASSERT_EQ(b.status, SolveStatus::kSteady) << b.message;
  EXPECT_NEAR(a.Lx, b.Lx, 1e-6);
  EXPECT_NEAR(a.Cr, b.Cr, 1e-5);
  EXPECT_NEAR(a.dp, b.dp, 1e-6 * a.dp);
}

// Without pre-inflation the squeezed spheroid is far from the steady shape in weak flow (a thin
// film between capsule and wall), and a continuation from it stagnates at its first step (a/R
// 1.0, alpha 0: from eps 0.004 down at N = 32, 0.005 at N = 48, at every eps up to 0.04 at N =
// 64); the capsule is continued pre-inflated and deflated at eps instead. At eps = 0.004 the
// shape is steady and stable, and convex as the paper finds it in weak flow
// (a/R 1.0, eps 0.012, figure 6a).
TEST(Capsule, TubeWideUnstressedCapsuleStartsPreInflated) {
  const CapsuleSolution s = SolveSteady(Skalak(0.0, 1.0, 0.004));
  EXPECT_GT(s.Cr, 0.0);
  EXPECT_LT(s.max_growth_rate, 0.0);
}

// The paper's explicit time integration from the inflated sphere, stopped by its steady
// criteria, reaches the shape Newton finds (eps = 0.03, N = 32): measured |dLx| = 4e-3,
// |dCr| = 1.3e-3, dp within 1%, the criteria being loose (a rate of 1e-2 G_s per time unit). In
// operator evaluations Newton is at least 100 times cheaper, the direct probe from the sphere
// being kept here (one step; at the fast preset 1361 against 12, docs/accuracy.md).
TEST(Capsule, ExplicitReferenceAgreesWithNewton) {
  const CapsuleParameters p = Skalak(0.025, 0.8, 0.03);
  const CapsuleSolution newton = SolveSteady(p);
  CapsuleSolverOptions o = Options();
  o.method = SteadyMethod::kExplicit;
  CapsuleSolver solver(o);
  const CapsuleSolution expl = solver.Solve(p);
  ASSERT_EQ(expl.status, SolveStatus::kSteady) << expl.message;
  EXPECT_NEAR(expl.Lx, newton.Lx, 1e-2);
  EXPECT_NEAR(expl.Cr, newton.Cr, 1e-2);
  EXPECT_NEAR(expl.dp, newton.dp, 0.02 * newton.dp);
  EXPECT_EQ(newton.continuation_steps, 1);
  EXPECT_GE(expl.operator_evaluations, 100 * newton.operator_evaluations);
}

}  // namespace
}  // namespace capfit
