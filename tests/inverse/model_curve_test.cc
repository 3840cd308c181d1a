#include "inverse/model_curve.h"

#include <gtest/gtest.h>

#include <cmath>

#include "forward/presets.h"
#include "inverse/fit.h"

namespace capfit {
namespace {

// A converged Skalak fit (C = 1, alpha 3%, a/R 0.8) whose two profiles' models are steady at
// eps 0.05 and 0.1, solved at the fast preset.
LawFit SkalakFit() {
  CapsuleSolverOptions so;
  std::string error;
  EXPECT_TRUE(ApplyPreset("fast", &so, &error)) << error;
  CapsuleSolver solver(so);
  LawFit fit;
  fit.law = FitLaw::kSkalak;
  fit.status = FitStatus::kConverged;
  for (double eps : {0.05, 0.1}) {
    ProfileFit p;
    p.eps = eps;
    p.model = solver.Solve({SkalakLaw{1.0}, 0.03, 0.8, eps, 1e-5});
    EXPECT_EQ(p.model.status, SolveStatus::kSteady) << p.model.message;
    fit.profiles.push_back(p);
  }
  return fit;
}

TEST(ModelCurve, FollowsTheFittedModelAlongEps) {
  const LawFit fit = SkalakFit();
  ModelCurveOptions o;
  o.points = 4;
  const ModelCurve curve = BestLawCurve(fit, o);
  ASSERT_EQ(curve.eps.size(), 4) << curve.message;
  EXPECT_EQ(curve.failure, SolveFailure::kNone);
  // eps evenly spaced up to 1.15 times the largest fitted eps, 0.1.
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(curve.eps[k], 0.115 * (k + 1) / 4, 1e-15);
  // Each point is the steady shape at its eps, whichever path reached it: a solve from the sphere
  // at the curve's third eps gives the same descriptors to the Newton tolerance (a steady shape
  // depends only on its parameters; 1e-6 R is far below the 1e-3 R the figures resolve).
  CapsuleSolverOptions so;
  std::string error;
  ASSERT_TRUE(ApplyPreset("fast", &so, &error));
  CapsuleSolver solver(so);
  const CapsuleSolution direct = solver.Solve({SkalakLaw{1.0}, 0.03, 0.8, curve.eps[2], 1e-5});
  ASSERT_EQ(direct.status, SolveStatus::kSteady);
  EXPECT_NEAR(curve.Lx[2], direct.Lx, 1e-6);
  EXPECT_NEAR(curve.Lfr[2], direct.Lfr, 1e-6);
  EXPECT_NEAR(curve.Cr[2], direct.Cr, 1e-5);
  // As the flow strengthens the capsule narrows and its rear turns from convex to concave, a
  // slug becoming a parachute (the paper's figures 11 and 12: Cr falls through zero; Lx is not
  // monotonic, the parachute first shortening the capsule: 1.594 R at eps 0.029, 1.549 R at 0.058,
  // 1.582 R at 0.115 here).
  for (int k = 1; k < 4; ++k) {
    EXPECT_LT(curve.Ly[k], curve.Ly[k - 1]);
    EXPECT_LT(curve.Cr[k], curve.Cr[k - 1]);
  }
  EXPECT_GT(curve.Cr[0], 0.0);
  EXPECT_LT(curve.Cr[3], 0.0);
}

TEST(ModelCurve, AFitWithoutASteadyModelHasNoCurve) {
  LawFit fit = SkalakFit();
  for (ProfileFit& p : fit.profiles) p.model.status = SolveStatus::kNotConverged;
  const ModelCurve curve = BestLawCurve(fit, {});
  EXPECT_EQ(curve.eps.size(), 0);
  EXPECT_NE(curve.message.find("no steady model"), std::string::npos) << curve.message;
  ModelCurveOptions bad;
  bad.points = 1;
  EXPECT_NE(BestLawCurve(SkalakFit(), bad).message.find("at least 2 points"), std::string::npos);
}

}  // namespace
}  // namespace capfit
