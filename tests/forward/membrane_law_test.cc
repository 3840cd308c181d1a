// Closed-form checks of the membrane laws (membrane_law.h, paper eqs 2.9-2.13).
#include "forward/membrane_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace capfit {
namespace {

std::vector<MembraneLaw> AllLaws() {
  return {SkalakLaw{0.0}, SkalakLaw{1.0}, SkalakLaw{10.0}, MooneyRivlinLaw{0.0},
          MooneyRivlinLaw{0.5}, MooneyRivlinLaw{1.0}, EvansSkalakLaw{1.0}, EvansSkalakLaw{3.0},
          EvansSkalakLaw{10.0}};
}

// Isotropic inflation l1 = l2 = l = 1 + alpha (eq. 2.18):
//   MR: T0 = (l^2 - l^-4)(Psi + l^2 (1 - Psi))/l^2,  Sk: T0 = (l^2 - 1) + C l^2 (l^4 - 1),
//   ES: T0 = A (l^2 - 1). Equibiaxial states are the same.
TEST(MembraneLaw, IsotropicTension) {
  for (double alpha : {0.0, 0.025, 0.03, 0.1, 0.15}) {
    const double l = 1.0 + alpha;
    for (double psi : {0.0, 0.5, 1.0})
      EXPECT_NEAR(IsotropicTension(MooneyRivlinLaw{psi}, alpha),
                  (l * l - std::pow(l, -4)) * (psi + l * l * (1 - psi)) / (l * l), 1e-14);
    for (double C : {0.0, 1.0, 10.0})
      EXPECT_NEAR(IsotropicTension(SkalakLaw{C}, alpha),
                  (l * l - 1) + C * l * l * (std::pow(l, 4) - 1), 1e-13);
    for (double A : {1.0, 3.0, 10.0})
      EXPECT_NEAR(IsotropicTension(EvansSkalakLaw{A}, alpha), A * (l * l - 1), 1e-14);
    for (const MembraneLaw& law : AllLaws()) {
      const PrincipalTensions t = Tensions(law, l, l);
      EXPECT_EQ(t.T1, t.T2);
    }
  }
}

// Uniaxial tension T2 = 0 (Barthes-Biesel, Diaz & Dhenin 2002):
//   MR: l2 = l1^(-1/2), T1 = l1^(-1/2) (l1^2 - 1/l1)(Psi + (1 - Psi)/l1);
//   Sk: l2^2 = (1 + C l1^2)/(1 + C l1^4), T1 from eq. 2.10 with it;
//   ES: l2 solves l2^2 - l1^2 + 2 A l1^2 l2^2 (l1 l2 - 1) = 0 and T1 = (l1^2 - l2^2)/(l1 l2)^2.
TEST(MembraneLaw, UniaxialTensionClosedForms) {
  for (double l1 : {1.0, 1.1, 1.5, 2.0, 3.0}) {
    double l2, T1;
    for (double psi : {0.0, 0.5, 1.0}) {
      ASSERT_TRUE(UniaxialState(MooneyRivlinLaw{psi}, l1, &l2, &T1));
      EXPECT_NEAR(l2, 1.0 / std::sqrt(l1), 1e-12);
      EXPECT_NEAR(T1, (l1 * l1 - 1 / l1) * (psi + (1 - psi) / l1) / std::sqrt(l1), 1e-11);
    }
    for (double C : {0.5, 1.0, 10.0}) {
      ASSERT_TRUE(UniaxialState(SkalakLaw{C}, l1, &l2, &T1));
      EXPECT_NEAR(l2 * l2, (1 + C * l1 * l1) / (1 + C * std::pow(l1, 4)), 1e-12);
    }
    for (double A : {1.0, 3.0}) {
      ASSERT_TRUE(UniaxialState(EvansSkalakLaw{A}, l1, &l2, &T1));
      EXPECT_NEAR(l2 * l2 - l1 * l1 + 2 * A * l1 * l1 * l2 * l2 * (l1 * l2 - 1), 0.0, 1e-12);
      EXPECT_NEAR(T1, (l1 * l1 - l2 * l2) / (l1 * l1 * l2 * l2), 1e-11);
    }
  }
}

// Strain hardening (Sk) and softening (MR, ES) under uniaxial tension, as the paper states
// (section 2.2.2): the secant modulus T1/(l1 - 1) rises with l1 for Sk and falls for MR and ES
// over 1 < l1 <= 2 (neo-Hookean's turns up again only beyond l1 ~ 2.2).
TEST(MembraneLaw, UniaxialHardeningAndSoftening) {
  for (const MembraneLaw& law : AllLaws()) {
    const bool hardening = std::holds_alternative<SkalakLaw>(law);
    double previous = hardening ? 0.0 : 1e300;
    for (double l1 = 1.05; l1 <= 2.0 + 1e-9; l1 += 0.05) {
      double l2, T1;
      ASSERT_TRUE(UniaxialState(law, l1, &l2, &T1));
      const double secant = T1 / (l1 - 1.0);
      if (hardening) {
        EXPECT_GT(secant, previous) << LawLabel(law) << " l1 = " << l1;
      } else {
        EXPECT_LT(secant, previous) << LawLabel(law) << " l1 = " << l1;
      }
      previous = secant;
    }
  }
}

// Pure shear l1 = l, l2 = 1/l (no area change):
//   MR: T1 = (l^2 - 1)(Psi + (1 - Psi)/l^2),  Sk: T1 = l^2 (l^2 - 1),  ES: T1 = (l^2 - l^-2)/2,
// and T2 by swapping.
TEST(MembraneLaw, PureShear) {
  for (double l : {1.1, 1.5, 2.0}) {
    for (double psi : {0.0, 1.0}) {
      const PrincipalTensions t = Tensions(MooneyRivlinLaw{psi}, l, 1 / l);
      EXPECT_NEAR(t.T1, (l * l - 1) * (psi + (1 - psi) / (l * l)), 1e-13);
      EXPECT_NEAR(t.T2, (1 / (l * l) - 1) * (psi + (1 - psi) * l * l), 1e-13);
    }
    const PrincipalTensions sk = Tensions(SkalakLaw{2.0}, l, 1 / l);
    EXPECT_NEAR(sk.T1, l * l * (l * l - 1), 1e-13);
    EXPECT_NEAR(sk.T2, (1 / (l * l)) * (1 / (l * l) - 1), 1e-13);
    const PrincipalTensions es = Tensions(EvansSkalakLaw{3.0}, l, 1 / l);
    EXPECT_NEAR(es.T1, 0.5 * (l * l - 1 / (l * l)), 1e-13);
    EXPECT_NEAR(es.T2, -es.T1, 1e-13);
  }
}

// At C = 1, A = 3 and any Psi the laws share G_s and K_s = 3 G_s: to first order in the strains
// e1, e2, T1 = K_s (e1 + e2) + G_s (e1 - e2) = 4 e1 + 2 e2 for all of them, so they differ only
// at second order: the difference falls 100-fold when the strain falls 10-fold.
TEST(MembraneLaw, SameSmallDeformationResponse) {
  const std::vector<MembraneLaw> laws{SkalakLaw{1.0}, EvansSkalakLaw{3.0}, MooneyRivlinLaw{0.0},
                                      MooneyRivlinLaw{0.3}, MooneyRivlinLaw{1.0}};
  for (auto [a, b] : {std::pair{1.0, 0.0}, {1.0, -0.5}, {0.3, 0.7}}) {
    double previous = 0.0;
    for (double eps : {1e-2, 1e-3, 1e-4}) {
      const double l1 = 1 + eps * a, l2 = 1 + eps * b;
      double spread = 0.0;
      for (const MembraneLaw& law : laws) {
        const PrincipalTensions t = Tensions(law, l1, l2);
        EXPECT_NEAR(t.T1, 4 * eps * a + 2 * eps * b, 20 * eps * eps);
        spread = std::max(spread, std::abs(t.T1 - Tensions(laws[0], l1, l2).T1));
        EXPECT_NEAR(AreaModulusRatio(law), 3.0, 1e-15);
      }
      if (previous > 0.0) {
        EXPECT_NEAR(previous / spread, 100.0, 5.0) << "eps " << eps;
      }
      previous = spread;
    }
  }
}

TEST(MembraneLaw, ModuliAndBendingPoissonRatios) {
  EXPECT_DOUBLE_EQ(AreaModulusRatio(SkalakLaw{2.0}), 5.0);
  EXPECT_DOUBLE_EQ(BendingPoisson(SkalakLaw{1.0}), 0.5);
  EXPECT_DOUBLE_EQ(AreaModulusRatio(EvansSkalakLaw{2.5}), 2.5);
  EXPECT_DOUBLE_EQ(BendingPoisson(EvansSkalakLaw{3.0}), 0.5);
  EXPECT_DOUBLE_EQ(BendingPoisson(MooneyRivlinLaw{0.0}), 0.5);
  EXPECT_EQ(LawName(MooneyRivlinLaw{1.0}), "nh");
  EXPECT_EQ(LawLabel(SkalakLaw{1.0}), "Sk(C=1)");
}

TEST(MembraneLaw, RejectsParametersOutOfRange) {
  std::string error;
  EXPECT_FALSE(IsValidLaw(SkalakLaw{-0.1}, &error));
  EXPECT_FALSE(IsValidLaw(EvansSkalakLaw{0.0}, &error));
  EXPECT_FALSE(IsValidLaw(MooneyRivlinLaw{1.5}, &error));
  EXPECT_FALSE(IsValidLaw(MooneyRivlinLaw{std::nan("")}, &error));
  EXPECT_NE(error.find("Psi"), std::string::npos);
  EXPECT_TRUE(IsValidLaw(SkalakLaw{0.0}, &error));
}

// The one mapping between names, families and laws: every law of AllLaws goes to its family's
// name and back to the same law (MR at Psi = 1 is nh, and nh makes MR at Psi = 1); an unknown name
// is refused.
TEST(MembraneLaw, NamesMapBothWays) {
  for (const MembraneLaw& law : AllLaws()) {
    LawFamily family;
    ASSERT_TRUE(ParseLawFamily(LawName(law), &family)) << LawName(law);
    EXPECT_EQ(family, FamilyOf(law));
    const MembraneLaw back = MakeLaw(family, LawParameter(law));
    EXPECT_EQ(back.index(), law.index()) << LawLabel(law);
    EXPECT_EQ(LawParameter(back), LawParameter(law)) << LawLabel(law);
  }
  EXPECT_EQ(LawName(MooneyRivlinLaw{1.0}), "nh");
  EXPECT_EQ(LawParameter(MakeLaw(LawFamily::kNeoHookean, 0.3)), 1.0);
  EXPECT_STREQ(LawParameterName(LawFamily::kEvansSkalak), "A");
  EXPECT_STREQ(LawParameterName(LawFamily::kNeoHookean), "");
  LawFamily family;
  EXPECT_FALSE(ParseLawFamily("skalak", &family));
}

}  // namespace
}  // namespace capfit
