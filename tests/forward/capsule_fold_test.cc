// The neo-Hookean fold of the paper's law comparison, located on resolved shapes
// (forward/capsule.h, docs/model.md "Known limitations"). Its own executable: at N = 160 it is
// the suite's longest test, and its COST starts it first in a parallel run, so that it does not
// run alone at the end.
#include <gtest/gtest.h>

#include <cstdio>

#include "forward/capsule.h"
#include "forward/presets.h"
#include "tests/forward/capsule_test_support.h"

namespace capfit {
namespace {

using test_support::Capsule;

// The paper (section 5): a neo-Hookean capsule with alpha 3%, a/R 0.83 has no steady shape for
// eps >= 0.24. Its branch folds at eps* = 0.149727, located on resolved shapes from N = 128 on
// (measured 0.1497267 at N = 128 and 0.1497273 at N = 160 with the measured Jacobian, 6e-7
// apart, and 0.1497288 at N = 160 with the matrix-free steps that N takes by default, from the
// sphere: `capfit solve --law nh --alpha 0.03 --size 0.83 --eps 0.24 --intervals 160`). The
// unresolved branches of N = 48 to 96 stall near 0.150 to 0.152 (docs/model.md, "Known
// limitations"). At the standard preset the solve refines itself there, N = 48, 72, 112, 160, each
// finer N started from the last shape the coarser one resolved; at N = 160 the branch beyond the
// fold is followed, resolved, until it runs away beyond max_lambda1: the verdict no_steady_state,
// with the fold's eps. Asserted to 2e-5, ten times the largest of the differences above (the
// acceptance asks for 1e-3). The fold is the largest eps of the converged branch points around
// the turn, so the continuation's last shape is at or below it. About 330 s alone; the limit is
// raised from the preset's 600 s to 900 s for a loaded machine.
TEST(Verdict, NeoHookeanFoldIsLocatedAtTheStandardPreset) {
  CapsuleSolverOptions o;
  ASSERT_TRUE(ApplyPreset("standard", &o, nullptr));
  o.max_wall_seconds = 900.0;
  const CapsuleSolution s = CapsuleSolver(o).Solve(Capsule(MooneyRivlinLaw{1.0}, 0.03, 0.83, 0.24));
  std::printf("fold at eps %.7f, N = %d, %.0f s (%s)\n", s.fold_eps, s.membrane_intervals,
              s.wall_seconds, s.message.c_str());
  ASSERT_EQ(s.status, SolveStatus::kNoSteadyState) << s.message;
  EXPECT_EQ(s.failure, SolveFailure::kFold);
  EXPECT_NEAR(s.fold_eps, 0.149727, 2e-5);
  EXPECT_EQ(s.membrane_intervals, 160);
  // The last shape of the continuation in eps, at or below the fold, is resolved.
  ASSERT_TRUE(s.last_shape.valid());
  EXPECT_LE(s.last_shape.tail_score, 1.0);
  EXPECT_LE(s.last_shape.eps, s.fold_eps);
  EXPECT_EQ(s.last_shape.intervals, 160);
}

}  // namespace
}  // namespace capfit
