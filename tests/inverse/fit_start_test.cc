// The other starts of a law fit (inverse/fit_start.h, FitOptions::starts): stiffer in the law
// parameter, alpha and G_s, within the bounds, the least moved first and the stiffest last,
// never the start itself. Pure bookkeeping on the parameter layout: no solve.
#include "inverse/fit_start.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace capfit {
namespace fit_internal {
namespace {

// One profile with mu V: the layout has alpha, the law parameter and G_s free.
MeasuredCapsule SharedModulusCapsule() {
  MeasuredCapsule c;
  c.size = 0.8;
  MeasuredProfile m;
  m.name = "frame";
  m.mu_V = 1.0;
  m.points.resize(2, 3);
  m.points << -0.8, 0.0, 0.8, 0.0, 0.8, 0.0;
  c.profiles.push_back(m);
  return c;
}

TEST(FitStart, OtherStartsAreStifferAndOrderedByHowFarTheyMove) {
  const MeasuredCapsule c = SharedModulusCapsule();
  FitOptions o;
  const ParameterLayout L = MakeLayout(c, FitLaw::kEvansSkalak, o);
  ASSERT_EQ(L.free.size(), 3u);  // alpha, A, G_s, in this order
  const std::vector<double> x{0.03, 3.0, 20.0};
  // Every combination of the moves (A 10; alpha 8% or its bound 25%; G_s x 3) but x: 11 starts,
  // ordered by the levels moved (alpha 25% counts two), ties in the order law parameter, alpha,
  // G_s; the stiffest corner last.
  const std::vector<std::vector<double>> expected{
      {0.03, 10.0, 20.0}, {0.08, 3.0, 20.0},  {0.03, 3.0, 60.0}, {0.08, 10.0, 20.0},
      {0.25, 3.0, 20.0},  {0.03, 10.0, 60.0}, {0.08, 3.0, 60.0}, {0.25, 10.0, 20.0},
      {0.08, 10.0, 60.0}, {0.25, 3.0, 60.0},  {0.25, 10.0, 60.0}};
  EXPECT_EQ(OtherStarts(FitLaw::kEvansSkalak, L, x, 20), expected);
  // Truncated, the stiffest corner replaces the last start kept.
  const std::vector<std::vector<double>> three{
      {0.03, 10.0, 20.0}, {0.08, 3.0, 20.0}, {0.25, 10.0, 60.0}};
  EXPECT_EQ(OtherStarts(FitLaw::kEvansSkalak, L, x, 3), three);
  EXPECT_EQ(OtherStarts(FitLaw::kEvansSkalak, L, x, 1),
            (std::vector<std::vector<double>>{{0.25, 10.0, 60.0}}));
  EXPECT_TRUE(OtherStarts(FitLaw::kEvansSkalak, L, x, 0).empty());
  EXPECT_EQ(DescribeStart(L, x), "alpha 0.03, A 3, G_s 20");
}

// A parameter already at its stiff value, or fixed, is not moved; values are clamped to their
// bounds; the neo-Hookean law has no law parameter. Known eps are not part of the search.
TEST(FitStart, ClampsAndSkipsWhatCannotMove) {
  MeasuredCapsule c = SharedModulusCapsule();
  c.profiles[0].eps = 0.1;
  FitOptions o;
  o.mooney_psi = {0.5, 0.2, 1.0};  // psi 0 is outside: clamped to 0.2
  const ParameterLayout mr = MakeLayout(c, FitLaw::kMooneyRivlin, o);
  ASSERT_EQ(mr.free.size(), 2u);  // alpha, psi (eps known and fixed)
  EXPECT_EQ(OtherStarts(FitLaw::kMooneyRivlin, mr, {0.08, 0.5}, 10),
            (std::vector<std::vector<double>>{{0.08, 0.2}, {0.25, 0.5}, {0.25, 0.2}}));
  const ParameterLayout nh = MakeLayout(c, FitLaw::kNeoHookean, o);
  ASSERT_EQ(nh.free.size(), 1u);
  EXPECT_EQ(OtherStarts(FitLaw::kNeoHookean, nh, {0.03}, 10),
            (std::vector<std::vector<double>>{{0.08}, {0.25}}));
  o.alpha.upper = 0.08;  // alpha's two levels clamped to one
  EXPECT_EQ(OtherStarts(FitLaw::kNeoHookean, MakeLayout(c, FitLaw::kNeoHookean, o), {0.03}, 10),
            (std::vector<std::vector<double>>{{0.08}}));
  EXPECT_EQ(DescribeStart(nh, {0.03}), "alpha 0.03");
  o.alpha.fixed = true;
  const ParameterLayout fixed = MakeLayout(c, FitLaw::kNeoHookean, o);
  EXPECT_TRUE(OtherStarts(FitLaw::kNeoHookean, fixed, {}, 10).empty());
}

}  // namespace
}  // namespace fit_internal
}  // namespace capfit
