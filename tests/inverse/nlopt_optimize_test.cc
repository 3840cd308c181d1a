// NLopt 2.7.1's C++ API throws from opt::optimize after it has updated the point in place
// (nlopt.hpp: nlopt_optimize, then mythrow): on roundoff_limited, whose point NLopt's manual calls
// usually still useful, and on forced_stop. OptimizeKeepingPoint (inverse/fit_backends.h) keeps
// that point and rethrows the exception the objective stored before it force-stopped (pagmo2's
// nlopt.cpp pattern: nothing crosses the C callback). BOBYQA on f = (x - 1)^2 + (y + 2)^2 from
// (0, 0), f = 5, interrupted after 30 evaluations: the point kept must be better than the start
// (BOBYQA's 30th evaluation is well into its descent) and f there must be the value returned.
#include <gtest/gtest.h>

#include <exception>
#include <nlopt.hpp>
#include <set>
#include <string>
#include <stdexcept>
#include <utility>
#include <vector>

#include "inverse/fit_backends.h"

namespace capfit {
namespace {

enum class Interrupt { kRoundoff, kStoredError, kForceStop };

struct Objective {
  Interrupt interrupt;
  nlopt::opt* opt = nullptr;
  std::exception_ptr error;
  int calls = 0;

  static double F(const double* x) { return (x[0] - 1) * (x[0] - 1) + (x[1] + 2) * (x[1] + 2); }
  static double Call(unsigned, const double* x, double*, void* data) {
    auto* self = static_cast<Objective*>(data);
    if (++self->calls == 30) {
      switch (self->interrupt) {
        case Interrupt::kRoundoff:
          throw nlopt::roundoff_limited();  // caught by NLopt's wrapper
        case Interrupt::kStoredError:
          self->error = std::make_exception_ptr(std::runtime_error("the objective failed"));
          self->opt->force_stop();
          return 1e12;
        case Interrupt::kForceStop:
          self->opt->force_stop();
          return 1e12;
      }
    }
    return F(x);
  }
};

nlopt::result Interrupted(Interrupt interrupt, std::vector<double>* x, double* value) {
  nlopt::opt opt(nlopt::LN_BOBYQA, 2);
  Objective objective{interrupt, &opt, nullptr, 0};
  opt.set_lower_bounds({-5.0, -5.0});
  opt.set_upper_bounds({5.0, 5.0});
  opt.set_min_objective(&Objective::Call, &objective);
  opt.set_xtol_rel(1e-12);
  opt.set_maxeval(1000);
  *x = {0.0, 0.0};
  *value = 1e12;
  return fit_internal::OptimizeKeepingPoint(opt, objective.error, x, value);
}

TEST(NloptOptimize, KeepsTheImprovedPointWhenRoundoffLimitedOrForceStopped) {
  for (const auto& [interrupt, result] : {std::pair{Interrupt::kRoundoff, nlopt::ROUNDOFF_LIMITED},
                                          std::pair{Interrupt::kForceStop, nlopt::FORCED_STOP}}) {
    std::vector<double> x;
    double value;
    EXPECT_EQ(Interrupted(interrupt, &x, &value), result);
    EXPECT_LT(value, 5.0);
    EXPECT_DOUBLE_EQ(value, Objective::F(x.data()));
  }
}

TEST(NloptOptimize, RethrowsTheObjectivesStoredException) {
  std::vector<double> x;
  double value;
  try {
    Interrupted(Interrupt::kStoredError, &x, &value);
    FAIL() << "the stored exception was not rethrown";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the objective failed");
  }
}

// Every NLopt result code: its stopping criteria and roundoff_limited (after OptimizeKeepingPoint
// kept the improved point, above) are a usable stage, so the fit converges on that point; a
// forced stop (the fit's halt, reported by the caller) and NLopt's failures are not. Each has its
// own name for the fit's message.
TEST(NloptOptimize, EveryResultCodeIsClassified) {
  const std::pair<nlopt::result, bool> codes[] = {
      {nlopt::SUCCESS, true},          {nlopt::STOPVAL_REACHED, true},
      {nlopt::FTOL_REACHED, true},     {nlopt::XTOL_REACHED, true},
      {nlopt::MAXEVAL_REACHED, true},  {nlopt::MAXTIME_REACHED, true},
      {nlopt::ROUNDOFF_LIMITED, true}, {nlopt::FORCED_STOP, false},
      {nlopt::FAILURE, false},         {nlopt::INVALID_ARGS, false},
      {nlopt::OUT_OF_MEMORY, false}};
  std::set<std::string> names;
  for (const auto& [code, usable] : codes) {
    const fit_internal::NloptStageOutcome outcome = fit_internal::ClassifyNloptResult(code);
    EXPECT_EQ(outcome.usable, usable) << outcome.name;
    EXPECT_TRUE(names.insert(outcome.name).second) << outcome.name;
  }
  EXPECT_NE(std::string(fit_internal::ClassifyNloptResult(nlopt::ROUNDOFF_LIMITED).name)
                .find("point kept"),
            std::string::npos);
}

}  // namespace
}  // namespace capfit
