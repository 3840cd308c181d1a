// Solver failure inside a fit (docs/reliability.md): a forward solve that fails is an infeasible
// point counted by reason, a non-finite start is refused, and the wall-time limit and the stop
// predicate end the fit as not_converged with their reason, for both backends. Failures are
// injected through the options (extreme law parameter, limits) or the measured data (mu V).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "forward/presets.h"
#include "inverse/fit.h"
#include "inverse/fit_residual.h"

namespace capfit {
namespace {

// Any valid capsule: the fits below fail before its shape matters. Two half-circles of radius
// 0.8 (the inflated sphere's profile) with known eps.
MeasuredCapsule Circles() {
  MeasuredCapsule c;
  c.id = "circles";
  c.size = 0.8;
  for (double eps : {0.02, 0.04}) {
    MeasuredProfile m;
    m.name = "eps" + std::to_string(eps);
    m.eps = eps;
    m.points.resize(2, 41);
    for (int j = 0; j <= 40; ++j)
      m.points.col(j) << 0.8 * std::cos(M_PI * j / 40), 0.8 * std::sin(M_PI * j / 40);
    c.profiles.push_back(m);
  }
  return c;
}

FitOptions Options(FitBackend backend) {
  FitOptions o;
  o.backend = backend;
  o.preset = "fast";
  o.global_evaluations = 5;
  o.critical_route = false;
  return o;
}

int Sum(const LawFit& f) { return std::accumulate(f.failures.begin(), f.failures.end(), 0); }
int Count(const LawFit& f, EvaluationFailure why) { return f.failures[static_cast<int>(why)]; }

// A Skalak C of 1e308 overflows the tensions: the initial point is infeasible, and so are the two
// other starts (alpha 8% and 25%; C, fixed by its bounds, cannot move: FitOptions::starts), so the
// law is not_converged (no numbers as results: no parameters, cost or AIC), and each failed
// evaluation is counted as non_finite. The profiles are listed largest eps first, so that the
// first solves (in order of eps) fail at the second profile and skip the first: the reason is
// counted all the same.
TEST(FitFailure, OverflowingLawParameterIsCountedNonFinite) {
  FitOptions o = Options(FitBackend::kCeres);
  o.skalak_C = {1e308, 1e308, 1e308};
  MeasuredCapsule c = Circles();
  std::swap(c.profiles[0], c.profiles[1]);
  const LawFit f = FitLawToCapsule(c, FitLaw::kSkalak, o);
  EXPECT_EQ(f.status, FitStatus::kNotConverged) << f.message;
  EXPECT_NE(f.message.find("no steady shape at any of 3 starts (alpha 0.03, C 1e+308: "
                           "non_finite at eps 0.02; alpha 0.08, C 1e+308: non_finite at eps 0.02; "
                           "alpha 0.25, C 1e+308: non_finite at eps 0.02)"),
            std::string::npos)
      << f.message;
  EXPECT_TRUE(std::isnan(f.cost) && std::isnan(f.aic) && std::isnan(f.alpha) &&
              std::isnan(f.law_parameter) && std::isnan(f.Ks_over_Gs));
  EXPECT_EQ(f.failed_evaluations, 3);
  EXPECT_EQ(Count(f, EvaluationFailure::kNonFinite), 3) << f.failure_summary;
  EXPECT_EQ(Sum(f), f.failed_evaluations);
  // With one start, only the given one is tried.
  o.starts = 1;
  const LawFit one = FitLawToCapsule(c, FitLaw::kSkalak, o);
  EXPECT_NE(one.message.find("no steady shape at any of 1 starts"), std::string::npos)
      << one.message;
  EXPECT_EQ(one.failed_evaluations, 1);
}

// mu V of 1e308 makes the guessed G_s (median mu V / 0.05) infinite: refused as invalid input
// naming G_s, before any solve, rather than fitting eps = mu V / inf = 0.
TEST(FitFailure, NonFiniteGuessedModulusIsRefused) {
  MeasuredCapsule c = Circles();
  for (MeasuredProfile& p : c.profiles) {
    p.eps = std::numeric_limits<double>::quiet_NaN();
    p.mu_V = 1e308;
  }
  const LawFit f = FitLawToCapsule(c, FitLaw::kSkalak, Options(FitBackend::kCeres));
  EXPECT_EQ(f.status, FitStatus::kInvalidInput);
  EXPECT_NE(f.message.find("G_s"), std::string::npos) << f.message;
  EXPECT_EQ(f.evaluations, 0);
}

// A wall-time limit shorter than the first cold continuation (fast preset: about a second):
// the solve in progress is stopped, the fit is not_converged with "wall-time limit" as its
// reason, the failed evaluation is counted as time_limit, and no profile is reported.
TEST(FitFailure, WallTimeLimitEndsTheFit) {
  FitOptions o = Options(FitBackend::kCeres);
  o.max_wall_seconds = 1e-3;
  const LawFit f = FitLawToCapsule(Circles(), FitLaw::kSkalak, o);
  EXPECT_EQ(f.status, FitStatus::kNotConverged);
  EXPECT_EQ(f.message.rfind("wall-time limit", 0), 0u) << f.message;
  EXPECT_EQ(Count(f, EvaluationFailure::kTimeLimit), 1) << f.failure_summary;
  EXPECT_EQ(Sum(f), f.failed_evaluations);
  EXPECT_TRUE(f.profiles.empty());
  EXPECT_TRUE(std::isnan(f.aic));
}

// The stop predicate (capfit fit's SIGINT) before the first evaluation: "stopped by request",
// counted as stopped.
TEST(FitFailure, StopPredicateEndsTheFit) {
  FitOptions o = Options(FitBackend::kCeres);
  o.stop = [] { return true; };
  const LawFit f = FitLawToCapsule(Circles(), FitLaw::kSkalak, o);
  EXPECT_EQ(f.status, FitStatus::kNotConverged);
  EXPECT_EQ(f.message.rfind("stopped by request", 0), 0u) << f.message;
  EXPECT_EQ(Count(f, EvaluationFailure::kStopped), 1);
  EXPECT_EQ(f.failed_evaluations, 1);
}

// The same once the optimiser runs, for each backend: at eps = 0 every solve is the inflated
// sphere (no solver iterations, so the predicate is polled once per residual evaluation, and
// by the optimiser); it turns true after the initial, feasible evaluation. Ceres (iteration
// callback, failed evaluation) and NLopt (force-stop) both end not_converged, "stopped by
// request", without the final evaluation at the result.
TEST(FitFailure, StopDuringTheOptimisationEndsBothBackends) {
  MeasuredCapsule c = Circles();
  for (MeasuredProfile& p : c.profiles) p.eps = 0.0;
  for (FitBackend backend : {FitBackend::kCeres, FitBackend::kNlopt}) {
    FitOptions o = Options(backend);
    int polls = 0;
    o.stop = [&polls] { return ++polls > 1; };
    const LawFit f = FitLawToCapsule(c, FitLaw::kSkalak, o);
    EXPECT_EQ(f.status, FitStatus::kNotConverged) << ToString(backend);
    EXPECT_EQ(f.message.rfind("stopped by request", 0), 0u) << f.message;
    EXPECT_GE(f.evaluations, 1) << ToString(backend);
    EXPECT_EQ(Sum(f), f.failed_evaluations) << ToString(backend);
    EXPECT_TRUE(f.profiles.empty()) << ToString(backend);
  }
}

// The starts' first pass limits each forward solve to start_solve_work; a start that reached
// it is tried again with the full limit only when no start had a steady shape at every profile.
// With a limit no solve meets, every start fails the first pass as work_limit, and the second
// pass gives the first start back: the fit is the one without the first pass, to the last bit
// (a solve does not depend on its limit unless it reaches it).
TEST(FitFailure, StartsTimedOutInTheFirstPassAreTriedAgain) {
  const MeasuredCapsule c = Circles();
  const FitOptions o = Options(FitBackend::kCeres);
  const LawFit normal = FitLawToCapsule(c, FitLaw::kSkalak, o);
  ASSERT_EQ(normal.status, FitStatus::kConverged) << normal.message;
  FitOptions quick = o;
  quick.start_solve_work = 1e-9;
  const LawFit f = FitLawToCapsule(c, FitLaw::kSkalak, quick);
  ASSERT_EQ(f.status, FitStatus::kConverged) << f.message;
  EXPECT_EQ(f.alpha, normal.alpha);
  EXPECT_EQ(f.law_parameter, normal.law_parameter);
  EXPECT_EQ(f.cost, normal.cost);
  // Four starts (alpha 3% and 8% or 25%, C 1 and 5) each failed once in the first pass.
  EXPECT_EQ(Count(f, EvaluationFailure::kWorkLimit), 4) << f.failure_summary;
  EXPECT_EQ(f.failed_evaluations, normal.failed_evaluations + 4);
  EXPECT_NE(f.message.find("start at alpha 0.03, C 1 (start 1; no steady shape at: alpha 0.03, "
                           "C 1: work_limit at eps 0.02 (1e-09 work units per solve); "),
            std::string::npos)
      << f.message;
  quick.start_solve_work = 0.0;
  EXPECT_FALSE(quick.IsValid(nullptr));
}

// The reasons' names round-trip, and a negative, unrepresentable or infinite limit is refused.
TEST(FitFailure, ReasonNamesAndLimitValidity) {
  for (int k = 0; k < kEvaluationFailureKinds; ++k) {
    EvaluationFailure parsed;
    ASSERT_TRUE(ParseEvaluationFailure(ToString(static_cast<EvaluationFailure>(k)), &parsed));
    EXPECT_EQ(static_cast<int>(parsed), k);
  }
  FitOptions o;
  o.max_wall_seconds = 0.0;  // no limit
  EXPECT_TRUE(o.IsValid(nullptr));
  for (double bad : {-1.0, 1e300, std::numeric_limits<double>::infinity()}) {
    o.max_wall_seconds = bad;
    EXPECT_FALSE(o.IsValid(nullptr)) << bad;
  }
  o.max_wall_seconds = 0.0;
  o.starts = 0;  // at least the given start
  EXPECT_FALSE(o.IsValid(nullptr));
}

// A failed solve's typed reason maps onto the fit's: the one physical verdict (a located fold) is
// no_steady_state, the solver's own limits keep their names, and what the fit cannot act on
// (stalls, bounds, singular systems) is not_converged. Every SolveFailure has a mapping.
TEST(FitFailure, MapsSolveFailures) {
  EXPECT_EQ(EvaluationFailureOf(SolveFailure::kFold), EvaluationFailure::kNoSteadyState);
  EXPECT_EQ(EvaluationFailureOf(SolveFailure::kUnderResolved), EvaluationFailure::kUnderResolved);
  EXPECT_EQ(EvaluationFailureOf(SolveFailure::kUnstable), EvaluationFailure::kUnstable);
  EXPECT_EQ(EvaluationFailureOf(SolveFailure::kTimeLimit), EvaluationFailure::kTimeLimit);
  EXPECT_EQ(EvaluationFailureOf(SolveFailure::kWorkLimit), EvaluationFailure::kWorkLimit);
  EXPECT_EQ(EvaluationFailureOf(SolveFailure::kStopped), EvaluationFailure::kStopped);
  EXPECT_EQ(EvaluationFailureOf(SolveFailure::kNonFinite), EvaluationFailure::kNonFinite);
  for (SolveFailure f : {SolveFailure::kStalled, SolveFailure::kOutOfBounds,
                         SolveFailure::kSingular, SolveFailure::kInvalidInput})
    EXPECT_EQ(EvaluationFailureOf(f), EvaluationFailure::kNotConverged) << ToString(f);
  for (int k = 0; k < kSolveFailureKinds; ++k) {
    SolveFailure parsed = SolveFailure::kNone;
    ASSERT_TRUE(ParseSolveFailure(ToString(static_cast<SolveFailure>(k)), &parsed)) << k;
    EXPECT_EQ(static_cast<int>(parsed), k);
  }
}

// failure_summary groups failures by their message up to the numbers: two unstable equilibria
// with different growth rates are one group, as are two stalls at different eps.
TEST(FitFailure, GroupsMessagesWithoutTheirNumbers) {
  EXPECT_EQ(FailureGroup("converged to an unstable equilibrium (compressive tension, growth rate "
                         "2.1 V/R): the physical shape buckles away from it"),
            "converged to an unstable equilibrium");
  EXPECT_EQ(FailureGroup("converged but under-resolved with N = 48 (spectral tail: geometry "
                         "5.7e-04, tension 2.4e-02; nodes 1.0 times denser at theta = 0.00)"),
            "converged but under-resolved with N = 48");
  EXPECT_EQ(FailureGroup("continuation stopped: last steady eps = 0.020962 (dLx/deps = 0 there)"),
            "continuation stopped");
  EXPECT_EQ(FailureGroup("wall-time limit reached"), "wall-time limit reached");
}

// The residual recalls a successful evaluation at exactly the same parameters: its residuals
// bit for bit, without solving (the evaluation count stays; so does a repeated Evaluate's),
// also after other points moved the warm starts; a point it never evaluated, or one whose
// evaluation failed, is not recalled.
// This is what the fit's result is taken from (fit_residual.h, Recall).
TEST(FitResidual, RecallsAnEvaluatedPointExactly) {
  const MeasuredCapsule c = Circles();
  const FitOptions o = Options(FitBackend::kCeres);
  const fit_internal::ParameterLayout L = fit_internal::MakeLayout(c, FitLaw::kSkalak, o);
  CapsuleSolverOptions so;
  ASSERT_TRUE(ApplyPreset("fast", &so, nullptr));
  const fit_internal::HaltCheck halt;
  fit_internal::FitResidual residual(c, FitLaw::kSkalak, L, so, 1.0, 1, &halt);
  std::vector<double> x0;
  for (int k : L.free) x0.push_back(L.specs[k].initial);
  std::vector<double> r0(residual.points()), r(residual.points());
  ASSERT_TRUE(residual.Evaluate(x0.data(), r0.data()));
  std::vector<double> x1 = x0;
  x1[0] += 0.01;  // alpha 4%: other steady shapes
  ASSERT_TRUE(residual.Evaluate(x1.data(), r.data()));
  const int evaluations = residual.evaluations();
  // Evaluated again (as Ceres does at an accepted step), x0 is answered from memory.
  ASSERT_TRUE(residual.Evaluate(x0.data(), r.data()));
  EXPECT_EQ(r, r0);
  EXPECT_EQ(residual.evaluations(), evaluations);
  EXPECT_EQ(residual.repeated(), 1);
  std::vector<ProfileFit> fits;
  ASSERT_TRUE(residual.Recall(x0.data(), r.data(), &fits));
  EXPECT_EQ(r, r0);
  ASSERT_EQ(fits.size(), c.profiles.size());
  EXPECT_EQ(fits[0].model.status, SolveStatus::kSteady);
  EXPECT_EQ(residual.evaluations(), evaluations);
  std::vector<double> x2 = x0;
  x2[0] += 0.02;
  EXPECT_FALSE(residual.Recall(x2.data(), r.data(), &fits));
  std::vector<double> bad = x0;
  bad[0] = std::nan("");
  EXPECT_FALSE(residual.Evaluate(bad.data(), r.data()));
  EXPECT_FALSE(residual.Recall(bad.data(), r.data(), &fits));
  residual.Forget();
  EXPECT_FALSE(residual.Recall(x0.data(), r.data(), &fits));
}

}  // namespace
}  // namespace capfit
