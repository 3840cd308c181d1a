#include "forward/solve_cost.h"

#include <gtest/gtest.h>

namespace capfit {
namespace {

// Exclusive attribution: a nested scope's time is its own, the enclosing component resumes after
// it, and a component never entered gets nothing; the components sum to the time since the meter
// started (bounded by the test's own clock readings around it).
TEST(SolveCost, ScopesAttributeExclusiveTime) {
  const auto before = CostMeter::Clock::now();
  CostMeter meter;
  {
    CostMeter::Scope outer(&meter, SolveComponent::kJacobian);
    { CostMeter::Scope inner(&meter, SolveComponent::kMembrane); }
    CostMeter::Scope null(nullptr, SolveComponent::kStability);  // times nothing
  }
  meter.CountSensitivityEvaluation();
  const SolveCost cost = meter.Read();
  const double elapsed = std::chrono::duration<double>(CostMeter::Clock::now() - before).count();
  EXPECT_GT(cost[SolveComponent::kJacobian], 0.0);
  EXPECT_GT(cost[SolveComponent::kMembrane], 0.0);
  EXPECT_EQ(cost[SolveComponent::kStability], 0.0);
  EXPECT_EQ(cost[SolveComponent::kLinearSolve], 0.0);
  EXPECT_LE(cost.Total(), elapsed);
  EXPECT_EQ(cost.sensitivity_evaluations, 1);
}

TEST(SolveCost, BriefReportListsSharesLargestFirst) {
  SolveCost cost;
  cost[SolveComponent::kBoundaryIntegrals] = 0.6;
  cost[SolveComponent::kContainer] = 0.3;
  cost[SolveComponent::kOther] = 0.1;
  EXPECT_EQ(cost.BriefReport().rfind("boundary_integrals 60%, container 30%, other 10%", 0), 0u)
      << cost.BriefReport();
  for (int c = 0; c < kSolveComponents; ++c)
    EXPECT_NE(std::string(ToString(static_cast<SolveComponent>(c))), "unknown");
}

}  // namespace
}  // namespace capfit
