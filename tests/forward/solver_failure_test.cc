// Solver failure (docs/reliability.md): a forward solve that cannot give a trustworthy steady
// shape says so (status and reason) and never reports numbers as steady. Failures are injected:
// a law whose tensions overflow, a stop predicate, a wall-time limit already passed.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "forward/capsule.h"

namespace capfit {
namespace {

CapsuleParameters Skalak(double C, double eps) {
  CapsuleParameters p;
  p.law = SkalakLaw{C};
  p.alpha = 0.03;
  p.size = 0.8;
  p.eps = eps;
  return p;
}

CapsuleSolverOptions Fast() {
  CapsuleSolverOptions o;
  o.resolution.membrane_intervals = 32;
  return o;
}

// Invalid options are refused before any work, as invalid_input, the message naming the
// component's option; each component's check runs (one bad value per component).
TEST(SolverFailure, InvalidOptionsNameTheirComponent) {
  const std::vector<std::pair<std::function<void(CapsuleSolverOptions*)>, std::string>> bad = {
      {[](CapsuleSolverOptions* o) { o->resolution.membrane_intervals = 4; }, "resolution."},
      {[](CapsuleSolverOptions* o) { o->acceptance.max_tension_tail = 0.0; }, "acceptance."},
      {[](CapsuleSolverOptions* o) { o->newton.velocity_tolerance = -1.0; }, "newton."},
      {[](CapsuleSolverOptions* o) { o->continuation.min_eps_step = 1.0; }, "continuation"},
      {[](CapsuleSolverOptions* o) { o->routes.es_A = 0.0; }, "routes."},
      {[](CapsuleSolverOptions* o) { o->time_integration.window = 0.0; }, "time_integration"},
      {[](CapsuleSolverOptions* o) { o->max_wall_seconds = 0.0; }, "max_wall_seconds"},
  };
  for (const auto& [spoil, name] : bad) {
    CapsuleSolverOptions o = Fast();
    std::string error;
    ASSERT_TRUE(o.IsValid(&error)) << error;
    spoil(&o);
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_NE(error.find(name), std::string::npos) << error;
    CapsuleSolver solver(o);
    const CapsuleSolution s = solver.Solve(Skalak(1.0, 0.05));
    EXPECT_EQ(s.failure, SolveFailure::kInvalidInput) << s.message;
    EXPECT_EQ(s.operator_evaluations, 0);
  }
}

// C = 1e308 is a valid Skalak parameter (finite, >= 0), but its tensions overflow to infinity and
// the load is not finite: the solve is not_converged with that as its reason.
TEST(SolverFailure, OverflowingLawIsNotConvergedWithReason) {
  CapsuleSolver solver(Fast());
  const CapsuleSolution s = solver.Solve(Skalak(1e308, 0.05));
  EXPECT_EQ(s.status, SolveStatus::kNotConverged);
  EXPECT_EQ(s.failure, SolveFailure::kNonFinite) << s.message;
  EXPECT_NE(s.message.find("not finite"), std::string::npos) << s.message;
}

// The stop predicate (an interrupted batch, or a fit's own deadline) ends the solve within its
// first Newton iteration: not_converged, "stopped by request", and the predicate was polled.
TEST(SolverFailure, StopPredicateEndsTheSolve) {
  CapsuleSolverOptions o = Fast();
  int polls = 0;
  o.stop = [&polls] { return ++polls > 0; };
  CapsuleSolver solver(o);
  const CapsuleSolution s = solver.Solve(Skalak(1.0, 0.05));
  EXPECT_EQ(s.status, SolveStatus::kNotConverged);
  EXPECT_EQ(s.failure, SolveFailure::kStopped) << s.message;
  EXPECT_NE(s.message.find("stopped by request"), std::string::npos) << s.message;
  EXPECT_GT(polls, 0);
  EXPECT_LE(s.iterations, 1);
}

// A wall-time limit that has passed before the first iteration: the Newton continuation and the
// explicit time integration both stop with the limit as the reason.
TEST(SolverFailure, WallTimeLimitIsTheReason) {
  for (SteadyMethod method : {SteadyMethod::kNewton, SteadyMethod::kExplicit}) {
    CapsuleSolverOptions o = Fast();
    o.max_wall_seconds = 1e-9;
    o.method = method;
    CapsuleSolver solver(o);
    const CapsuleSolution s = solver.Solve(Skalak(1.0, 0.05));
    EXPECT_EQ(s.status, SolveStatus::kNotConverged);
    EXPECT_EQ(s.failure, SolveFailure::kTimeLimit) << s.message;
    EXPECT_NE(s.message.find("wall-time limit reached"), std::string::npos) << s.message;
  }
}

// The work budget ends a solve at the same point wherever it runs: a solve counts its operator
// evaluations' work exactly (EvaluationWork per evaluation at its N, so an unrefined solve's work
// is its evaluation count times (N/48)^2), the same work on a second run; a budget the solve
// needs more than ends it as work_limit after no more than the budget plus the one check
// interval's evaluations, and a budget it does not reach leaves the result as it was, bit for bit.
TEST(SolverFailure, WorkLimitIsTheReasonAndDoesNotDependOnTheMachine) {
  for (SteadyMethod method : {SteadyMethod::kNewton, SteadyMethod::kExplicit}) {
    CapsuleSolverOptions o = Fast();
    o.method = method;
    CapsuleSolver free_solver(o);
    const CapsuleSolution full = free_solver.Solve(Skalak(1.0, 0.05));
    ASSERT_EQ(full.status, SolveStatus::kSteady) << full.message;
    EXPECT_GT(full.work, 0.0);
    if (full.membrane_intervals == o.resolution.membrane_intervals) {
      EXPECT_NEAR(full.work, full.operator_evaluations * EvaluationWork(full.membrane_intervals),
                  1e-12 * full.work);  // a sum's rounding
    }
    CapsuleSolver again(o);
    EXPECT_EQ(again.Solve(Skalak(1.0, 0.05)).work, full.work);

    o.max_work = 0.5 * full.work;
    CapsuleSolver limited(o);
    const CapsuleSolution s = limited.Solve(Skalak(1.0, 0.05));
    EXPECT_EQ(s.status, SolveStatus::kNotConverged);
    EXPECT_EQ(s.failure, SolveFailure::kWorkLimit) << s.message;
    EXPECT_NE(s.message.find("work limit reached"), std::string::npos) << s.message;
    EXPECT_GT(s.work, o.max_work);
    EXPECT_LT(s.work, full.work);

    o.max_work = 2.0 * full.work;
    CapsuleSolver roomy(o);
    const CapsuleSolution r = roomy.Solve(Skalak(1.0, 0.05));
    EXPECT_EQ(r.status, SolveStatus::kSteady);
    EXPECT_EQ(r.work, full.work);
    EXPECT_EQ(r.Lx, full.Lx);
    EXPECT_EQ(r.Cr, full.Cr);
  }
  CapsuleSolverOptions bad = Fast();
  bad.max_work = -1.0;
  EXPECT_FALSE(bad.IsValid(nullptr));
}

}  // namespace
}  // namespace capfit
