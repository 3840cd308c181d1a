#include "inverse/synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "data/measured_capsule_io.h"
#include "inverse/atlas.h"
#include "inverse/profile_metrics.h"

namespace capfit {
namespace {

std::string Messages(const std::vector<ReadError>& errors) {
  std::string out;
  for (const ReadError& e : errors) out += e.ToString() + "\n";
  return out;
}

SynthOptions Options(const std::string& folder) {
  SynthOptions o;
  o.capsule.law = SkalakLaw{1.0};
  o.capsule.alpha = 0.03;
  o.capsule.size = 0.8;
  o.eps = {0.06, 0.02};  // solved ascending
  o.out = (std::filesystem::temp_directory_path() / folder).string();
  return o;
}

// One branch solved once (standard preset, ~3 s), written in several ways.
class SynthRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { solved_ = new SynthResult(SolveSynth(Options("unused"))); }
  static void TearDownTestSuite() { delete solved_; }

  // Writes, reads back with the loader, and checks what every variant shares.
  MeasuredCapsule WriteAndLoad(const SynthOptions& o) {
    std::filesystem::remove_all(o.out);
    const SynthResult written = WriteSynthFolder(o, *solved_);
    EXPECT_EQ(written.status, SynthStatus::kOk) << written.message;
    MeasuredCapsule c;
    std::vector<ReadError> errors;
    EXPECT_TRUE(LoadMeasuredCapsule(o.out, &c, &errors)) << Messages(errors);
    EXPECT_EQ(c.profiles.size(), 2u);
    EXPECT_TRUE(std::filesystem::exists(o.out + "/truth.json"));
    std::filesystem::remove_all(o.out);
    return c;
  }

  // RMS closest-point distance of the loaded profile k to the solver's nodes (axial offset
  // optimised: the picture's x origin is arbitrary).
  static double DistanceToNodes(const MeasuredCapsule& c, int k) {
    const ProfileDistance d =
        ComputeProfileDistance(c.profiles[k].points, solved_->profiles[k].solution.nodes);
    std::printf("profile %d: RMS distance to the nodes %.3g R\n", k, d.value);
    EXPECT_EQ(d.status, ProfileStatus::kOk) << d.message;
    return d.value;
  }

  static SynthResult* solved_;
};
SynthResult* SynthRoundTrip::solved_ = nullptr;

TEST_F(SynthRoundTrip, SolvedAscendingAndSteady) {
  ASSERT_EQ(solved_->status, SynthStatus::kOk) << solved_->message;
  ASSERT_EQ(solved_->profiles.size(), 2u);
  EXPECT_EQ(solved_->profiles[0].eps, 0.02);
  EXPECT_EQ(solved_->profiles[1].eps, 0.06);
}

// Without noise the files hold points of the model curve to 1e-6 px. Tolerances: the a/R from
// the 298-point polyline's volume is low by O(h^2) (h ~ 0.02 R: ~1e-4); the distance to the
// solver's 49 nodes is the chord sagitta h^2 kappa/8 of the node polyline (h ~ 0.06 R,
// kappa ~ 1.3/R: <= 6e-4 R), not an error of the sampling.
TEST_F(SynthRoundTrip, NoNoiseMatchesTheModel) {
  ASSERT_EQ(solved_->status, SynthStatus::kOk);
  const MeasuredCapsule c = WriteAndLoad(Options("capfit_synth_clean"));
  EXPECT_NEAR(c.size, 0.8, 1e-3);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(DistanceToNodes(c, k), 1e-3) << "profile " << k;
    EXPECT_DOUBLE_EQ(c.profiles[k].eps, solved_->profiles[k].eps);
    EXPECT_LT(c.profiles[k].fold_rms, 1e-5);  // mirror-symmetric up to the 1e-6 px rounding
  }
}

// Half outlines with noise sigma normal to the curve: the RMS distance is sigma up to the
// sampling error of a 150-point RMS (1/sqrt(2 * 150) ~ 6%, so +-25% is 4 standard errors) and
// the sagitta above. The flow as Q and mu: mu V / G_s gives eps back.
TEST_F(SynthRoundTrip, NoiseGivesSigmaAndFlowRateGivesEps) {
  ASSERT_EQ(solved_->status, SynthStatus::kOk);
  SynthOptions o = Options("capfit_synth_noisy");
  o.sigma = 0.005;
  o.outline = Outline::kHalf;
  o.format = SynthFormat::kWpdJson;
  o.flow = SynthFlow::kFlowRate;
  o.seed = 7;
  const MeasuredCapsule c = WriteAndLoad(o);
  EXPECT_NEAR(c.sigma, 0.005, 1e-9);
  EXPECT_NEAR(c.size, 0.8, 3e-3);  // the noise moves the volume by ~sigma/sqrt(points)
  for (int k = 0; k < 2; ++k) {
    const double rms = DistanceToNodes(c, k);
    EXPECT_GT(rms, 0.75 * o.sigma) << "profile " << k;
    EXPECT_LT(rms, 1.25 * o.sigma) << "profile " << k;
    EXPECT_TRUE(std::isnan(c.profiles[k].eps));
    EXPECT_NEAR(c.profiles[k].mu_V / o.shear_modulus_N_per_m, solved_->profiles[k].eps, 1e-10);
  }
}

// A full outline is folded: the mean of the two independently perturbed halves has noise
// sigma/sqrt(2). WebPlotDigitizer CSV, points shuffled (the loader orders them).
TEST_F(SynthRoundTrip, FoldHalvesTheNoiseVariance) {
  ASSERT_EQ(solved_->status, SynthStatus::kOk);
  SynthOptions o = Options("capfit_synth_folded");
  o.sigma = 0.005;
  o.format = SynthFormat::kWpdCsv;
  o.shuffle = true;
  const MeasuredCapsule c = WriteAndLoad(o);
  for (int k = 0; k < 2; ++k) {
    const double rms = DistanceToNodes(c, k);
    EXPECT_GT(rms, 0.75 * o.sigma / std::sqrt(2.0)) << "profile " << k;
    EXPECT_LT(rms, 1.25 * o.sigma / std::sqrt(2.0)) << "profile " << k;
  }
}

// A dense full outline with isotropic pixel noise, as an edge detector gives it: 600 points per
// half (0.0042 R apart at a/R 0.8, 0.4 px at 100 px per R), 0.5 px of Gaussian noise in x and in
// y, shuffled. It loads, every measured point is kept (2 x 600 - 2 per profile), and their RMS
// distance to the model curve is sigma: the noise normal to the curve is N(0, sigma^2) whatever
// its direction, and 1198 points give a standard error of 1/sqrt(2 x 1198) = 2%, so +-15% is 7
// standard errors (the dense model curve's own error is ~1e-12 R). The volume's a/R as for the
// half outline above.
TEST_F(SynthRoundTrip, DenseIsotropicNoiseKeepsBothHalves) {
  ASSERT_EQ(solved_->status, SynthStatus::kOk);
  SynthOptions o = Options("capfit_synth_dense");
  o.sigma = 0.005;
  o.noise = SynthNoise::kIsotropic;
  o.points = 600;
  o.shuffle = true;
  o.seed = 3;
  const MeasuredCapsule c = WriteAndLoad(o);
  EXPECT_NEAR(c.size, 0.8, 3e-3);
  int refused = 0;  // by the area metric without the crossing scale
  for (int k = 0; k < 2; ++k) {
    const MeasuredProfile& p = c.profiles[k];
    ASSERT_EQ(p.Samples().cols(), 2 * o.points - 2) << "profile " << k;
    const Eigen::Matrix2Xd curve = SampleModelProfile(solved_->profiles[k].solution, 4000);
    const ProfileDistance d = ComputeProfileDistance(p.points, curve);
    ASSERT_EQ(d.status, ProfileStatus::kOk) << d.message;
    const Eigen::VectorXd r = PointDistances(p.Samples(), curve, d.offset);
    const double rms = std::sqrt(r.squaredNorm() / r.size());
    std::printf("profile %d: RMS distance of the samples %.3g R\n", k, rms);
    EXPECT_GT(rms, 0.85 * o.sigma) << "profile " << k;
    EXPECT_LT(rms, 1.15 * o.sigma) << "profile " << k;
    // The area metric (NLopt's --metric symmetric_difference_area) takes the mean of the halves
    // with its noise loops at the loader's crossing scale; without it, it refuses one of the two
    // here (seed 3). Its value is about the length L of the mean half-profile times the mean
    // |deviation| of the mean of two halves, L sigma/sqrt(2) sqrt(2/pi) = L sigma/sqrt(pi);
    // bound: twice that (measured 0.0061 and 0.0063 R^2, L 3.4 and 3.5 R, the noise's length).
    ProfileDistanceOptions area;
    area.metric = ProfileMetric::kSymmetricDifferenceArea;
    area.crossing_scale = p.crossing_scale;
    EXPECT_GT(p.crossing_scale, 0.0);
    const ProfileDistance a = ComputeProfileDistance(p.points, curve, area);
    ASSERT_EQ(a.status, ProfileStatus::kOk) << a.message;
    const double length = (p.points.rightCols(p.points.cols() - 1) -
                           p.points.leftCols(p.points.cols() - 1)).colwise().norm().sum();
    std::printf("profile %d: area metric %.3g R^2 (length %.3g R)\n", k, a.value, length);
    EXPECT_LT(a.value, 2.0 * length * o.sigma / std::sqrt(M_PI)) << "profile " << k;
    area.crossing_scale = 0.0;
    refused += ComputeProfileDistance(p.points, curve, area).status == ProfileStatus::kNotSimple;
  }
  EXPECT_GT(refused, 0) << "no noise loop: the crossing scale is not exercised";
}

TEST(Synth, InvalidOptionsNameTheField) {
  SynthOptions o = Options("capfit_synth_invalid");
  std::string error;
  o.eps = {0.05, -0.1};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("eps"), std::string::npos) << error;
  o = Options("capfit_synth_invalid");
  o.points = 3;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("points"), std::string::npos) << error;
  o = Options("capfit_synth_invalid");
  o.preset = "huge";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(Synthesize(o).status, SynthStatus::kInvalidOptions);
  EXPECT_FALSE(std::filesystem::exists(o.out));
}

}  // namespace
}  // namespace capfit
