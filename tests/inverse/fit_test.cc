// The fit (fit.h) on synthetic profiles with known parameters: the model's own steady shapes,
// sampled at the measured points' density, must give back the parameters that made them; and
// its residual's warm solves at the standard preset (fit_residual.h).
#include "inverse/fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "data/measured_capsule_io.h"
#include "forward/presets.h"
#include "inverse/fit_layout.h"
#include "inverse/fit_residual.h"
#include "tests/inverse/shapes.h"

namespace capfit {
namespace {

// Profiles of a capsule from forward solves at the fast preset (the fit's preset below, so that
// the truth is an exact minimum), 80 points each, with Gaussian noise of std sigma normal-ish
// (isotropic) to the curve.
MeasuredCapsule Synthetic(const MembraneLaw& law, double alpha, double size,
                          const std::vector<double>& eps, double sigma, double modulus) {
  CapsuleSolverOptions o;
  std::string error;
  EXPECT_TRUE(ApplyPreset("fast", &o, &error)) << error;
  CapsuleSolver solver(o);
  MeasuredCapsule c;
  c.id = "synthetic";
  c.size = size;
  c.sigma = sigma > 0.0 ? sigma : std::numeric_limits<double>::quiet_NaN();
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  CapsuleSolution previous;
  for (double e : eps) {
    CapsuleParameters p;
    p.law = law;
    p.alpha = alpha;
    p.size = size;
    p.eps = e;
    previous = solver.Solve(p, previous);
    EXPECT_EQ(previous.status, SolveStatus::kSteady) << previous.message;
    MeasuredProfile m;
    m.name = "eps" + std::to_string(e);
    m.points = CapsuleSolver::ProfileCurve(previous, 80);
    if (sigma > 0.0)
      for (Eigen::Index j = 1; j + 1 < m.points.cols(); ++j)
        m.points.col(j) += Eigen::Vector2d(noise(random), noise(random));
    m.points.row(0).array() += 0.123;  // the capsule's place in the frame is arbitrary
    if (modulus > 0.0) m.mu_V = e * modulus;
    else m.eps = e;
    c.profiles.push_back(m);
  }
  return c;
}

FitOptions Options(FitBackend backend) {
  FitOptions o;
  o.backend = backend;
  o.preset = "fast";
  o.alpha.initial = 0.06;
  o.skalak_C.initial = 2.0;
  return o;
}

// Known eps, alpha and C free, digitisation noise sigma = 0.003 R (known): both backends return
// the truth (alpha = 3%, C = 1) within four of their standard errors, and the point RMS is sigma
// (to the 10% a sample of 160 points allows).
TEST(Fit, RecoversSkalakParametersWithKnownEps) {
  const double sigma = 0.003;
  const MeasuredCapsule c = Synthetic(SkalakLaw{1.0}, 0.03, 0.8, {0.02, 0.1}, sigma, 0.0);
  for (FitBackend backend : {FitBackend::kCeres, FitBackend::kNlopt}) {
    FitOptions o = Options(backend);
    o.global_evaluations = 15;  // DIRECT-L's coarse stage: cold solves far apart, the costly part
    const LawFit f = FitLawToCapsule(c, FitLaw::kSkalak, o);
    ASSERT_EQ(f.status, FitStatus::kConverged) << ToString(backend) << ": " << f.message;
    std::printf("%s: alpha %.5f +- %.5f, C %.4f +- %.4f, rms %.2e, %d evaluations, %.1f s; %s\n",
                ToString(backend), f.alpha, f.alpha_error, f.law_parameter,
                f.law_parameter_error, f.rms, f.evaluations, f.wall_seconds, f.message.c_str());
    EXPECT_NEAR(f.alpha, 0.03, 4 * f.alpha_error) << ToString(backend);
    EXPECT_NEAR(f.law_parameter, 1.0, 4 * f.law_parameter_error) << ToString(backend);
    EXPECT_LT(f.alpha_error, 0.005);
    EXPECT_NEAR(f.rms, sigma, 0.1 * sigma);
    for (const ProfileFit& p : f.profiles) EXPECT_NEAR(p.offset, 0.123, 1e-3);
  }
}

// Flow rate and viscosity known, G_s fitted (eps_i = mu V_i / G_s): the truth G_s = 0.05 N/m
// comes back within 5% (the acceptance) and four standard errors, alpha within 0.5
// percentage point.
TEST(Fit, RecoversTheShearModulusFromFlowRates) {
  const double sigma = 0.003, modulus = 0.05;
  const MeasuredCapsule c = Synthetic(SkalakLaw{1.0}, 0.03, 0.8, {0.02, 0.1}, sigma, modulus);
  FitOptions o = Options(FitBackend::kCeres);
  o.critical_route = false;
  const LawFit f = FitLawToCapsule(c, FitLaw::kSkalak, o);
  ASSERT_EQ(f.status, FitStatus::kConverged) << f.message;
  std::printf("G_s %.5f +- %.5f, alpha %.4f +- %.4f, C %.3f, %d evaluations, %.1f s\n",
              f.shear_modulus, f.shear_modulus_error, f.alpha, f.alpha_error, f.law_parameter,
              f.evaluations, f.wall_seconds);
  EXPECT_NEAR(f.shear_modulus, modulus, 0.05 * modulus);
  EXPECT_NEAR(f.shear_modulus, modulus, 4 * f.shear_modulus_error);
  EXPECT_NEAR(f.alpha, 0.03, 0.005);
}

// FitOptions::threads solves a residual's profiles in parallel, each on its own solver, so the fit
// is the same fit: the same parameters, bit for bit, in the same evaluations, forward solves and
// sensitivities (LawFit::work). Its phases (starts, search, end point) make up its wall time but
// for the bookkeeping between them (under 10%), and every evaluation solves at least a profile.
TEST(Fit, ThreadsDoNotChangeTheResult) {
  const MeasuredCapsule c = Synthetic(SkalakLaw{1.0}, 0.03, 0.8, {0.02, 0.1}, 0.003, 0.0);
  FitOptions o = Options(FitBackend::kCeres);
  o.critical_route = false;
  const LawFit one = FitLawToCapsule(c, FitLaw::kSkalak, o);
  o.threads = 2;
  const LawFit two = FitLawToCapsule(c, FitLaw::kSkalak, o);
  ASSERT_EQ(one.status, FitStatus::kConverged) << one.message;
  ASSERT_EQ(two.status, FitStatus::kConverged) << two.message;
  EXPECT_EQ(one.alpha, two.alpha);
  EXPECT_EQ(one.law_parameter, two.law_parameter);
  EXPECT_EQ(one.cost, two.cost);
  EXPECT_EQ(one.evaluations, two.evaluations);
  EXPECT_EQ(one.work.solves, two.work.solves);
  EXPECT_EQ(one.work.solve_operator_evaluations, two.work.solve_operator_evaluations);
  EXPECT_EQ(one.work.sensitivities, two.work.sensitivities);
  EXPECT_EQ(one.work.iterations, two.work.iterations);
  for (const LawFit* f : {&one, &two}) {
    const FitWork& w = f->work;
    const double phases = w.start_seconds + w.search_seconds + w.end_seconds;
    EXPECT_LE(phases, f->wall_seconds);
    EXPECT_GE(phases, 0.9 * f->wall_seconds);
    EXPECT_LE(w.jacobian_seconds, w.search_seconds);
    EXPECT_GE(w.solves, f->evaluations);
    EXPECT_GT(w.start_solves, 0);
    EXPECT_LT(w.start_solves, w.solves);
    EXPECT_GT(w.iterations, 0);
    EXPECT_GT(w.sensitivities, 0);  // the end point's Jacobian
  }
}

// Law comparison (the paper's section 5 argument, automated): profiles made with Sk (C = 1,
// alpha = 3%, a/R = 0.83) at eps = 0.06 and 0.24, sigma = 0.003 R. Sk ranks first by AIC with its
// RMS at sigma; ES (A from 1 to 50) cannot match both profiles (its strain softening
// over-elongates at 0.24, as the paper's figure 16 shows). The paper finds no neo-Hookean steady
// state for eps >= 0.24. Here NH's starts end at eps 0.24 on branches that fold near eps 0.15
// (at alpha 8%: a fold at 0.154014 at N = 96, 0.154019 at N = 160 from the sphere), or that the
// nodes do not follow to a fold: a law is no_steady_state only when every start ends at a fold, so
// NH is not_converged and never ranked. The fit's solves stay at N = 48, unrefined: refined to
// N = 96 (FitOptions::max_membrane_intervals' default) each NH start costs about 2 min at this
// test's time limit per solve (refined to N = 72 the test took 156 s in all, at N = 48 38 s),
// and the ranking does not depend on it: every Sk and ES evaluation is resolved at N = 48.
TEST(Fit, RanksTheGeneratingLawFirst) {
  const double sigma = 0.003;
  MeasuredCapsule c = Synthetic(SkalakLaw{1.0}, 0.03, 0.83, {0.06, 0.24}, sigma, 0.0);
  FitOptions o = Options(FitBackend::kCeres);
  o.preset = "standard";
  o.laws = {FitLaw::kEvansSkalak, FitLaw::kNeoHookean, FitLaw::kSkalak};
  o.max_membrane_intervals = 48;
  const CapsuleFit f = FitCapsule(c, o);
  for (const LawFit& l : f.laws)
    std::printf("%s: %s, alpha %.4f, parameter %.3f, rms %.2e, AIC %.1f, %d evaluations (%d failed), %.1f s; %s\n",
                ToString(l.law), ToString(l.status), l.alpha, l.law_parameter, l.rms, l.aic,
                l.evaluations, l.failed_evaluations, l.wall_seconds, l.message.c_str());
  ASSERT_EQ(f.status, FitStatus::kConverged) << f.message;
  EXPECT_EQ(f.laws[0].law, FitLaw::kSkalak);
  EXPECT_NEAR(f.laws[0].rms, sigma, 0.15 * sigma);
  const auto nh = std::find_if(f.laws.begin(), f.laws.end(),
                               [](const LawFit& l) { return l.law == FitLaw::kNeoHookean; });
  ASSERT_NE(nh, f.laws.end());
  EXPECT_EQ(nh->status, FitStatus::kNotConverged) << nh->message;
  // Each start failed at its first evaluation, at eps 0.24 (none reached the search).
  EXPECT_EQ(nh->failed_evaluations, nh->evaluations) << nh->failure_summary;
}

// A start with no steady shape is not the end of the law (FitOptions::starts). ES profiles
// (A = 8, alpha = 4%, a/R 0.77) at eps 0.06 and 0.375: at the default start (A = 3, alpha 3%)
// the eps 0.375 shape outgrows the fast preset's N = 48 (under_resolved, measured with capfit
// solve --law es --A 3 --alpha 0.03 --size 0.77 --eps 0.375 --preset fast); the first stiffer
// start, A = 10, has steady shapes at both, and the fit goes on from there to the truth, within
// four standard errors. With one start the law is given up at once, naming why.
TEST(Fit, StartsStifferWhereTheGivenStartHasNoSteadyShape) {
  const double sigma = 0.003;
  const MeasuredCapsule c = Synthetic(EvansSkalakLaw{8.0}, 0.04, 0.77, {0.06, 0.375}, sigma, 0.0);
  FitOptions o = Options(FitBackend::kCeres);
  o.alpha.initial = 0.03;
  o.critical_route = false;
  const LawFit f = FitLawToCapsule(c, FitLaw::kEvansSkalak, o);
  ASSERT_EQ(f.status, FitStatus::kConverged) << f.message;
  std::printf("alpha %.4f +- %.4f, A %.3f +- %.3f, %d evaluations, %.1f s; %s\n", f.alpha,
              f.alpha_error, f.law_parameter, f.law_parameter_error, f.evaluations, f.wall_seconds,
              f.message.c_str());
  EXPECT_NE(f.global_stage.find("start at alpha 0.03, A 10 (start 2; no steady shape at: "
                                "alpha 0.03, A 3: under_resolved at eps 0.375)"),
            std::string::npos)
      << f.global_stage;
  EXPECT_NEAR(f.alpha, 0.04, 4 * f.alpha_error);
  EXPECT_NEAR(f.law_parameter, 8.0, 4 * f.law_parameter_error);
  o.starts = 1;
  const LawFit given = FitLawToCapsule(c, FitLaw::kEvansSkalak, o);
  EXPECT_EQ(given.status, FitStatus::kNotConverged);
  EXPECT_NE(given.message.find("no steady shape at any of 1 starts (alpha 0.03, A 3: "
                               "under_resolved at eps 0.375)"),
            std::string::npos)
      << given.message;
}

// A minimum where the forward solves cannot go (fit_minimum.h): the MR fit of
// data/examples/sk_c1_a095 (Skalak profiles at eps 0.06 to 0.375, a/R 0.95) at the fast preset,
// from its stiffest start (alpha 25%, Psi 0, where N = 48 resolves every profile). The cost falls
// with Psi, but past Psi of about 0.1 the eps = 0.375 shape outgrows N = 48 (under_resolved):
// Ceres, its trial steps failing, shrinks its trust region until its parameter tolerance is met
// (reported as convergence before the test; docs/results.md, "Where a fit ends"). The end point's
// Gauss-Newton step is about 24 standard errors long, and the points along it fail: solver_edge,
// with its parameters and AIC, no standard errors, and the reason of the nearest failed point
// named, a limit of the solver and never no_steady_state. Which limit that point meets depends on
// the search's path (under_resolved from a trust region of 0.1, not_converged beside the
// under-resolved shapes from 1, fit_backends.cc); most failures on the way are under_resolved.
// The same law at the standard preset (N up to 96) reaches a cost less than half of it (28240 at
// alpha 0.208, Psi 0.484 after 10 min, still descending; docs/results.md), which is why the edge
// is not a statement about the law.
TEST(Fit, AMinimumBeyondTheSolvesIsTheSolverEdge) {
  MeasuredCapsule c;
  std::vector<ReadError> errors;
  ASSERT_TRUE(LoadMeasuredCapsule(std::string(CAPFIT_EXAMPLES_DIR) + "/sk_c1_a095", &c, &errors));
  FitOptions o = Options(FitBackend::kCeres);
  o.critical_route = false;
  o.alpha.initial = 0.25;
  o.mooney_psi.initial = 0.0;
  o.starts = 1;
  const LawFit f = FitLawToCapsule(c, FitLaw::kMooneyRivlin, o);
  std::printf("%s, alpha %.4f, psi %.4f, cost %.6g, %d evaluations (%d failed), %.1f s; %s\n",
              ToString(f.status), f.alpha, f.law_parameter, f.cost, f.evaluations,
              f.failed_evaluations, f.wall_seconds, f.message.c_str());
  ASSERT_EQ(f.status, FitStatus::kSolverEdge) << f.message;
  EXPECT_NE(f.edge_failure, EvaluationFailure::kNoSteadyState);
  EXPECT_GT(2 * f.failures[static_cast<int>(EvaluationFailure::kUnderResolved)],
            f.failed_evaluations);
  EXPECT_NE(f.message.find("Parameter tolerance reached"), std::string::npos) << f.message;
  EXPECT_NE(f.message.find(std::string("where the forward solves fail (") +
                           ToString(f.edge_failure)),
            std::string::npos);
  EXPECT_GT(f.law_parameter, 0.05);
  EXPECT_TRUE(std::isfinite(f.aic));
  EXPECT_TRUE(std::isnan(f.alpha_error));
  EXPECT_EQ(f.covariance.size(), 0);
}

// The critical-capillary route: Sk (C = 1), alpha = 3%, a/R = 0.8 profiles at eps = 0.02 (a
// convex rear) and 0.08 (concave) bound eps_c, and the forward model's eps_c(alpha) table (its
// own Table 1, docs/accuracy.md: eps_c rises with alpha) turns that bracket into one around the
// truth.
TEST(CriticalRoute, BracketsThePreInflation) {
  const MeasuredCapsule c = Synthetic(SkalakLaw{1.0}, 0.03, 0.8, {0.02, 0.08}, 0.0, 0.0);
  CriticalRouteOptions o;
  o.alphas = {0.0125, 0.025, 0.05, 0.1};
  const CriticalRouteResult r = EstimateAlphaFromTransition(c, {0.02, 0.08}, SkalakLaw{1.0}, o);
  std::printf("%s: %s (%.1f s)\n", ToString(r.status), r.message.c_str(), r.wall_seconds);
  ASSERT_EQ(r.status, CriticalRouteResult::Status::kEstimated) << r.message;
  EXPECT_EQ(r.eps_slug, 0.02);
  EXPECT_EQ(r.eps_parachute, 0.08);
  EXPECT_LT(r.alpha_low, 0.03);
  EXPECT_GT(r.alpha_high, 0.03);
  for (Eigen::Index k = 1; k < r.eps_c.size(); ++k) EXPECT_GT(r.eps_c[k], r.eps_c[k - 1]);
  // No transition: two parachutes.
  const MeasuredCapsule p = Synthetic(SkalakLaw{1.0}, 0.03, 0.8, {0.08, 0.1}, 0.0, 0.0);
  EXPECT_EQ(EstimateAlphaFromTransition(p, {0.08, 0.1}, SkalakLaw{1.0}, o).status,
            CriticalRouteResult::Status::kNoTransition);
}

// The fit's preset reaches the critical route: its eps_c table bounds alpha, a result, so it is
// computed at the fit's resolution (and says which). Two convex rears (circles) have no
// transition, so no solve runs.
TEST(CriticalRoute, RunsAtTheFitsPreset) {
  MeasuredCapsule c;
  c.size = 0.8;
  for (double eps : {0.01, 0.02}) {
    MeasuredProfile m;
    m.eps = eps;
    m.points = test::Sphere(0.8).Profile(40);
    c.profiles.push_back(m);
  }
  LawFit sk;
  sk.law = FitLaw::kSkalak;
  sk.status = FitStatus::kConverged;
  sk.law_parameter = 1.0;
  for (double eps : {0.01, 0.02}) {
    ProfileFit p;
    p.eps = eps;
    sk.profiles.push_back(p);
  }
  for (const char* preset : {"fast", "fine"}) {
    FitOptions o;
    o.preset = preset;
    const CapsuleFit fit = RankLawFits(c, {sk}, o);
    EXPECT_EQ(fit.critical.status, CriticalRouteResult::Status::kNoTransition);
    EXPECT_EQ(fit.critical.preset, preset);
  }
}

// A fit's step can be longer than Newton's basin (docs/results.md, "Warm starts"): MR at a/R
// 0.95 and eps 0.375 (data/examples/sk_c1_a095's last profile) does not converge from the
// steady shape at (alpha, Psi) = (0.25, 0) to (0.2427, 0.0528) in one solve, but the residual
// continues it there in FitResidual::kApproachSteps steps (with one step, the evaluation
// fails). The shape it reaches is the one the solve from the sphere gives: both at N = 72, each
// on its own node map, their Lx differ by 2.0e-6 R (measured), held to 1e-5 R.
TEST(FitResidual, ContinuesWhereNewtonDoesNotConverge) {
  MeasuredCapsule c;
  c.id = "mr_edge";
  c.size = 0.9500103;
  MeasuredProfile m;
  m.name = "eps0.375";
  m.eps = 0.375;
  m.points.resize(2, 41);  // any points: only the solves are checked
  for (int j = 0; j <= 40; ++j)
    m.points.col(j) << 0.95 * std::cos(M_PI * j / 40), 0.95 * std::sin(M_PI * j / 40);
  c.profiles.push_back(m);
  FitOptions o;
  o.preset = "standard";
  const fit_internal::ParameterLayout L = fit_internal::MakeLayout(c, FitLaw::kMooneyRivlin, o);
  ASSERT_EQ(L.free.size(), 2u);  // alpha and Psi, eps given
  CapsuleSolverOptions so;
  ASSERT_TRUE(fit_internal::FitSolverOptions(o, &so, nullptr));
  const fit_internal::HaltCheck halt;
  fit_internal::FitResidual residual(c, FitLaw::kMooneyRivlin, L, so, 1.0, 1, &halt);
  std::vector<double> r(residual.points());
  std::vector<ProfileFit> from, to;
  const std::vector<double> x0{0.25, 0.0}, x1{0.2427, 0.0528};
  ASSERT_TRUE(residual.Evaluate(x0.data(), r.data(), &from));
  const CapsuleParameters p1 = residual.ParametersOf(L.Full(x1.data()), 0);
  CapsuleSolver direct(so);
  EXPECT_NE(direct.Solve(p1, from[0].model).status, SolveStatus::kSteady);
  ASSERT_TRUE(residual.Evaluate(x1.data(), r.data(), &to)) << to[0].model.message;
  EXPECT_EQ(residual.failed(), 0);
  CapsuleSolverOptions cold;
  ASSERT_TRUE(ApplyPreset("standard", &cold, nullptr));
  const CapsuleSolution sphere = CapsuleSolver(cold).Solve(p1);
  ASSERT_EQ(sphere.status, SolveStatus::kSteady) << sphere.message;
  EXPECT_EQ(to[0].model.membrane_intervals, sphere.membrane_intervals);
  EXPECT_NEAR(to[0].model.Lx, sphere.Lx, 1e-5);
}

}  // namespace
}  // namespace capfit
