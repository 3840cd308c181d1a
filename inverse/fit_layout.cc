#include "inverse/fit_layout.h"

#include <algorithm>
#include <cmath>

namespace capfit {
namespace fit_internal {
namespace {

FlowMode ChooseFlowMode(const MeasuredCapsule& c, const FitOptions& o) {
  const auto all = [&](auto has) { return std::all_of(c.profiles.begin(), c.profiles.end(), has); };
  if (!o.free_eps && all([](const MeasuredProfile& p) { return std::isfinite(p.eps); }))
    return FlowMode::kKnownEps;
  if (all([](const MeasuredProfile& p) { return std::isfinite(p.mu_V); }))
    return FlowMode::kSharedModulus;
  return FlowMode::kFreeEps;
}

const FitParameter* LawParameterSpec(FitLaw law, const FitOptions& o) {
  switch (law) {
    case FitLaw::kSkalak:
      return &o.skalak_C;
    case FitLaw::kEvansSkalak:
      return &o.evans_A;
    case FitLaw::kMooneyRivlin:
      return &o.mooney_psi;
    case FitLaw::kNeoHookean:
      return nullptr;
  }
  return nullptr;
}

}  // namespace

double MedianMuV(const MeasuredCapsule& c) {
  std::vector<double> muV;
  for (const MeasuredProfile& p : c.profiles) muV.push_back(p.mu_V);
  std::sort(muV.begin(), muV.end());
  return muV[muV.size() / 2];
}

ParameterLayout MakeLayout(const MeasuredCapsule& c, FitLaw law, const FitOptions& o) {
  ParameterLayout L;
  L.flow = ChooseFlowMode(c, o);
  L.names.push_back("alpha");
  L.specs.push_back(o.alpha);
  if (const FitParameter* spec = LawParameterSpec(law, o)) {
    L.law_index = static_cast<int>(L.specs.size());
    L.names.push_back(LawParameterName(law));
    L.specs.push_back(*spec);
  }
  if (L.flow == FlowMode::kSharedModulus) {
    FitParameter g = o.shear_modulus;
    if (!(g.initial > 0.0)) {
      // Guess: the median profile at eps = 0.05, a moderate parachute-onset flow strength.
      g.initial = MedianMuV(c) / 0.05;
      g.lower = g.initial / 30.0;
      g.upper = g.initial * 30.0;
    }
    L.modulus_index = static_cast<int>(L.specs.size());
    L.names.push_back("G_s");
    L.specs.push_back(g);
  } else {
    L.first_eps = static_cast<int>(L.specs.size());
    for (const MeasuredProfile& p : c.profiles) {
      const bool known = std::isfinite(p.eps);
      L.names.push_back("eps[" + p.name + "]");
      L.specs.push_back({known ? p.eps : 0.05, 1e-3, 1.0, L.flow == FlowMode::kKnownEps});
    }
  }
  for (size_t i = 0; i < L.specs.size(); ++i)
    if (!L.specs[i].fixed) L.free.push_back(static_cast<int>(i));
  return L;
}
}  // namespace fit_internal
}  // namespace capfit
