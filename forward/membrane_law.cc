#include "forward/membrane_law.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <cmath>
#include <cstdio>
#include <type_traits>
#include <variant>

#include "forward/gsl_errors.h"

namespace capfit {

const char* ToString(LawFamily family) {
  switch (family) {
    case LawFamily::kSkalak: return "sk";
    case LawFamily::kMooneyRivlin: return "mr";
    case LawFamily::kNeoHookean: return "nh";
    case LawFamily::kEvansSkalak: return "es";
  }
  return "?";
}

bool ParseLawFamily(const std::string& name, LawFamily* family) {
  for (LawFamily f : {LawFamily::kSkalak, LawFamily::kMooneyRivlin, LawFamily::kNeoHookean,
                      LawFamily::kEvansSkalak})
    if (name == ToString(f)) {
      *family = f;
      return true;
    }
  return false;
}

const char* LawParameterName(LawFamily family) {
  switch (family) {
    case LawFamily::kSkalak: return "C";
    case LawFamily::kMooneyRivlin: return "psi";
    case LawFamily::kNeoHookean: return "";
    case LawFamily::kEvansSkalak: return "A";
  }
  return "";
}

LawFamily FamilyOf(const MembraneLaw& law) {
  if (const auto* mr = std::get_if<MooneyRivlinLaw>(&law))
    return mr->psi == 1.0 ? LawFamily::kNeoHookean : LawFamily::kMooneyRivlin;
  return std::holds_alternative<SkalakLaw>(law) ? LawFamily::kSkalak : LawFamily::kEvansSkalak;
}

MembraneLaw MakeLaw(LawFamily family, double parameter) {
  switch (family) {
    case LawFamily::kSkalak: return SkalakLaw{parameter};
    case LawFamily::kMooneyRivlin: return MooneyRivlinLaw{parameter};
    case LawFamily::kNeoHookean: return MooneyRivlinLaw{1.0};
    case LawFamily::kEvansSkalak: return EvansSkalakLaw{parameter};
  }
  return SkalakLaw{parameter};
}

double LawParameter(const MembraneLaw& law) {
  if (const auto* sk = std::get_if<SkalakLaw>(&law)) return sk->C;
  if (const auto* mr = std::get_if<MooneyRivlinLaw>(&law)) return mr->psi;
  return std::get<EvansSkalakLaw>(law).A;
}

MembraneLaw WithLawParameter(const MembraneLaw& law, double parameter) {
  return std::visit(
      [parameter](auto m) -> MembraneLaw {
        if constexpr (std::is_same_v<decltype(m), SkalakLaw>)
          m.C = parameter;
        else if constexpr (std::is_same_v<decltype(m), EvansSkalakLaw>)
          m.A = parameter;
        else
          m.psi = parameter;
        return m;
      },
      law);
}

MembraneLaw BlendLaws(const MembraneLaw& a, const MembraneLaw& b, double t) {
  if (t >= 1.0) return b;
  if (a.index() != b.index()) throw std::bad_variant_access();  // laws of two kinds
  const double from = LawParameter(a);
  return WithLawParameter(a, from + t * (LawParameter(b) - from));
}

std::string LawName(const MembraneLaw& law) { return ToString(FamilyOf(law)); }

std::string LawLabel(const MembraneLaw& law) {
  char buf[64];
  if (const auto* sk = std::get_if<SkalakLaw>(&law)) {
    std::snprintf(buf, sizeof buf, "Sk(C=%g)", sk->C);
  } else if (const auto* mr = std::get_if<MooneyRivlinLaw>(&law)) {
    if (mr->psi == 1.0) return "NH";
    std::snprintf(buf, sizeof buf, "MR(Psi=%g)", mr->psi);
  } else {
    std::snprintf(buf, sizeof buf, "ES(A=%g)", std::get<EvansSkalakLaw>(law).A);
  }
  return buf;
}

bool IsValidLaw(const MembraneLaw& law, std::string* error) {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (const auto* sk = std::get_if<SkalakLaw>(&law)) {
    if (!(std::isfinite(sk->C) && sk->C >= 0.0)) return fail("Skalak C must be >= 0");
  } else if (const auto* mr = std::get_if<MooneyRivlinLaw>(&law)) {
    if (!(mr->psi >= 0.0 && mr->psi <= 1.0)) return fail("Mooney-Rivlin Psi must be in [0, 1]");
  } else if (const auto* es = std::get_if<EvansSkalakLaw>(&law)) {
    if (!(std::isfinite(es->A) && es->A > 0.0)) return fail("Evans-Skalak A must be > 0");
  }
  return true;
}

bool UniaxialState(const MembraneLaw& law, double l1, double* l2, double* T1) {
  SilenceGslErrors();
  struct Params {
    const MembraneLaw* law;
    double l1;
  } p{&law, l1};
  gsl_function F;
  F.function = [](double y, void* v) {
    const Params* q = static_cast<const Params*>(v);
    return Tensions(*q->law, q->l1, y).T2;
  };
  F.params = &p;
  // T2 < 0 for l2 -> 0 and T2 >= 0 at l2 = 1 when l1 >= 1, for all three laws.
  double lo = 1e-3, hi = 1.0;
  if (!(F.function(lo, &p) < 0.0 && F.function(hi, &p) >= 0.0)) return false;
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, lo, hi);
  int status = GSL_CONTINUE;
  for (int iter = 0; iter < 200 && status == GSL_CONTINUE; ++iter) {
    gsl_root_fsolver_iterate(s);
    lo = gsl_root_fsolver_x_lower(s);
    hi = gsl_root_fsolver_x_upper(s);
    status = gsl_root_test_interval(lo, hi, 0.0, 1e-15);
  }
  *l2 = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  *T1 = Tensions(law, l1, *l2).T1;
  return status == GSL_SUCCESS;
}

}  // namespace capfit
