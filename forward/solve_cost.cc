#include "forward/solve_cost.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace capfit {

const char* ToString(SolveComponent c) {
  switch (c) {
    case SolveComponent::kOther:
      return "other";
    case SolveComponent::kMembrane:
      return "membrane";
    case SolveComponent::kBoundaryIntegrals:
      return "boundary_integrals";
    case SolveComponent::kContainer:
      return "container";
    case SolveComponent::kJacobian:
      return "jacobian";
    case SolveComponent::kLinearSolve:
      return "linear_solve";
    case SolveComponent::kStability:
      return "stability";
  }
  return "unknown";
}

SolveCost& SolveCost::operator+=(const SolveCost& other) {
  for (int c = 0; c < kSolveComponents; ++c) seconds[c] += other.seconds[c];
  sensitivity_evaluations += other.sensitivity_evaluations;
  return *this;
}

double SolveCost::Total() const { return std::accumulate(seconds.begin(), seconds.end(), 0.0); }

std::string SolveCost::BriefReport() const {
  std::array<int, kSolveComponents> order;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [this](int a, int b) { return seconds[a] > seconds[b]; });
  const double total = Total();
  std::string out;
  for (int c : order) {
    char part[64];
    std::snprintf(part, sizeof part, "%s%s %.0f%%", out.empty() ? "" : ", ",
                  ToString(static_cast<SolveComponent>(c)),
                  total > 0.0 ? 100.0 * seconds[c] / total : 0.0);
    out += part;
  }
  return out;
}

SolveComponent CostMeter::Switch(SolveComponent c) {
  const Clock::time_point now = Clock::now();
  cost_[current_] += std::chrono::duration<double>(now - since_).count();
  since_ = now;
  const SolveComponent previous = current_;
  current_ = c;
  return previous;
}

SolveCost CostMeter::Read() {
  Switch(current_);
  return cost_;
}

}  // namespace capfit
