// Membrane constitutive laws (Lefebvre & Barthes-Biesel 2007, section 2.2.2), tensions in units of
// the shear modulus G_s, as functions of the principal stretches lambda1 (meridian) and lambda2
// (parallel). Each law gives T1(l1, l2); T2 follows by swapping the arguments.
//
//   Mooney-Rivlin MR(Psi), eq. 2.9:  T1 = [l1^2 - 1/(l1 l2)^2] [Psi + l2^2 (1 - Psi)] / (l1 l2),
//     Psi in [0, 1]; Psi = 1 is neo-Hookean (NH), Psi = 0 the extreme MR law; K_s = 3 G_s.
//   Skalak Sk(C), eq. 2.10:  T1 = [l1^2 (l1^2 - 1) + C (l1 l2)^2 ((l1 l2)^2 - 1)] / (l1 l2),
//     C >= 0; K_s = G_s (1 + 2C) (eq. 2.11).
//   Evans-Skalak ES(A), eq. 2.12:  T1 = (l1^2 - l2^2)/(2 l1^2 l2^2) + A (l1 l2 - 1),
//     A > 0; K_s = A G_s (eq. 2.13).
// Bending Poisson ratio nu_s of eq. 2.14: 1/2 (MR), C/(C + 1) (Sk), (A - 1)/(A + 1) (ES).
// Isotropic pre-inflation (eq. 2.17-2.18): l1 = l2 = 1 + alpha gives the tension T0(alpha).
//
// Small value types with no I/O; MembraneLaw is a variant over them.
#ifndef CAPFIT_FORWARD_MEMBRANE_LAW_H_
#define CAPFIT_FORWARD_MEMBRANE_LAW_H_

#include <string>
#include <variant>

namespace capfit {

struct MooneyRivlinLaw {
  double psi = 1.0;  // 1: neo-Hookean
  double T1(double l1, double l2) const {
    const double j = l1 * l2;
    return (l1 * l1 - 1.0 / (j * j)) * (psi + l2 * l2 * (1.0 - psi)) / j;
  }
  double AreaModulusRatio() const { return 3.0; }
  double BendingPoisson() const { return 0.5; }
};

struct SkalakLaw {
  double C = 1.0;
  double T1(double l1, double l2) const {
    const double j2 = l1 * l1 * l2 * l2;
    return (l1 * l1 * (l1 * l1 - 1.0) + C * j2 * (j2 - 1.0)) / (l1 * l2);
  }
  double AreaModulusRatio() const { return 1.0 + 2.0 * C; }
  double BendingPoisson() const { return C / (C + 1.0); }
};

struct EvansSkalakLaw {
  double A = 3.0;
  double T1(double l1, double l2) const {
    return (l1 * l1 - l2 * l2) / (2.0 * l1 * l1 * l2 * l2) + A * (l1 * l2 - 1.0);
  }
  double AreaModulusRatio() const { return A; }
  double BendingPoisson() const { return (A - 1.0) / (A + 1.0); }
};

using MembraneLaw = std::variant<SkalakLaw, MooneyRivlinLaw, EvansSkalakLaw>;

struct PrincipalTensions {
  double T1, T2;
};

inline PrincipalTensions Tensions(const MembraneLaw& law, double l1, double l2) {
  return std::visit([&](const auto& m) { return PrincipalTensions{m.T1(l1, l2), m.T1(l2, l1)}; },
                    law);
}
// K_s / G_s.
inline double AreaModulusRatio(const MembraneLaw& law) {
  return std::visit([](const auto& m) { return m.AreaModulusRatio(); }, law);
}
inline double BendingPoisson(const MembraneLaw& law) {
  return std::visit([](const auto& m) { return m.BendingPoisson(); }, law);
}
// T0 at l1 = l2 = 1 + alpha.
inline double IsotropicTension(const MembraneLaw& law, double alpha) {
  return Tensions(law, 1.0 + alpha, 1.0 + alpha).T1;
}

// The laws by name, the one mapping between names and laws: "sk" (Skalak, parameter C), "mr"
// (Mooney-Rivlin, Psi), "nh" (neo-Hookean: MR at Psi = 1, no parameter), "es" (Evans-Skalak, A).
// A family and a parameter value make a MembraneLaw; a MembraneLaw belongs to one family (an MR
// law at Psi = 1 to nh).
enum class LawFamily { kSkalak, kMooneyRivlin, kNeoHookean, kEvansSkalak };
const char* ToString(LawFamily family);  // "sk", "mr", "nh", "es"
bool ParseLawFamily(const std::string& name, LawFamily* family);
const char* LawParameterName(LawFamily family);  // "C", "psi", "" (nh), "A"
LawFamily FamilyOf(const MembraneLaw& law);
MembraneLaw MakeLaw(LawFamily family, double parameter);  // nh ignores the parameter
double LawParameter(const MembraneLaw& law);  // C, Psi or A
// The law of the same kind with its parameter set to `parameter` (an MR law stays MR at Psi = 1,
// unlike MakeLaw(FamilyOf(law), ...)).
MembraneLaw WithLawParameter(const MembraneLaw& law, double parameter);
// The law a fraction t of the way from a to b in its parameter, a and b of the same kind (a
// continuation's path through the law parameter); b itself at t >= 1.
MembraneLaw BlendLaws(const MembraneLaw& a, const MembraneLaw& b, double t);

// ToString(FamilyOf(law)); with the parameter, e.g. "Sk(C=1)", "NH".
std::string LawName(const MembraneLaw& law);
std::string LawLabel(const MembraneLaw& law);

// Parameter range checks: C >= 0, A > 0, Psi in [0, 1] (finite).
bool IsValidLaw(const MembraneLaw& law, std::string* error);

// Uniaxial tension T2 = 0 at meridian stretch l1 >= 1: the parallel stretch l2 in (0, 1] that
// makes T2 vanish (bracketed root, GSL Brent), and T1 there. Returns false if none is found.
bool UniaxialState(const MembraneLaw& law, double l1, double* l2, double* T1);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_MEMBRANE_LAW_H_
