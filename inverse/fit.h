// Fitting the forward model to the profiles of one measured capsule (the reference paper,
// section 5, made automatic): for a membrane law, the parameters
//   alpha (pre-inflation), the law's K_s/G_s parameter (C for Sk, A for ES, Psi for MR; none for
//   NH), and the flow strength: one G_s for the capsule when every profile gives mu V
//   (eps_i = mu V_i / G_s), else each profile's eps (fixed at the manifest's value unless
//   FitOptions::free_eps),
// are those that minimise
//   cost = 1/2 sum_i sum_j (d_ij / sigma)^2,
// d_ij the distance of measured point j of profile i to the steady model profile at eps_i, the
// model's axial position optimised per profile (inverse/profile_metrics.h), sigma the
// digitisation error (1 R when unknown; the covariance is then scaled by the residual variance).
// a/R is the capsule's volume radius (measured_capsule.h). A profile whose forward solve has no
// steady shape, or any non-finite number on the way (parameter, solve, distance), makes the
// point infeasible (FitResidual returns false), never an abort; each failed evaluation is counted
// by reason (LawFit::failures). A fit that reaches FitOptions::max_wall_seconds, or whose
// FitOptions::stop says so, ends within one forward-solver iteration with status not_converged.
// Backends: Ceres (trust region on the residual vector, bounds, numeric central differences,
// ceres::Covariance for standard errors) and NLopt (a global DIRECT-L stage on a coarse budget,
// at the fast preset, then BOBYQA, on 1/2 |r|^2 or on the sum over profiles of the squared
// ProfileMetric). Laws are compared
// With FitOptions::atlases, the global stage searches a precomputed shape atlas instead
// (inverse/atlas.h): the cost of every interpolated atlas shape over the atlas's grid (its nodes
// and cell mid-points, within the parameters' bounds) is evaluated without a forward solve, and
// the best point starts the local stage (Ceres: the initial guess; NLopt: BOBYQA, in place of
// DIRECT-L). When the capsule's a/R, the law, a profile's eps or the flow mode (free eps) is
// outside what the atlas holds, LawFit::global_stage says so and the fit falls back to the
// exact stages; the atlas is never extrapolated. Laws are compared
// by AIC = 2k + n ln(RSS/n) and BIC = k ln n + n ln(RSS/n) (n points, k free parameters, RSS the
// sum of squared distances).
//
// Thread safety: a fit owns its forward solvers (one per profile, which may run on
// FitOptions::threads threads); distinct fits may run on distinct threads.
#ifndef CAPFIT_INVERSE_FIT_H_
#define CAPFIT_INVERSE_FIT_H_

#include <Eigen/Core>
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "forward/capsule.h"
#include "forward/membrane_law.h"
#include "inverse/atlas.h"
#include "inverse/critical_route.h"
#include "inverse/measured_capsule.h"
#include "inverse/model_curve.h"
#include "inverse/profile_metrics.h"

namespace capfit {

// A fitted law is a family (forward/membrane_law.h): its parameter, if any, is fitted.
using FitLaw = LawFamily;
// "sk,mr,es,nh" -> laws; false with *error naming the unknown entry.
bool ParseFitLawList(const std::string& list, std::vector<FitLaw>* laws, std::string* error);
enum class FitBackend { kCeres, kNlopt };
const char* ToString(FitBackend backend);             // "ceres", "nlopt"
bool ParseFitBackend(const std::string& name, FitBackend* backend);
// Where the Ceres search takes the Jacobian of the residuals from. The covariance and the
// end-point test (fit_minimum.h) take the sensitivities' in either case, and the search's only
// where a sensitivity cannot be formed: forward differences of the point distances cross the
// kinks of |d| where the model curve passes a point, and were off by up to 15% of a column at a
// step of 1e-4 (FitJacobian tests).
enum class FitJacobian {
  // The forward solutions' sensitivities by the implicit function theorem
  // (CapsuleSolver::Sensitivity), composed with the distances' derivatives: per profile one
  // GMRES solve per parameter, no further steady solves. Exact to 1e-4 (FitJacobian tests), and
  // fewer Ceres evaluations, but each Jacobian costs 6 to 10 operator evaluations per parameter,
  // more than the warm solves of the differences: 1.1 to 1.7 times slower per fit
  // (docs/results.md, "The Jacobian").
  kSensitivity,
  // Forward differences of the residual, relative step 1e-4: one more warm solve of every
  // profile per free parameter.
  kDifferences,
};
const char* ToString(FitJacobian jacobian);  // "sensitivity", "differences"
bool ParseFitJacobian(const std::string& name, FitJacobian* jacobian);
// kSolverEdge: the search ended where its cost still falls, towards parameters at which the
// forward solves fail (under-resolved, unstable, stalled; inverse/fit_minimum.h): the law's
// parameters there are the best the solver reached, and its cost an upper bound of the law's
// minimum, not a fit. Not a statement about the law: finer solves may reach past the edge.
enum class FitStatus { kConverged, kNoSteadyState, kNotConverged, kInvalidInput, kSolverEdge };
// "converged", "no_steady_state", "not_converged", "invalid_input", "solver_edge"
const char* ToString(FitStatus status);
// Why a residual evaluation failed: the forward solve's typed reason (EvaluationFailureOf), or the
// fit's own (profile distance, its limits); kWorkLimit is a solve that reached
// FitOptions::max_solve_work or start_solve_work, kTimeLimit one that reached a wall-clock limit
// (FitOptions::max_wall_seconds, or the preset's per-solve backstop).
enum class EvaluationFailure {
  kNoSteadyState,
  kNotConverged,
  kUnderResolved,
  kUnstable,
  kTimeLimit,
  kNonFinite,
  kProfileDistance,
  kStopped,
  kWorkLimit
};
inline constexpr int kEvaluationFailureKinds = 9;
// "no_steady_state", "not_converged", "under_resolved", "unstable", "time_limit", "non_finite",
// "profile_distance", "stopped", "work_limit"
const char* ToString(EvaluationFailure failure);
bool ParseEvaluationFailure(const std::string& name, EvaluationFailure* failure);
// The fit's reason for a failed forward solve's SolveFailure: a located fold is kNoSteadyState;
// stalls, bounds, singular systems and invalid input are kNotConverged; the rest keep their name.
EvaluationFailure EvaluationFailureOf(SolveFailure failure);
// A failed solve's message up to its details (the first ':' or " ("), where its numbers are, so
// that LawFit::failure_summary counts alike failures together.
std::string FailureGroup(const std::string& message);

// One fitted quantity: start, bounds, whether it is held fixed.
struct FitParameter {
  double initial = 0.0, lower = 0.0, upper = 0.0;
  bool fixed = false;
};

struct FitOptions {
  std::vector<FitLaw> laws = {FitLaw::kSkalak, FitLaw::kMooneyRivlin, FitLaw::kEvansSkalak,
                              FitLaw::kNeoHookean};
  FitBackend backend = FitBackend::kCeres;
  FitJacobian jacobian = FitJacobian::kDifferences;  // the search's (FitJacobian)
  ProfileMetric metric = ProfileMetric::kRmsClosestPoint;  // NLopt objective only
  std::string preset = "standard";                         // forward resolution
  FitParameter alpha{0.03, 0.0, 0.25};
  FitParameter skalak_C{1.0, 0.05, 50.0};
  FitParameter evans_A{3.0, 1.0, 50.0};
  FitParameter mooney_psi{0.5, 0.0, 1.0};
  FitParameter shear_modulus{0.0, 0.0, 0.0};  // G_s in N/m; 0: guessed from the profiles
  bool free_eps = false;         // fit each profile's eps even when the manifest gives it
  int max_iterations = 30;       // Ceres iterations, or NLopt local-stage evaluations / 10
  int global_evaluations = 40;   // NLopt DIRECT-L stage (at the fast preset); 0 skips it
  // Per law: a fit still running then stops (status not_converged, "wall-time limit"); 0: none.
  double max_wall_seconds = 900.0;
  // Per forward solve, in work units (forward/capsule.h, EvaluationWork; 5 to 8 ms each on one
  // core of the CI machine, so 4000 is 20 to 33 s): a solve that takes more (a continuation
  // crawling towards a turning point) makes that evaluation infeasible (work_limit) rather than
  // stalling the fit. Work, not seconds, so that a fit ends the same on any machine and at any
  // load (docs/results.md, "Method").
  double max_solve_work = 4000.0;
  // Per forward solve: the most membrane intervals an under-resolved shape is refined to (the
  // preset's maximum when lower). A fit's evaluation is a solve at a point the search chose, and
  // its failure is one infeasible point: refining to N = 160, as a single solve may, costs it the
  // whole max_solve_work (docs/results.md, "Method").
  int max_membrane_intervals = 96;
  // Starting points tried before a law is given up: the given one (or the atlas's), then up to
  // starts - 1 stiffer ones where it has no steady shape at some profile (the law parameter at its
  // strain-hardening end, alpha 8% or its upper bound, G_s x 3, the stiffest of all last;
  // docs/results.md, "Where a fit starts").
  int starts = 4;
  // Per forward solve of the starts' first pass, in work units (3 to 5 s; docs/results.md,
  // "Where a fit starts"): a start whose solve takes more is tried again with max_solve_work only
  // when no start has a steady shape at every profile within it.
  double start_solve_work = 600.0;
  int threads = 1;               // profiles solved in parallel within one residual evaluation
  bool critical_route = true;    // also bound alpha from the slug-to-parachute transition
  bool model_curve = true;       // also the best law's descriptors along eps (model_curve.h)
  // Shape atlases (one per law at most is used: the first of the fitted law) for the global
  // stage; empty: none.
  std::vector<std::shared_ptr<const Atlas>> atlases;
  // Polled between residual evaluations and inside the forward solves: when it returns true the
  // fit stops as not_converged, "stopped by request" (capfit fit: SIGINT). Empty: never.
  std::function<bool()> stop;
  bool IsValid(std::string* error) const;
};

// The model and the fit at one profile, at the best parameters.
struct ProfileFit {
  std::string name;
  double eps = std::numeric_limits<double>::quiet_NaN();
  double eps_error = std::numeric_limits<double>::quiet_NaN();  // 1-sigma, when eps was fitted
  double offset = 0.0;            // axial shift of the model onto the measured points, in R
  double rms = std::numeric_limits<double>::quiet_NaN();      // RMS point distance, in R
  Eigen::VectorXd distances;      // per measured point, in R
  CapsuleSolution model;          // the steady forward solution (status says if not)
};

// Where a law fit's time went (bench/fit_table's second table; docs/results.md, "Where a fit's
// time goes"): its three phases, which sum to LawFit::wall_seconds up to bookkeeping, and the
// forward work within them. Solve and sensitivity seconds are summed over the profiles' threads.
struct FitWork {
  double start_seconds = 0.0;   // the starts: solves until one had a steady shape at every profile
  double search_seconds = 0.0;  // the optimiser (Ceres or NLopt), its Jacobians and restarts
  double end_seconds = 0.0;     // the end-point test and the covariance's Jacobian
  int iterations = 0;           // Ceres iterations, restarts included (0 with NLopt)
  double jacobian_seconds = 0.0;  // of search_seconds, in Ceres's Jacobians (either FitJacobian)
  int solves = 0;               // forward solves of one profile (CapsuleSolver::Solve calls)
  double solve_seconds = 0.0;
  int start_solves = 0;         // of which in the starts (cold: from the sphere or the atlas)
  double start_solve_seconds = 0.0;
  int solve_operator_evaluations = 0;  // boundary-integral operator assemblies in them
  SolveCost solve_cost;  // their wall time by component (its sensitivity_evaluations: of E)
  int sensitivities = 0;        // CapsuleSolver::Sensitivity calls, one per profile per Jacobian
  double sensitivity_seconds = 0.0;
  int sensitivity_operator_evaluations = 0;
  // Adds the forward work of `other` (its solves and sensitivities, not its phases).
  void AddForwardWork(const FitWork& other);
};

struct LawFit {
  FitLaw law = FitLaw::kSkalak;
  FitStatus status = FitStatus::kNotConverged;
  std::string message;
  // Parameters: alpha, the law parameter (NaN for NH), G_s in N/m (NaN with per-profile eps),
  // each with its 1-sigma standard error (NaN when fixed or not estimable).
  double alpha = std::numeric_limits<double>::quiet_NaN();
  double alpha_error = std::numeric_limits<double>::quiet_NaN();
  double law_parameter = std::numeric_limits<double>::quiet_NaN();
  double law_parameter_error = std::numeric_limits<double>::quiet_NaN();
  double shear_modulus = std::numeric_limits<double>::quiet_NaN();
  double shear_modulus_error = std::numeric_limits<double>::quiet_NaN();
  double Ks_over_Gs = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> parameter_names;  // of the free parameters, in covariance order
  Eigen::MatrixXd covariance;                // of the free parameters
  Eigen::MatrixXd correlation;
  std::vector<ProfileFit> profiles;
  double cost = std::numeric_limits<double>::quiet_NaN();  // 1/2 sum (d/sigma)^2
  double rss = std::numeric_limits<double>::quiet_NaN();   // sum d^2, in R^2
  double rms = std::numeric_limits<double>::quiet_NaN();   // sqrt(rss/n), in R
  double aic = std::numeric_limits<double>::quiet_NaN();
  double bic = std::numeric_limits<double>::quiet_NaN();
  int points = 0, free_parameters = 0;
  int evaluations = 0;         // residual evaluations (each: one forward solve per profile)
  int failed_evaluations = 0;  // of which some profile had no steady shape or did not converge
  // failed_evaluations by reason (index: EvaluationFailure), each failed evaluation once, under
  // its first failing profile's reason; they sum to failed_evaluations.
  std::array<int, kEvaluationFailureKinds> failures{};
  std::string failure_summary;  // the failure messages (numbers stripped), with counts
  // kSolverEdge: why the forward solves fail beyond the edge, at the nearest point tried.
  EvaluationFailure edge_failure = EvaluationFailure::kNotConverged;
  // With FitOptions::atlases: where the local stage started ("atlas ...: start at ..."), or why
  // the atlas was not used ("... outside the atlas's range ...; exact global stage"); and, when
  // the start had no steady shape, the other start the fit took (FitOptions::starts: "start at
  // psi 0, alpha 0.03 (start 2; no steady shape at: ...)"). Also the first part of `message`.
  std::string global_stage;
  double wall_seconds = 0.0;
  FitWork work;
};

struct CapsuleFit {
  std::string id;
  FitStatus status = FitStatus::kNotConverged;  // converged if at least one law converged
  std::string message;
  double size = std::numeric_limits<double>::quiet_NaN();  // a/R used
  double size_spread = std::numeric_limits<double>::quiet_NaN();
  std::vector<LawFit> laws;  // ranked: best (lowest AIC) first; unconverged laws last
  CriticalRouteResult critical;  // alpha from the transition, with the best law's eps and law
  ModelCurve curve;              // the best law's descriptors along eps (model_curve.h)
  double wall_seconds = 0.0;  // its law fits' and the critical route's, summed
};

// Fits every law of options.laws to the capsule and ranks them: FitLawToCapsule for each law, in
// turn, then RankLawFits.
CapsuleFit FitCapsule(const MeasuredCapsule& capsule, const FitOptions& options);
// One law.
LawFit FitLawToCapsule(const MeasuredCapsule& capsule, FitLaw law, const FitOptions& options);
// Ranks the capsule's law fits (converged first, by AIC) and, with options.critical_route, runs
// the critical route with the best law, and with options.model_curve its curve along eps. The
// laws may have been fitted on different threads.
CapsuleFit RankLawFits(const MeasuredCapsule& capsule, std::vector<LawFit> laws,
                       const FitOptions& options);
// What one law's fit costs, relative to others, to order a batch longest first: the forward solves
// of one Ceres Jacobian, profiles x (free parameters + 1) (forward differences). A count, not a
// time: a law that cannot reach a steady shape at the profiles' eps costs more per solve.
double FitCostEstimate(const MeasuredCapsule& capsule, FitLaw law, const FitOptions& options);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_H_
