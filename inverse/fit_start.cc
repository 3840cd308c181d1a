#include "inverse/fit_start.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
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
      po.crossing_scale = c.profiles[i].crossing_scale;
      const ProfileDistance d = ComputeProfileDistance(c.profiles[i].points, shape.curve, po);
      if (d.status != ProfileStatus::kOk) {
        cost = std::numeric_limits<double>::infinity();
        break;
      }
      if (po.metric == ProfileMetric::kRmsClosestPoint)
        cost += 0.5 * PointDistances(c.profiles[i].Samples(), shape.curve, d.offset).squaredNorm() /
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
  // The free parameters the search moves, each with its stiffer values (levels 1, 2, ...): the
  // law parameter, alpha (8%, then its upper bound), then G_s. Clamped values equal to x's, or to
  // a lower level's, are dropped.
  std::vector<std::pair<std::size_t, std::vector<double>>> moves;
  for (const int idx : {L.law_index, 0, L.modulus_index}) {
    const auto at = std::find(L.free.begin(), L.free.end(), idx);
    if (idx < 0 || at == L.free.end()) continue;
    const std::size_t k = static_cast<std::size_t>(at - L.free.begin());
    std::vector<double> stiff{3.0 * x[k]};  // G_s
    if (idx == 0) stiff = {0.08, L.specs[0].upper};
    if (idx == L.law_index)
      stiff = {law == FitLaw::kSkalak ? 5.0 : law == FitLaw::kEvansSkalak ? 10.0 : 0.0};
    std::vector<double> levels;
    for (double v : stiff) {
      v = std::clamp(v, L.specs[idx].lower, L.specs[idx].upper);
      if (v != x[k] && (levels.empty() || v != levels.back())) levels.push_back(v);
    }
    if (!levels.empty()) moves.emplace_back(k, std::move(levels));
  }
  // Every combination of levels but x itself, counted with the first move as the fastest digit,
  // then ordered by the sum of the levels (the least moved first).
  std::vector<std::vector<std::size_t>> combos;
  std::vector<std::size_t> level(moves.size(), 0);
  for (;;) {
    std::size_t j = 0;
    while (j < moves.size() && ++level[j] > moves[j].second.size()) level[j++] = 0;
    if (j == moves.size()) break;
    combos.push_back(level);
  }
  const auto rank = [](const std::vector<std::size_t>& c) {
    return std::accumulate(c.begin(), c.end(), std::size_t{0});
  };
  std::stable_sort(combos.begin(), combos.end(),
                   [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  // The stiffest corner is always among them, last: when it has no steady shape either, no
  // start within the bounds is stiffer.
  if (count > 0 && static_cast<int>(combos.size()) > count) {
    combos[static_cast<std::size_t>(count) - 1] = combos.back();
    combos.resize(static_cast<std::size_t>(count));
  }
  std::vector<std::vector<double>> starts;
  for (const std::vector<std::size_t>& c : combos) {
    if (static_cast<int>(starts.size()) >= count) break;
    std::vector<double> y = x;
    for (std::size_t j = 0; j < moves.size(); ++j)
      if (c[j] > 0) y[moves[j].first] = moves[j].second[c[j] - 1];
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
