// Steady capsule in a tube (Lefebvre & Barthes-Biesel 2007, sections 2-4): the shape, velocity
// and additional pressure drop of a capsule carried by Poiseuille flow, in the frame moving with
// it, and the descriptors of its profile (the paper's figure 2).
//
// Viscosity ratio 1, so the membrane velocity is (eq. 2.20 without the double layer, tube.h)
//   u(X_i) = u_P(X_i) + (1/eps) G(X) Delta f(X),   G = S_MM - S_MC S_CC^-1 S_CM,
// with Delta f the membrane load in G_s/R (membrane.h) and eps = mu Q/(pi R^2 G_s) (units R = 1,
// mu = 1, V = 1, so G_s = 1/eps). The uniform pre-stress pressure 2 T0/a is subtracted from the
// load first: G annihilates a uniform normal load, and the subtraction keeps the 1/eps-amplified
// round-off out of the residual.
//
// Steady state: the material points are at rest relative to the capsule, whose velocity U is an
// unknown. Unknowns: the first M = 2N/3 Chebyshev coefficients of x (cos k theta, k = 0..M) and
// of r (sin k theta, k = 1..M-1) (the 2/3 rule against aliasing: the mechanics and integrals run
// on all N + 1 nodes), U, and a uniform normal velocity kappa that carries the volume constraint
// (zero at a solution). Equations, the node velocities projected on the same modes:
//   P [u(X_i) - U e_x - kappa n_i] = 0,
//   V(X) = V0 = 4/3 pi a^3 (the inflated sphere's volume; the steady equations do not fix it),
//   (x_0 + x_N)/2 = 0 (translation gauge).
// Without the projection the nodal collocation admits odd-even (sawtooth) equilibria at larger
// eps, which the load hardly resists.
// Solver: pseudo-transient Newton. The Jacobian's membrane part is exact and cheap,
//   J_frozen = du_P/dX + (1/eps) G dDelta f/dX   (G frozen at the current shape, dDelta f/dX by
// finite differences of the O(N^2) membrane state); the shape sensitivity of the operator,
// (1/eps)(dG/dX) Delta f, is measured by finite differences of the full residual only when the
// iteration slows down, then kept (also for a warm solve from this one, CapsuleWarmState) and
// corrected by Broyden secant updates.
// Steps solve (J - M/dtau) delta = -F with M the identity on node coordinates, dtau growing by
// switched evolution relaxation, so that far from the solution the iteration follows the physical
// relaxation dX/dt = u - U e_x. From the inflated sphere, a probe straight to the target eps
// first (direct_iterations); unless it is kept, continuation in eps from the sphere (or from a
// neighbouring solution) with a secant predictor and steps adapted to the iteration count; a
// step whose shape's spectral tails pass the resolution limit and more than double is retried
// shorter. When a parachute's rim sharpens, the material nodes are clustered there
// (material_map.h): the converged shape is re-interpolated onto the new nodes and re-converged.
// docs/model.md ("The steady capsule") says why: the rear-inversion transition is very sharp.
//
// Explicit (SteadyMethod::kExplicit, the paper's reference): dX/dt = u(X) - U_f e_x from the
// inflated sphere, U_f the mean axial velocity of the two poles (keeping the gauge), Heun steps,
// the shape projected on the same 2N/3 modes after each step, until the paper's steady criteria
// hold; `iterations` then counts time steps.
//
// Where the continuation in eps stalls on a resolved branch, the branch is followed in its
// arclength through turning points (capsule_branch.cc). The routes (pre-inflated parachute,
// stiffer area modulus, stiffer bending) are paths through parameter space, and every one is
// tried before a failure is reported; a shape the nodes do not resolve is handed to a solver with
// more intervals, up to max_membrane_intervals (the parachute route's, when it reached the
// target's eps, before the continuation from the sphere is tried). docs/model.md, "Verdicts,
// branches and resolution".
//
// Status: kSteady (converged, resolved by the N material nodes (see max_tension_tail) and, where
// some tension is compressive, linearly stable (see check_stability)); kNoSteadyState only for a
// fold located on resolved shapes below the target, beyond which the branch runs away
// (CapsuleSolution::fold_eps); kNotConverged otherwise, with the typed reason in
// CapsuleSolution::failure (solve_status.h), set where it happened. Every loop is bounded
// (iterations, steps, wall time, CapsuleSolverOptions::stop); a residual, Newton step or
// descriptor that is not finite is kNotConverged (kNonFinite), never a steady result.
//
// State: a solve's result depends on its parameters, options and start only. What it learnt on
// the way (the shape sensitivity, the tube factorisation) travels with the steady solution
// (CapsuleSolution::warm) and is used again only when that solution is handed back as a start.
//
// Thread safety: a CapsuleSolver holds its working state and is not safe to share between
// threads; use one solver per thread. Distinct solvers are independent and may run in parallel
// (capfit fit --jobs and capfit sweep --jobs do): they share only constant tables built once on
// first use (thread-safe static initialisation), the immutable tube factorisations of the warm
// states handed between them, GSL's error handler, switched off once process-wide the same way
// (gsl_errors.h), and nothing else (the GSL solvers they use are allocated per call).
// Results do not depend on what other solvers run meanwhile, unless a solve reaches
// max_wall_seconds (a loaded machine reaches it sooner); max_work is the limit that does not
// depend on the machine.
#ifndef CAPFIT_FORWARD_CAPSULE_H_
#define CAPFIT_FORWARD_CAPSULE_H_

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "forward/layer_assembly.h"
#include "forward/membrane.h"
#include "forward/meridian_spectral.h"
#include "forward/solve_cost.h"
#include "forward/solve_status.h"
#include "forward/tube.h"

namespace capfit {

struct CapsuleParameters {
  MembraneLaw law = SkalakLaw{1.0};
  double alpha = 0.0;     // pre-inflation: the unstressed radius is a/(1 + alpha)
  double size = 0.8;      // a/R, a the inflated radius
  double eps = 0.05;      // capillary number mu Q/(pi R^2 G_s); 0 gives the inflated sphere
  double bending = 1e-5;  // B = B_s/(G_s R^2)

  bool IsValid(std::string* error) const;
};

enum class SteadyMethod {
  kNewton,    // pseudo-transient Newton with continuation (the default)
  kExplicit,  // the paper's time integration from the inflated sphere (reference method)
};

// The material nodes (capsule_shape.cc, material_map.h) and the adaptive resolution (capsule.cc).
struct CapsuleResolutionOptions {
  int membrane_intervals = 48;  // N; N + 1 material nodes (the standard preset)
  // Resolution that adapts: a shape these nodes do not resolve (CapsuleAcceptanceOptions) is
  // handed to a solver with 1.5 times the intervals (a multiple of 8), up to this many, which
  // continues from it. 0: membrane_intervals, no refinement.
  int max_membrane_intervals = 0;
  // Node clustering at a parachute's rim (material_map.h): after a converged continuation step
  // whose spectral tails exceed adapt_tail_fraction of the acceptance thresholds, the material
  // nodes are redistributed towards the rim (the rear curvature maximum) with a denser map and
  // the step is re-converged; at most max_remaps times per solve, up to 1/g' of about 14 at
  // N = 48.
  bool adapt_nodes = true;
  double adapt_tail_fraction = 0.2;
  int max_remaps = 6;
  // The lubrication film between membrane and wall (1 - Ly/2, in R) is resolved when the wall
  // elements alongside the capsule (tube.wall_h) are at most max_wall_to_film times as long. A
  // steady shape with a thinner film is solved again, from itself, on a wall whose element
  // length is halved until it resolves the film, down to min_wall_h; where even that does not,
  // the shape is under-resolved. min_wall_h 0: no check. docs/accuracy.md, "The film at the wall".
  double min_wall_h = 0.0;
  double max_wall_to_film = 3.0;

  bool IsValid(std::string* error) const;
};

// What a converged shape must satisfy to be reported steady (capsule_stability.cc,
// capsule_residual.cc).
struct CapsuleAcceptanceOptions {
  // Resolution: the largest Chebyshev coefficient among the top third of modes, relative to the
  // largest, of x and r (geometry) and of T1. Above these the shape is under-resolved (a parachute
  // rim too sharp for N) and is not reported as steady. Calibrated on Sk, a/R = 0.8: a tension
  // tail of 2e-3 went with a rear-curvature error below 1%, one of 2e-2 with 11% (the presets'
  // tails and errors: docs/accuracy.md).
  double max_geometry_tail = 5e-4;
  double max_tension_tail = 5e-3;
  // Linear stability where some tension is compressive (a membrane under tension everywhere was
  // stable in every case checked): eigenvalues of the full Jacobian of the shape dynamics
  // restricted to the volume and gauge constraints. A growing mode means the equilibrium would
  // buckle away (the alpha = 0 rear), so it is not reported as steady.
  bool check_stability = true;
  // Bounds of the branch: a larger meridian stretch or length means it has run away.
  double max_lambda1 = 6.0;
  double max_length = 10.0;  // Lx, in R

  bool IsValid(std::string* error) const;
};

// Pseudo-transient Newton (capsule_newton.cc).
struct CapsuleNewtonOptions {
  // max |u - U e_x - kappa n| at a steady state, in V; the volume and gauge constraints are held
  // to max(1e-12, 1e-4 velocity_tolerance).
  double velocity_tolerance = 1e-8;
  int max_iterations = 60;  // per continuation step
  // From the sphere, a target eps above CapsuleContinuationOptions::initial_eps_step is first
  // tried directly, with at most this many iterations (0: never); the shape is kept when
  // resolved, under tension and on uniform nodes, otherwise the continuation decides.
  int direct_iterations = 40;
  // Where the frozen-operator Jacobian converges slowly, the Newton steps need the full Jacobian.
  // On fewer than krylov_from_intervals intervals it is measured by finite differences (4N/3
  // operator evaluations, at most every 12 iterations, Broyden updates in between); from there
  // on the steps take it matrix-free, by GMRES with at most krylov_iterations products (one
  // operator evaluation each) to krylov_tolerance relative to the quasi-Newton step's
  // preconditioned residual. A measurement costs 4N/3 operator evaluations of order N^2 each, a
  // GMRES step a few: at N = 160 the NH fold is located 1.7 times faster so, to 2e-6 in eps. At the
  // presets' N (<= 96), where matrix-free is 1.3 to 2.3 times faster, a solve at the edge of
  // resolution can end on another node map or branch with it (docs/numerics.md, "The
  // Jacobian"), so there the default measures. 0: matrix-free at every N.
  int krylov_from_intervals = 100;
  int krylov_iterations = 12;
  double krylov_tolerance = 0.05;

  bool IsValid(std::string* error) const;
};

// Continuation in eps and along the branch's arclength (capsule_continuation.cc,
// capsule_branch.cc).
struct CapsuleContinuationOptions {
  double initial_eps_step = 0.01;
  double max_eps_step = 0.1;
  double min_eps_step = 5e-5;
  int max_steps = 200;
  // The continuation starts from the inflated sphere, or, for a capsule wider than this (in R),
  // from the prolate spheroid of the same volume with this equatorial radius. With alpha below
  // CapsuleRouteOptions::alpha, for the Newton method, that spheroid is far from any steady shape
  // in weak flow (the film between capsule and wall is thin) and its first continuation step can
  // stagnate: the capsule pre-inflated by that alpha is continued to eps instead, and its
  // pre-inflation taken back there.
  double max_start_radius = 0.95;

  bool IsValid(std::string* error) const;
};

// The paths through parameter space tried before a failure is reported (capsule.cc,
// capsule_continuation.cc).
struct CapsuleRouteOptions {
  // Solve(p, start): when the continuation from start fails, solve again from the sphere (not
  // after a fold located on start's own branch, the time limit or a stop). A fit turns this off:
  // its optimiser treats the failure as an infeasible point and steps back, which is far cheaper
  // than a failing cold continuation.
  bool cold_fallback = true;
  // Without pre-inflation the rear is compressed in weak flow, and the continuation from the
  // sphere can end on an unstable compressed equilibrium (check_stability) or stall, while a
  // stable parachute exists (the paper's alpha = 0 capsule has a concave rear at eps = 0.012).
  // When a solve from the sphere with alpha below `alpha` does not converge, it is tried again
  // along a second route: the capsule pre-inflated by `alpha` (no compression) continued to
  // max(eps, parachute_eps), a parachute; the pre-inflation taken back to alpha there; the
  // continuation down to eps along the parachute branch. From first_eps on, this route is tried
  // first (the parachute branch of an Sk capsule with alpha = 0 at a/R = 0.8 reaches down to
  // eps = 0.02 at N = 48; below, the sphere's compressed branch is stable up to some eps).
  bool parachute = true;
  double alpha = 0.025;
  double parachute_eps = 0.2;
  double first_eps = 0.02;
  // Evans-Skalak with a small area modulus: when the solve from the sphere does not converge for
  // A < es_A, the law with A = es_A is solved at eps and A lowered from it there (the branch from
  // the sphere of A = 1, alpha 2.5%, a/R 0.8 stalls near its rear inversion, eps 0.016 at the
  // standard preset, while its parachute at eps 0.05 exists). Below es_eps, when lowering A at
  // eps fails, A is lowered at es_eps and eps continued down from there: near the rear inversion
  // the path in A fails (A = 1, alpha 2.5%, a/R 0.8: at eps 0.02, and at 0.2 past A = 1.8,
  // where the parachute is too sharp for N = 72), while at eps 0.05 it reaches A = 1 and the
  // parachute branch continues down to eps 0.014 (measured, standard preset).
  double es_A = 3.0;
  double es_eps = 0.05;
  // A compressed rim is a bending boundary layer of width about sqrt(B/|T1|), which at the
  // paper's B = 1e-5 outgrows the nodes in strong flow: there the continuation in eps stalls,
  // although a steady shape may exist. When a solve from the sphere (the routes above and the
  // refinement) fails on a compressed shape (ShapeEvidence::min_T1 < 0) with B below `bending`,
  // the capsule with B = `bending`, whose rim the nodes resolve, is solved at eps on the finest
  // nodes the solve reached, and B lowered there to the requested one in geometric steps.
  // ES A = 3, alpha 2%, a/R 0.9, eps 0.4: the continuation in eps stalls at eps 0.3924 at
  // N = 160; from B = 1e-3 the path reaches B = 1e-5, steady and stable, at N = 112 and 160
  // (bench/bending_path; docs/model.md, "Known limitations"). It costs a failing solve a minute
  // or two there, so only the standard, fine and extra presets set it (presets.cc). 0: never.
  double bending = 0.0;

  bool IsValid(std::string* error) const;
};

// SteadyMethod::kExplicit: Heun steps dt = step_factor * eps * (smallest node spacing), until the
// paper's criteria |dT1max/dt| < 1e-2 G_s Q/(pi R^3) and |d Delta p/dt| < 1e-2 G_s Q/(pi R^4)
// (in solver units |d dp/dt| < 1e-2/eps) hold over a window of `window` time units
// (capsule_explicit.cc).
struct CapsuleExplicitOptions {
  double step_factor = 0.5;
  double window = 0.1;
  int max_time_steps = 200000;

  bool IsValid(std::string* error) const;
};

// The work of one boundary-integral operator evaluation on N membrane intervals, in work units:
// (N/48)^2, one unit at N = 48. The membrane's single layer (N^2 target-element pairs) dominates
// as N grows. Measured per evaluation, with the Newton and continuation work around it, a unit is
// 5.4 to 8.3 ms of one core of the CI machine at N = 32 to 160 (docs/numerics.md, "Work units").
inline double EvaluationWork(int intervals) {
  const double r = intervals / 48.0;
  return r * r;
}

// One nested struct per component.
struct CapsuleSolverOptions {
  SteadyMethod method = SteadyMethod::kNewton;
  TubeOptions tube;
  QuadratureOptions quadrature;
  CapsuleResolutionOptions resolution;
  CapsuleAcceptanceOptions acceptance;
  CapsuleNewtonOptions newton;
  CapsuleContinuationOptions continuation;
  CapsuleRouteOptions routes;
  CapsuleExplicitOptions time_integration;
  double max_wall_seconds = 600.0;
  // The solve's work budget, in work units (EvaluationWork); 0: none. Unlike max_wall_seconds it
  // ends a solve at the same point on any machine and at any load, so that a fit's outcome does
  // not depend on them: reaching it is kWorkLimit.
  double max_work = 0.0;
  // Polled with the wall-time limit (once per Newton iteration or time step): when it returns
  // true the solve stops as kNotConverged, "stopped by request" (a fit's own time limit, or an
  // interrupted batch). Empty: never.
  std::function<bool()> stop;

  bool IsValid(std::string* error) const;
};

// What a steady solve leaves for a solve nearby besides its shape (a sweep's next eps, a fit's
// next evaluation): the shape sensitivity its Newton iteration measured and corrected, the
// stability check's sensitivity, the tube it was solved in (with its factorisation) and the last
// rejected node remap. Carried by the solution and handed back with it as a start, so that a
// solve depends on its parameters and its start only, never on what the solver did before.
// Opaque (capsule_impl.h); empty for a solution read from a file or not steady, and ignored by a
// solver with other tube or quadrature options.
struct CapsuleWarmState;

// The last shape a solve converged (the steady one, or where a failed continuation ended):
// the evidence behind its status, in the units of docs/model.md. NaN where no shape converged.
// A tail score above 1 is a shape the nodes do not resolve; a negative min_T1 is a compressed
// meridian, whose rim is a bending boundary layer of width about sqrt(B/|min_T1|) (docs/model.md,
// "Known limitations").
struct ShapeEvidence {
  double eps = std::numeric_limits<double>::quiet_NaN();         // where it was converged
  double tail_score = std::numeric_limits<double>::quiet_NaN();  // spectral tails / thresholds
  double min_T1 = std::numeric_limits<double>::quiet_NaN();      // in G_s, at the nodes
  double min_T2 = std::numeric_limits<double>::quiet_NaN();
  double max_C1 = std::numeric_limits<double>::quiet_NaN();  // in 1/R, at the nodes
  int intervals = 0;  // its N (a finer solver that converged no shape keeps the coarser one's)
  // In V/R, the largest real part of the eigenvalues of the shape dynamics (as max_growth_rate)
  // at a shape where the continuation in eps stalled and the branch was followed in its
  // arclength, whose full Jacobian is measured there anyway; NaN otherwise. Near zero, the
  // Jacobian is singular there: a fold, or a loss of stability.
  double growth_rate = std::numeric_limits<double>::quiet_NaN();
  bool valid() const { return !std::isnan(eps); }
};

struct CapsuleSolution {
  SolveStatus status = SolveStatus::kNotConverged;
  SolveFailure failure = SolveFailure::kStalled;  // why not steady, typed (solve_status.h)
  std::string message;
  CapsuleParameters parameters;
  double eps = 0.0;               // the target if steady, else the last eps reached steadily
  // Where the steady branch turned back, when a fold was located (the verdict's eps with kFold;
  // with another failure, a fold the branch was followed past, NaN when none).
  double fold_eps = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix2Xd nodes;         // steady profile (x, r) at the material nodes, front pole first
  MaterialMap map;                // the nodes' material angles: theta_i = map.MaterialAngle(pi i/N)
  MembraneState membrane;
  double U = 0.0;                 // U/V
  double dp = 0.0;                // Delta p pi R^3/(mu Q), from the end discs
  double dp_reciprocal = 0.0;     // the same from the reciprocal identity
  double Lx = 0, Ly = 0, Lfr = 0, Lm = 0, Cf = 0, Cr = 0, T1f = 0, T1r = 0, T1max = 0,
         lambda1_max = 0;
  double volume_error = 0.0;      // |V - V0|/V0
  double residual = 0.0;          // final max velocity residual, in V
  double max_growth_rate = std::numeric_limits<double>::quiet_NaN();  // largest Re(eigenvalue),
                                  // in V/R, when the stability check ran
  ShapeEvidence last_shape;       // the shape behind the status (see ShapeEvidence)
  int iterations = 0;             // Newton iterations (time steps for kExplicit)
  int operator_evaluations = 0;   // boundary-integral operator assemblies
  double work = 0.0;              // their work units (EvaluationWork), as max_work counts them
  int continuation_steps = 0;
  int membrane_intervals = 0;     // the N the result was computed with (adaptive resolution)
  double wall_h = 0.0;            // the wall element length it was computed with (the film)
  double wall_seconds = 0.0;
  SolveCost cost;                                // wall_seconds by component of the method
  std::shared_ptr<const CapsuleWarmState> warm;  // for Solve(p, *this); set when steady
};

// The model parameters a steady solution is differentiated in (CapsuleSolver::Sensitivity): the
// pre-inflation alpha, the law's parameter (C, Psi or A; MembraneLaw) and eps.
enum class ModelParameter { kAlpha, kLawParameter, kEps };

// The first derivatives of a steady solution in its parameters, by the implicit function theorem
// (capsule_sensitivity.cc): at the steady state F(Z, p) = 0 (the equations above), so
//   dZ/dp = -J^-1 dF/dp,
// with J the full Jacobian of F in the unknowns Z (the frozen operator plus the measured shape
// sensitivity) and dF/dp = P G d(Delta f/eps)/dp: the parameters enter through the membrane load
// only (alpha through the reference radius and the pre-stress, the law parameter through the
// tensions and the bending Poisson ratio, eps through 1/eps). Derivatives of the nodes are taken
// on the solution's own material nodes (its map held fixed). `ok` false, with the typed reason,
// when J is singular (a fold: no derivative exists there) or the solution is not one these
// options solve.
struct CapsuleSensitivity {
  bool ok = false;
  SolveFailure failure = SolveFailure::kNone;
  std::string message;
  std::vector<Eigen::Matrix2Xd> nodes;  // d nodes/dp_k (in R per unit of p_k), per parameter asked
  std::vector<double> U;                // dU/dp_k (in V)
  int operator_evaluations = 0;         // boundary-integral operator assemblies it took
  double wall_seconds = 0.0;
};

class CapsuleSolver {
 public:
  explicit CapsuleSolver(const CapsuleSolverOptions& options = {});
  ~CapsuleSolver();
  CapsuleSolver(const CapsuleSolver&) = delete;
  CapsuleSolver& operator=(const CapsuleSolver&) = delete;

  const CapsuleSolverOptions& options() const { return options_; }

  // From the inflated sphere, with continuation in eps.
  CapsuleSolution Solve(const CapsuleParameters& p);
  // From a neighbouring steady solution of the same kind of law: continuation in eps from
  // start.eps, the start's shape the first guess and its warm state the first sensitivity, at the
  // start's N (resolution.membrane_intervals up to max_membrane_intervals) and on its wall (one
  // the film check refined, when the options allow it). When that continuation fails, the solve
  // starts again from the sphere (routes.cold_fallback). A start of another law kind or N, or not
  // steady, is ignored.
  CapsuleSolution Solve(const CapsuleParameters& p, const CapsuleSolution& start);

  // The derivatives of the steady solution s in `parameters` (CapsuleSensitivity). s must be
  // steady and of an N and wall these options solve; its warm state (the tube factorisation, the
  // Broyden-corrected shape sensitivity, the stability check's when measured at s itself) is used
  // when present. Costs one operator evaluation, plus a few GMRES products per parameter (one
  // evaluation each), or none when the stability check measured the sensitivity at s, or the
  // measured shape sensitivity (4N/3) where GMRES does not converge (capsule_sensitivity.cc).
  CapsuleSensitivity Sensitivity(const CapsuleSolution& s,
                                 const std::vector<ModelParameter>& parameters);

  // The steady profile as a dense polyline: `points` points equally spaced in the spectral angle,
  // on the Chebyshev series through the nodes (spectrally accurate between them), front first.
  static Eigen::Matrix2Xd ProfileCurve(const CapsuleSolution& s, int points);

 private:
  struct Impl;
  // The solver with `intervals` and wall elements of wall_h (0: the tube's wall_h): impl_'s, or
  // a finer one, built on first use and kept for its tube factorisation; nullptr for another N
  // or wall than the options allow.
  Impl* ImplFor(int intervals, double wall_h = 0.0);
  CapsuleSolverOptions options_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::unique_ptr<Impl>> finer_;
};

}  // namespace capfit

#endif  // CAPFIT_FORWARD_CAPSULE_H_
