#include "inverse/fit_start.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>

#include "inverse/atlas.h"
#include "inverse/profile_metrics.h"

namespace capfit {
namespace fit_internal {

bool AtlasStart(const MeasuredCapsule& c, FitLaw law, const ParameterLayout& L, const FitOptions& o,
                double sigma, std::vector<double>* x, std::string* note) {
  const Atlas* atlas = nullptr;
  for (const std::shared_ptr<const Atlas>& a : o.atlases)
    if (a && a->law == ToString(law)) {
      atlas = a.get();
      break;
    }
  const auto refuse = [&](const std::string& why) {
    *note = why + "; exact global stage";
    return false;
  };
  if (!atlas) return refuse(std::string("no atlas of law ") + ToString(law));
  const std::string name = "atlas " + atlas->source;
  if (L.flow == FlowMode::kFreeEps)
    return refuse(name + ": free eps per profile are not searched in an atlas");
  if (atlas->bending != CapsuleParameters{}.bending) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": built with bending B %g, the fit's shapes have B %g",
                  atlas->bending, CapsuleParameters{}.bending);
    return refuse(name + buf);
  }
  const std::vector<double>& sizes = atlas->axes[kAtlasSize];
  if (!(c.size >= sizes.front() - 1e-9 && c.size <= sizes.back() + 1e-9)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": the capsule's a/R %.4g is outside the atlas's range [%g, %g]",
                  c.size, sizes.front(), sizes.back());
    return refuse(name + buf);
  }
  // Nodes and cell mid-points of an axis, within [lower, upper].
  const auto lattice = [](const std::vector<double>& g, double lower, double upper) {
    std::vector<double> v;
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (i > 0) v.push_back(0.5 * (g[i - 1] + g[i]));
      v.push_back(g[i]);
    }
    v.erase(std::remove_if(v.begin(), v.end(), [&](double t) { return t < lower || t > upper; }),
            v.end());
    return v;
  };
  std::vector<std::vector<double>> values(L.free.size());
  for (std::size_t k = 0; k < L.free.size(); ++k) {
    const int idx = L.free[k];
    const FitParameter& spec = L.specs[idx];
    if (idx == 0) {
      values[k] = lattice(atlas->axes[kAtlasAlpha], spec.lower, spec.upper);
    } else if (idx == L.law_index) {
      values[k] = lattice(atlas->axes[kAtlasLawParameter], spec.lower, spec.upper);
    } else if (idx == L.modulus_index) {
      const double muV = MedianMuV(c);
      for (double e : lattice(atlas->axes[kAtlasEps], 0.0, 1e300)) {
        const double g = muV / e;
        if (g >= spec.lower && g <= spec.upper) values[k].push_back(g);
      }
    }
    if (values[k].empty())
      return refuse(name + ": no atlas value of " + L.names[idx] + " within its bounds");
  }
  ProfileDistanceOptions po;
  po.metric = o.backend == FitBackend::kNlopt ? o.metric : ProfileMetric::kRmsClosestPoint;
  double best = std::numeric_limits<double>::infinity();
  std::string first_refusal;
  int tried = 0, covered = 0;
  std::vector<std::size_t> at(values.size(), 0);
  std::vector<double> trial(values.size());
  while (true) {
    for (std::size_t k = 0; k < values.size(); ++k) trial[k] = values[k][at[k]];
    const std::vector<double> all = L.Full(trial.data());
    ++tried;
    double cost = 0.0;
    for (std::size_t i = 0; i < c.profiles.size() && std::isfinite(cost); ++i) {
      const double eps = L.Eps(c, all, i);
      const double parameter =
          L.law_index >= 0 ? all[L.law_index] : atlas->axes[kAtlasLawParameter].front();
      const AtlasShape shape = Interpolate(*atlas, {parameter, all[0], c.size, eps});
      if (shape.status != AtlasStatus::kOk) {
        if (first_refusal.empty()) first_refusal = shape.message;
        cost = std::numeric_limits<double>::infinity();
        break;
      }
      const ProfileDistance d = ComputeProfileDistance(c.profiles[i].points, shape.curve, po);
      if (d.status != ProfileStatus::kOk) {
        cost = std::numeric_limits<double>::infinity();
        break;
      }
      if (po.metric == ProfileMetric::kRmsClosestPoint)
        cost += 0.5 * PointDistances(c.profiles[i].points, shape.curve, d.offset).squaredNorm() /
                (sigma * sigma);
      else
        cost += d.value * d.value;
    }
    if (std::isfinite(cost)) {
      ++covered;
      if (cost < best) {
        best = cost;
        *x = trial;
      }
    }
    std::size_t k = 0;
    while (k < at.size() && ++at[k] == values[k].size()) at[k++] = 0;
    if (k == at.size()) break;
  }
  if (covered == 0)
    return refuse(name + ": none of its " + std::to_string(tried) +
                  " shapes covers the profiles (" + first_refusal + ")");
  std::ostringstream start;
  // (No eps is free here: free eps per profile were refused above.)
  start << name << ": start at " << DescribeStart(L, *x) << " (the best of " << covered
        << " atlas points";
  if (covered < tried) start << "; " << tried - covered << " not covered: " << first_refusal;
  start << ")";
  *note = start.str();
  return true;
}

std::vector<std::vector<double>> OtherStarts(FitLaw law, const ParameterLayout& L,
                                             const std::vector<double>& x, int count) {
  // The free parameters the search moves, each with its stiffer value: the law parameter, alpha,
  // then G_s.
  std::vector<std::pair<std::size_t, double>> moves;
  for (const int idx : {L.law_index, 0, L.modulus_index}) {
    const auto at = std::find(L.free.begin(), L.free.end(), idx);
    if (idx < 0 || at == L.free.end()) continue;
    const std::size_t k = static_cast<std::size_t>(at - L.free.begin());
    double stiff = 3.0 * x[k];  // G_s
    if (idx == 0) stiff = 0.08;
    if (idx == L.law_index)
      stiff = law == FitLaw::kSkalak ? 5.0 : law == FitLaw::kEvansSkalak ? 10.0 : 0.0;
    stiff = std::clamp(stiff, L.specs[idx].lower, L.specs[idx].upper);
    if (stiff != x[k]) moves.emplace_back(k, stiff);
  }
  // Every non-empty subset of the moves, by size, then in the order above.
  std::vector<unsigned> subsets;
  for (unsigned m = 1; m < (1u << moves.size()); ++m) subsets.push_back(m);
  std::stable_sort(subsets.begin(), subsets.end(), [](unsigned a, unsigned b) {
    return std::bitset<32>(a).count() < std::bitset<32>(b).count();
  });
  std::vector<std::vector<double>> starts;
  for (unsigned m : subsets) {
    if (static_cast<int>(starts.size()) >= count) break;
    std::vector<double> y = x;
    for (std::size_t j = 0; j < moves.size(); ++j)
      if (m & (1u << j)) y[moves[j].first] = moves[j].second;
    starts.push_back(std::move(y));
  }
  return starts;
}

std::string DescribeStart(const ParameterLayout& L, const std::vector<double>& x) {
  std::ostringstream s;
  for (std::size_t k = 0; k < L.free.size(); ++k) {
    const int idx = L.free[k];
    if (L.first_eps >= 0 && idx >= L.first_eps) continue;
    s << (s.tellp() > 0 ? ", " : "") << L.names[idx] << " " << x[k];
  }
  return s.str();
}

}  // namespace fit_internal
}  // namespace capfit
