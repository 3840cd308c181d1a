#include "inverse/population.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace capfit {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

LawFit Best(FitLaw law, double alpha, double alpha_error, double gs = kNaN,
            double gs_error = kNaN) {
  LawFit l;
  l.law = law;
  l.status = FitStatus::kConverged;
  l.alpha = alpha;
  l.alpha_error = alpha_error;
  l.shear_modulus = gs;
  l.shear_modulus_error = gs_error;
  return l;
}

// x = 0.02 +- 0.01 and 0.04 +- 0.02: w = 10000 and 2500, sum w = 12500;
// mean = (10000 * 0.02 + 2500 * 0.04) / 12500 = 300 / 12500 = 0.024;
// error = 1/sqrt(12500) = 0.0089443;
// spread^2 = (10000 * 0.004^2 + 2500 * 0.016^2) / 12500 = (0.16 + 0.64) / 12500 = 6.4e-5,
// spread = 0.008.
TEST(Population, WeightedMeanErrorAndSpreadOfTwoValues) {
  const WeightedMean m = InverseVarianceMean({0.02, 0.04}, {0.01, 0.02});
  EXPECT_EQ(m.count, 2);
  EXPECT_EQ(m.left_out, 0);
  EXPECT_NEAR(m.mean, 0.024, 1e-15);
  EXPECT_NEAR(m.error, 1 / std::sqrt(12500.0), 1e-15);
  EXPECT_NEAR(m.spread, 0.008, 1e-15);
}

// One value: its own mean and error, no spread. None: NaN throughout.
TEST(Population, OneValueHasNoSpreadAndNoneHasNoMean) {
  const WeightedMean one = InverseVarianceMean({0.03}, {0.005});
  EXPECT_EQ(one.count, 1);
  EXPECT_DOUBLE_EQ(one.mean, 0.03);
  EXPECT_DOUBLE_EQ(one.error, 0.005);
  EXPECT_EQ(one.spread, 0.0);
  // For 0.030337 +- 0.000801, (w x) / w is not x to the bit: a single capsule's spread was
  // printed as 3.5e-16 % before one value became its own mean.
  const WeightedMean rounded = InverseVarianceMean({0.030337}, {0.000801});
  EXPECT_EQ(rounded.mean, 0.030337);
  EXPECT_EQ(rounded.spread, 0.0);
  const WeightedMean none = InverseVarianceMean({}, {});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.error) && std::isnan(none.spread));
}

// Errors NaN, infinite and zero have no weight: left out and counted apart, the mean that of
// the one weighted value (0.05). A NaN value (G_s not fitted) is not a value: not counted at all.
TEST(Population, ValuesWithoutAFiniteNonZeroErrorAreLeftOutAndCounted) {
  const WeightedMean m =
      InverseVarianceMean({0.01, 0.02, 0.03, 0.04, 0.05, kNaN},
                          {kNaN, kInf, 0.0, 1e-200, 0.01, 0.01});  // 1e-200: 1/e^2 overflows
  EXPECT_EQ(m.count, 1);
  EXPECT_EQ(m.left_out, 4);
  EXPECT_DOUBLE_EQ(m.mean, 0.05);
  EXPECT_DOUBLE_EQ(m.error, 0.01);
}

// Six capsules: sk wins three (alpha 0.02 +- 0.01, 0.04 +- 0.02 as above, and 0.03 with no
// error: left out), mr one (alpha 0.05 +- 0.005, G_s 0.06 +- 0.002), one capsule has no converged
// law. The candidates sk, nh, mr are listed in that order, nh with no win; es, a winner from an
// earlier run's laws, is appended. G_s: sk's capsules give it for two, 0.05 +- 0.001 and
// 0.055 +- 0.002: w = 1e6 and 2.5e5, mean = (5e4 + 13750) / 1.25e6 = 0.051, error =
// 1/sqrt(1.25e6) = 8.944e-4, spread^2 = (1e6 * 0.001^2 + 2.5e5 * 0.004^2) / 1.25e6 = 4e-6,
// spread = 0.002.
TEST(Population, CountsWinsAndAveragesOverTheWinnersOfEachLaw) {
  const LawFit sk1 = Best(FitLaw::kSkalak, 0.02, 0.01, 0.05, 0.001);
  const LawFit sk2 = Best(FitLaw::kSkalak, 0.04, 0.02, 0.055, 0.002);
  const LawFit sk3 = Best(FitLaw::kSkalak, 0.03, kNaN);
  const LawFit mr = Best(FitLaw::kMooneyRivlin, 0.05, 0.005, 0.06, 0.002);
  const LawFit es = Best(FitLaw::kEvansSkalak, 0.01, 0.001);
  const Population p = SummarizePopulation(
      {&sk1, &mr, nullptr, &sk2, &sk3, &es},
      {FitLaw::kSkalak, FitLaw::kNeoHookean, FitLaw::kMooneyRivlin, FitLaw::kSkalak});
  EXPECT_EQ(p.capsules, 6);
  EXPECT_EQ(p.unfitted, 1);
  ASSERT_EQ(p.laws.size(), 4u);  // sk listed twice among the candidates, once here
  EXPECT_EQ(p.laws[0].law, FitLaw::kSkalak);
  EXPECT_EQ(p.laws[1].law, FitLaw::kNeoHookean);
  EXPECT_EQ(p.laws[2].law, FitLaw::kMooneyRivlin);
  EXPECT_EQ(p.laws[3].law, FitLaw::kEvansSkalak);
  EXPECT_EQ(p.laws[0].wins, 3);
  EXPECT_EQ(p.laws[1].wins, 0);
  EXPECT_EQ(p.laws[2].wins, 1);
  EXPECT_EQ(p.laws[3].wins, 1);

  const WeightedMean& a = p.laws[0].alpha;
  EXPECT_EQ(a.count, 2);
  EXPECT_EQ(a.left_out, 1);
  EXPECT_NEAR(a.mean, 0.024, 1e-15);
  EXPECT_NEAR(a.spread, 0.008, 1e-15);
  const WeightedMean& g = p.laws[0].shear_modulus;
  EXPECT_EQ(g.count, 2);
  EXPECT_EQ(g.left_out, 0);  // sk3's G_s is NaN: not fitted, not left out
  EXPECT_NEAR(g.mean, 0.051, 1e-15);
  EXPECT_NEAR(g.error, 1 / std::sqrt(1.25e6), 1e-15);
  EXPECT_NEAR(g.spread, 0.002, 1e-15);

  EXPECT_EQ(p.laws[1].alpha.count, 0);
  EXPECT_TRUE(std::isnan(p.laws[1].alpha.mean));
  EXPECT_DOUBLE_EQ(p.laws[2].alpha.mean, 0.05);
  EXPECT_DOUBLE_EQ(p.laws[2].shear_modulus.mean, 0.06);
  EXPECT_EQ(p.laws[3].shear_modulus.count, 0);
}

}  // namespace
}  // namespace capfit
