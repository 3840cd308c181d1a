#include "inverse/critical_route.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "forward/capsule.h"
#include "forward/critical.h"
#include "forward/presets.h"
#include "inverse/profile_metrics.h"

namespace capfit {
namespace {

// alpha at which the increasing table eps_c(alpha) reaches e, by linear interpolation; below
// and above the table, the bounds it still gives: `below` (0 for a lower bound, the first alpha
// for an upper one) and `above` (the last alpha, or NaN: unbounded).
double InvertTable(const Eigen::VectorXd& alphas, const Eigen::VectorXd& eps_c, double e,
                   double below, double above) {
  if (e < eps_c[0]) return below;
  for (Eigen::Index k = 0; k + 1 < alphas.size(); ++k)
    if (e <= eps_c[k + 1])
      return alphas[k] + (alphas[k + 1] - alphas[k]) * (e - eps_c[k]) / (eps_c[k + 1] - eps_c[k]);
  return above;
}

}  // namespace

const char* ToString(CriticalRouteResult::Status status) {
  switch (status) {
    case CriticalRouteResult::Status::kEstimated: return "estimated";
    case CriticalRouteResult::Status::kNoTransition: return "no_transition";
    case CriticalRouteResult::Status::kFailed: return "failed";
  }
  return "?";
}

bool ParseCriticalRouteStatus(const std::string& name, CriticalRouteResult::Status* status) {
  for (auto s : {CriticalRouteResult::Status::kEstimated, CriticalRouteResult::Status::kNoTransition,
                 CriticalRouteResult::Status::kFailed})
    if (name == ToString(s)) {
      *status = s;
      return true;
    }
  return false;
}

bool CriticalRouteOptions::IsValid(std::string* error) const {
  std::string what;
  if (alphas.size() < 2 || !std::is_sorted(alphas.begin(), alphas.end()) || alphas.front() < 0.0)
    what = "critical route: alphas must be >= 0, increasing, at least two";
  CapsuleSolverOptions probe;
  if (what.empty()) ApplyPreset(preset, &probe, &what);
  if (!what.empty() && error) *error = what;
  return what.empty();
}

CriticalRouteResult EstimateAlphaFromTransition(const MeasuredCapsule& capsule,
                                                const std::vector<double>& eps,
                                                const MembraneLaw& law,
                                                const CriticalRouteOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CriticalRouteResult r;
  r.preset = options.preset;
  const auto done = [&](CriticalRouteResult::Status status, const std::string& message) {
    r.status = status;
    r.message = message;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  std::string error;
  if (!options.IsValid(&error)) return done(CriticalRouteResult::Status::kFailed, error);
  if (eps.size() != capsule.profiles.size())
    return done(CriticalRouteResult::Status::kFailed, "one eps per profile expected");
  // The measured rear curvatures in order of eps: the transition is the first sign change.
  std::vector<size_t> order(eps.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return eps[a] < eps[b]; });
  for (size_t k = 0; k + 1 < order.size(); ++k) {
    const ProfileDescriptors a = ComputeDescriptors(capsule.profiles[order[k]].points);
    const ProfileDescriptors b = ComputeDescriptors(capsule.profiles[order[k + 1]].points);
    if (a.status == ProfileStatus::kOk && b.status == ProfileStatus::kOk && a.Cr > 0.0 && b.Cr < 0.0) {
      r.eps_slug = eps[order[k]];
      r.eps_parachute = eps[order[k + 1]];
      break;
    }
  }
  if (!std::isfinite(r.eps_slug))
    return done(CriticalRouteResult::Status::kNoTransition,
                "the profiles do not turn from a convex to a concave rear");
  CapsuleSolverOptions so;
  ApplyPreset(options.preset, &so, nullptr);
  so.stop = options.stop;
  std::vector<double> alphas, eps_c;
  for (double alpha : options.alphas) {
    CapsuleParameters p;
    p.law = law;
    p.alpha = alpha;
    p.size = capsule.size;
    const CriticalResult c = FindCriticalCapillary(so, p);
    if (c.status != SolveStatus::kSteady) continue;  // e.g. no sign change below eps_max
    if (!eps_c.empty() && c.eps_c <= eps_c.back()) continue;  // keep the table monotone
    alphas.push_back(alpha);
    eps_c.push_back(c.eps_c);
  }
  if (options.stop && options.stop())
    return done(CriticalRouteResult::Status::kFailed, "stopped by request");
  r.alphas = Eigen::Map<const Eigen::VectorXd>(alphas.data(), alphas.size());
  r.eps_c = Eigen::Map<const Eigen::VectorXd>(eps_c.data(), eps_c.size());
  if (r.alphas.size() < 2)
    return done(CriticalRouteResult::Status::kFailed, "eps_c(alpha) could not be tabulated");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.alpha_low = InvertTable(r.alphas, r.eps_c, r.eps_slug, 0.0, r.alphas[r.alphas.size() - 1]);
  r.alpha_high = InvertTable(r.alphas, r.eps_c, r.eps_parachute, r.alphas[0], nan);
  char buf[200];
  std::snprintf(buf, sizeof buf, "eps_c in (%.4g, %.4g): alpha in (%.4g, %s)", r.eps_slug,
                r.eps_parachute, r.alpha_low,
                std::isfinite(r.alpha_high) ? std::to_string(r.alpha_high).c_str()
                                            : "beyond the table");
  return done(CriticalRouteResult::Status::kEstimated, buf);
}

}  // namespace capfit
