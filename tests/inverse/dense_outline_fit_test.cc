// Fits of dense, noisy outlines as an edge detector traces them from video (issue: "outlines as
// instruments make them"): capfit synth writes each capsule's steady profiles at R = 100 px with
// 280 points per half (0.9 px apart at a/R 0.83) and 0.5 px = 0.005 R of Gaussian noise in x and
// in y, as full outlines (both halves) and as half outlines; the loader reads them back and the
// generating law is fitted at the standard preset, flow rates given, so G_s is fitted with alpha
// and the law parameter.
//
// Tolerances are the fit acceptance's: alpha within 0.5 percentage points, G_s within 5%. What
// the fits reached (docs/results.md, "Dense, noisy outlines", with all four laws): alpha 2.92 to
// 3.04% and G_s within 0.8%, their 1-sigma errors 0.02 to 0.06 pp and 0.2 to 0.5%: the
// tolerances are 8 or more standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "data/measured_capsule_io.h"
#include "inverse/synth.h"
#include "inverse/fit.h"

namespace capfit {
namespace {

struct Case {
  const char* name;
  MembraneLaw law;
  FitLaw fit_law;
  std::vector<double> eps;
};

class DenseOutlineFit : public ::testing::TestWithParam<Case> {};

TEST_P(DenseOutlineFit, RecoversTheGeneratingParameters) {
  const Case& c = GetParam();
  SynthOptions o;
  o.capsule.law = c.law;
  o.capsule.alpha = 0.03;
  o.capsule.size = 0.83;
  o.eps = c.eps;
  o.points = 280;
  o.sigma = 0.005;
  o.noise = SynthNoise::kIsotropic;
  o.flow = SynthFlow::kFlowRate;
  o.shuffle = true;
  o.out = "unused";  // SolveSynth writes nothing
  const SynthResult solved = SolveSynth(o);
  ASSERT_EQ(solved.status, SynthStatus::kOk) << solved.message;
  for (Outline outline : {Outline::kFull, Outline::kHalf}) {
    o.outline = outline;
    o.out = (std::filesystem::temp_directory_path() /
             (std::string("capfit_dense_") + c.name + "_" + ToString(outline)))
                .string();
    std::filesystem::remove_all(o.out);
    const SynthResult written = WriteSynthFolder(o, solved);
    ASSERT_EQ(written.status, SynthStatus::kOk) << written.message;
    MeasuredCapsule capsule;
    std::vector<ReadError> errors;
    const bool loaded = LoadMeasuredCapsule(o.out, &capsule, &errors);
    std::filesystem::remove_all(o.out);
    ASSERT_TRUE(loaded) << (errors.empty() ? "" : errors.front().ToString());
    FitOptions fo;
    fo.laws = {c.fit_law};
    fo.critical_route = false;
    const LawFit fit = FitLawToCapsule(capsule, c.fit_law, fo);
    std::printf(
        "%s %s: %s, alpha %.4f +- %.4f, G_s %.5f +- %.5f, rms %.3g over %d points, %d "
        "evaluations (%d failed), %.0f s\n",
        c.name, ToString(outline), ToString(fit.status), fit.alpha, fit.alpha_error,
        fit.shear_modulus, fit.shear_modulus_error, fit.rms, fit.points, fit.evaluations,
        fit.failed_evaluations, fit.wall_seconds);
    ASSERT_EQ(fit.status, FitStatus::kConverged) << fit.message;
    EXPECT_NEAR(fit.alpha, 0.03, 0.005) << ToString(outline);
    EXPECT_NEAR(fit.shear_modulus / o.shear_modulus_N_per_m, 1.0, 0.05) << ToString(outline);
    // Every measured point is a residual: both halves of a full outline.
    const int per_profile = outline == Outline::kFull ? 2 * 280 - 2 : 280;
    EXPECT_EQ(fit.points, per_profile * static_cast<int>(c.eps.size())) << ToString(outline);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Laws, DenseOutlineFit,
    ::testing::Values(Case{"sk", SkalakLaw{1.0}, FitLaw::kSkalak, {0.06, 0.15, 0.24}},
                      Case{"nh", MooneyRivlinLaw{1.0}, FitLaw::kNeoHookean, {0.03, 0.06, 0.1}},
                      Case{"es", EvansSkalakLaw{3.0}, FitLaw::kEvansSkalak, {0.06, 0.15, 0.24}}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace capfit
