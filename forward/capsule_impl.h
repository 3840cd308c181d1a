// Internal to the steady capsule solver (forward/capsule.h), included only by its components:
// the solver's state (CapsuleSolver::Impl) and what the components share. One file per concept:
//   capsule_shape.cc         shape unknowns, node maps and spectral tails (the 2/3 rule)
//   capsule_residual.cc      the steady residual and its frozen-operator Jacobian (eq. 2.20)
//   capsule_newton.cc        pseudo-transient Newton
//   capsule_krylov.cc        its matrix-free steps with the full Jacobian (GMRES)
//   capsule_stability.cc     the resolution and linear-stability checks of a converged shape
//   capsule_continuation.cc  continuation in eps and the routes through parameter space
//   capsule_descriptors.cc   the profile descriptors (the paper's figure 2) and the sphere
//   capsule_explicit.cc      the paper's explicit time integration
//   capsule.cc               the public entry points
#ifndef CAPFIT_FORWARD_CAPSULE_IMPL_H_
#define CAPFIT_FORWARD_CAPSULE_IMPL_H_

#include <Eigen/Core>
#include <Eigen/LU>
#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "forward/capsule.h"
#include "forward/membrane_boundary.h"
#include "forward/solve_cost.h"

namespace capfit {
namespace capsule_internal {

using Clock = std::chrono::steady_clock;

inline double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A problem instance: the parameters and what follows from them.
struct Problem {
  CapsuleParameters p;
  MembraneModel model;
  double V0 = 0.0;
  double prestress_pressure = 0.0;  // 2 T0/a, removed from the load (G annihilates it)
};

Problem MakeProblem(const CapsuleParameters& p);

// A failure where it happened: its typed reason, and the words for the solution's message.
struct Failure {
  SolveFailure reason = SolveFailure::kStalled;
  std::string what;
  void Set(SolveFailure r, std::string w) {
    reason = r;
    what = std::move(w);
  }
};

// Marks `out` failed for `f`, with `message` (kFold is the one reason that is kNoSteadyState).
inline void Fail(CapsuleSolution* out, const Failure& f, std::string message) {
  out->status =
      f.reason == SolveFailure::kFold ? SolveStatus::kNoSteadyState : SolveStatus::kNotConverged;
  out->failure = f.reason;
  out->message = std::move(message);
}

// A route's failure on its intermediate parameters (another pre-inflation or area modulus, a
// detour's flow strength) is no verdict on the requested capsule: a fold located there is a
// failed path, not a turning point of the requested branch.
inline CapsuleSolution Intermediate(CapsuleSolution s) {
  s.fold_eps = std::numeric_limits<double>::quiet_NaN();
  if (s.failure == SolveFailure::kFold) {
    s.status = SolveStatus::kNotConverged;
    s.failure = SolveFailure::kStalled;
    s.message = "on the route's intermediate capsule: " + s.message;
  }
  return s;
}

// One evaluation of the steady residual at a shape (capsule_residual.cc).
struct Evaluation {
  bool ok = false;
  Failure error;
  MembraneState membrane;
  Eigen::VectorXd load;      // stacked Delta f minus the uniform pre-stress pressure
  Eigen::MatrixXd G;         // effective single layer on the membrane
  Eigen::MatrixXd response;  // container traction per unit membrane traction
  Eigen::VectorXd velocity;  // stacked membrane velocity
  Eigen::VectorXd F;
  double volume = 0.0;
  double x_min = 0.0, x_max = 0.0;
  double velocity_residual = 0.0;
};

// Largest |c_k| over the top third of the modes, relative to the largest |c_k|.
double SpectralTail(const Eigen::VectorXd& c);

// Every number a steady solution reports is finite.
bool FiniteSolution(const CapsuleSolution& s);

// The sensitivity the last stability check measured (GrowthRate), and where: a check at a state
// whose nodes and load/eps are within kReuse (relative) of it, in the same tube (its bounds
// decide it) and on the same nodes (SetMap clears it), reuses it. The term is (dG/dX) load/eps
// and so changes by O(kReuse) there. On an ES shape a reused rate differed from a fresh
// measurement by 4.7e-5 of the rate at eps 1e-4 (relative) away and by 4.6e-4 at 1e-3
// (Capsule.StabilityCheckReusesANearbySensitivity; a scratch sweep). Where the rate's sign is
// what is sought (the buckling onset of forward/critical.h), the onset moves by at most about
// kReuse in eps, below that search's tolerance (1e-4, or 1% of eps_c). A fit's forward
// differences solve each profile at parameters 1e-4 (relative) apart, and every compressed
// shape among them needs a check (4N/3 operator evaluations when measured).
struct CheckedSensitivity {
  static constexpr double kReuse = 1e-3;
  Eigen::MatrixXd E;
  Eigen::Matrix2Xd nodes;
  Eigen::VectorXd load_over_eps;
  double lo = 0.0, hi = 0.0;
  // Measured at a shape and load within `tolerance` (relative) of X and f, in the same tube.
  bool Near(const Eigen::Matrix2Xd& X, const Eigen::VectorXd& f, double c_lo, double c_hi,
            double tolerance = kReuse) const {
    if (E.size() == 0 || c_lo != lo || c_hi != hi) return false;
    const double scale = nodes.cwiseAbs().maxCoeff(), load = load_over_eps.cwiseAbs().maxCoeff();
    return (X - nodes).cwiseAbs().maxCoeff() <= tolerance * scale &&
           (f - load_over_eps).cwiseAbs().maxCoeff() <= tolerance * load;
  }
};

}  // namespace capsule_internal

using capsule_internal::Clock;
using capsule_internal::Evaluation;
using capsule_internal::Fail;
using capsule_internal::Failure;
using capsule_internal::FiniteSolution;
using capsule_internal::Intermediate;
using capsule_internal::MakeProblem;
using capsule_internal::Problem;
using capsule_internal::Seconds;
using capsule_internal::SpectralTail;

// What a steady solve leaves for the next solve nearby (capsule.h): the shape sensitivity its
// Newton iteration measured and Broyden-corrected, the last stability check's sensitivity, the
// tube it was solved in (shared, immutable: a discarded attempt restores it, a warm start reuses
// its factorisation), and the tail score of the last rejected remap (so that a fit's many nearby
// solves do not retry it). With the N and the discretisation it belongs to.
struct CapsuleWarmState {
  int intervals = 0;
  TubeOptions tube;
  QuadratureOptions quadrature;
  Eigen::MatrixXd geometric;  // (dG/dX) load/eps, reused while shapes are close
  capsule_internal::CheckedSensitivity checked;
  std::shared_ptr<const ContainerSolver> container;
  double container_lo = 0.0, container_hi = 0.0;
  double rejected_score = 0.0;
};

struct CapsuleSolver::Impl {
  explicit Impl(const CapsuleSolverOptions& o);

  CapsuleSolverOptions options;
  MeridianSpectral sp;
  int modes;                // M
  Eigen::MatrixXd basis;    // stacked nodal (x_j, r_j) <- shape coefficients
  Eigen::MatrixXd project;  // shape/residual modes <- stacked nodal field (x even, r odd)
  // What this solve carries from its start and hands to the next (capsule.h, CapsuleWarmState):
  // set at the beginning of every solve, from the start's or empty.
  CapsuleWarmState state;
  int operator_evaluations = 0;
  int iterations = 0;
  // The work of the solve under way, in the units of CapsuleSolverOptions::max_work (set by
  // CapsuleSolver::Solve for every solver it uses, which all count into it; null: not counted).
  double* work = nullptr;
  // The meter of the solve under way (set by CapsuleSolver::Solve for every solver it uses).
  CostMeter* meter = nullptr;
  CostMeter::Scope Time(SolveComponent c) const { return CostMeter::Scope(meter, c); }
  int geometric_iteration = -1000;  // value of `iterations` when state.geometric was measured
  static constexpr int kRefreshInterval = 12;
  Clock::time_point start;
  // The last shape that these nodes could not resolve (set by Continue when it returns
  // kUnderResolved, cleared by CapsuleSolver::Solve): where a solver with more intervals takes
  // over. `score` is its TailScore.
  struct Handover {
    bool valid = false;
    CapsuleParameters p;
    Eigen::Matrix2Xd nodes;
    MaterialMap map;
    double U = 0.0, eps = 0.0;
    double score = 0.0;
    // The last shape before this one on the same continuation that these nodes did resolve
    // (null when there was none): where the finer solver starts again when this shape,
    // re-sampled on its nodes, does not converge there.
    std::shared_ptr<const Handover> last_resolved;
    // Of two shapes the routes handed over for `target`, the one more resolution most likely
    // makes steady: a shape of the target itself, then one of a route's intermediate capsule at
    // the target's eps, then any other; among equals, the one nearer the resolution limit.
    bool BetterThan(const Handover& other, const CapsuleParameters& target) const;
  } handover;
  Handover Here(const Problem& pr, const Eigen::VectorXd& Z, double eps, double score) const {
    return {true, pr.p, NodesOf(Z), sp.map(), Z[shape_unknowns()], eps, score, nullptr};
  }
  void HandOver(const Problem& pr, const Eigen::VectorXd& Z, double eps, double score,
                const Handover& resolved) {
    handover = Here(pr, Z, eps, score);
    if (resolved.valid) handover.last_resolved = std::make_shared<const Handover>(resolved);
  }

  int n() const { return sp.intervals(); }
  int shape_unknowns() const { return 2 * modes; }

  // Z = (a_0..a_M, b_1..b_(M-1), U, kappa).
  Eigen::Matrix2Xd NodesOf(const Eigen::VectorXd& Z) const {
    const Eigen::VectorXd stacked = basis * Z.head(shape_unknowns());
    return Eigen::Map<const Eigen::Matrix2Xd>(stacked.data(), 2, n() + 1);
  }
  Eigen::VectorXd Pack(const Eigen::Matrix2Xd& X, double U, double kappa) const {
    Eigen::VectorXd Z(shape_unknowns() + 2);
    Z.head(shape_unknowns()) = project * Eigen::Map<const Eigen::VectorXd>(X.data(), X.size());
    Z[shape_unknowns()] = U;
    Z[shape_unknowns() + 1] = kappa;
    return Z;
  }

  bool OutOfWork() const { return work && options.max_work > 0.0 && *work > options.max_work; }
  bool OutOfTime() const {
    return OutOfWork() || Seconds(start) > options.max_wall_seconds ||
           (options.stop && options.stop());
  }
  // Why OutOfTime() is true.
  Failure StopReason() const {
    if (options.stop && options.stop()) return {SolveFailure::kStopped, "stopped by request"};
    if (OutOfWork()) return {SolveFailure::kWorkLimit, "work limit reached"};
    return {SolveFailure::kTimeLimit, "wall-time limit reached"};
  }

  // Uses the material nodes of `map` from now on; the measured shape sensitivity belongs to the
  // old nodes and is dropped.
  void SetMap(const MaterialMap& map) {
    if (map.strength == sp.map().strength && map.center == sp.map().center &&
        map.width == sp.map().width)
      return;
    sp = MeridianSpectral(n(), map);
    ForgetSensitivities();
  }

  void ForgetSensitivities() {
    state.geometric.resize(0, 0);
    geometric_iteration = -1000;
    state.checked = {};
  }

  // Adopts the state a steady solution of this solver's kind left (its nodes' N and the same tube
  // and quadrature options); starts empty otherwise.
  void Adopt(const CapsuleWarmState* from) {
    geometric_iteration = -1000;
    if (from && from->intervals == n() && from->tube == options.tube &&
        from->quadrature == options.quadrature) {
      state = *from;
      return;
    }
    state = {};
    state.intervals = n();
    state.tube = options.tube;
    state.quadrature = options.quadrature;
  }

  // The shape Z (on the current nodes) re-interpolated at the material angles of `map`'s nodes
  // and projected on the shape modes there; U and kappa unchanged.
  Eigen::VectorXd Reexpress(const Eigen::VectorXd& Z, const MaterialMap& map) const;

  // Spectral tails of a converged shape (geometry, tension), relative to their largest mode.
  void Tails(const Eigen::VectorXd& Z, const Evaluation& ev, double* geometry,
             double* tension) const;
  // The larger of the two tails relative to its threshold (1: at the resolution limit).
  double TailScore(const Eigen::VectorXd& Z, const Evaluation& ev) const;
  // The evidence of a converged shape at eps (CapsuleSolution::last_shape).
  ShapeEvidence EvidenceOf(const Eigen::VectorXd& Z, double eps, const Evaluation& ev) const;

  // The next node map for a converged shape whose tails approach the resolution thresholds:
  // centred on the largest meridian curvature behind the equator (a parachute's rim), with the
  // node spacing there halved relative to the current map. False when no denser map is wanted
  // or allowed.
  // `score` is TailScore(Z, ev).
  bool DenserMap(const Evaluation& ev, double score, MaterialMap* map) const;

  // Clusters the nodes while the converged shape Z at eps asks for it (DenserMap), re-converging
  // after each remap; a remap that does not re-converge, or does not lower the tails, is undone
  // (and not retried before the tails have grown by half). `previous` (the last continuation
  // point, for the secant predictor) follows the nodes.
  void AdaptNodes(const Problem& pr, double eps, double tolerance, Eigen::VectorXd* Z,
                  Evaluation* ev, Eigen::VectorXd* previous, int* remaps);

  // Axial extent of the meridian from the series (dense sampling).
  static void Extent(const MembraneBoundary& m, double* lo, double* hi);

  void EnsureContainer(double lo, double hi);

  // Membrane load with the pre-stress pressure removed, stacked; false for degenerate shapes.
  bool Load(const Problem& pr, const Eigen::Matrix2Xd& X, MembraneState* s, Eigen::VectorXd* load,
            Failure* error) const;

  bool Evaluate(const Problem& pr, const Eigen::VectorXd& Z, double eps, Evaluation* ev);

  // The forward-difference step of the shape derivatives (FrozenJacobian, GeometricTerm,
  // KrylovStep), in R.
  static double DifferenceStep(const Problem& pr) { return 1e-7 * pr.p.size; }

  // Jacobian with G frozen: P (du_P/dX + (1/eps) G dload/dX) B, exact volume and gauge rows.
  bool FrozenJacobian(const Problem& pr, const Eigen::VectorXd& Z, double eps, const Evaluation& ev,
                      Eigen::MatrixXd* J) const;

  // The part of the Jacobian the frozen operator misses, (dG/dX) load / eps, by finite
  // differences of the full residual (one operator evaluation per unknown coordinate).
  bool GeometricTerm(const Problem& pr, const Eigen::VectorXd& Z, double eps, const Evaluation& ev,
                     const Eigen::MatrixXd& J_frozen, Eigen::MatrixXd* E);

  // Resolution check of a converged shape (CapsuleAcceptanceOptions).
  bool Resolved(const Eigen::VectorXd& Z, const Evaluation& ev, Failure* why) const;

  // Largest real part of the eigenvalues of the shape dynamics dZ/dt = F(Z) linearised at a
  // converged state, with U and kappa eliminated through the volume and gauge constraints
  // (an index-2 system: the tangent space of the constraints, projected dynamics). Uses the full
  // Jacobian (frozen part plus the measured shape sensitivity). False if it cannot be formed.
  bool GrowthRate(const Problem& pr, const Eigen::VectorXd& Z, double eps, const Evaluation& ev,
                  double* rate);
  // The same from a full Jacobian Jt (frozen part plus shape sensitivity) at a converged state.
  bool RateOf(const Eigen::MatrixXd& Jt, double* rate) const;

  // A tension below zero somewhere: the equilibrium may be unstable (acceptance.check_stability).
  static bool Compressed(const MembraneState& s) {
    return std::min(s.T1.minCoeff(), s.T2.minCoeff()) < 0.0;
  }

  // The volume and gauge constraints to 1e-4 of the velocity tolerance (1e-12 at the default
  // 1e-8), never below 1e-12 (the volume quadrature's round-off). A loose intermediate
  // continuation point held to 1e-12 took two or three iterations more per step, spent on the
  // constraints alone, which its successor's Newton corrects anyway.
  bool Converged(const Evaluation& ev, double tolerance) const {
    const int q = shape_unknowns();
    const double constraints = std::max(1e-12, 1e-4 * tolerance);
    return ev.ok && ev.velocity_residual <= tolerance && std::abs(ev.F[q]) <= constraints &&
           std::abs(ev.F[q + 1]) <= constraints;
  }

  // kFull: the solver's iteration, at most newton.max_iterations. kProbe: a cheap attempt that may
  // fail, at most newton.direct_iterations, with no measured shape sensitivity (2N operator
  // evaluations), given up at the first rejected step or residual that does not fall (the
  // successful probes of docs/accuracy.md fall at every iteration).
  enum class NewtonMode { kFull, kProbe };

  // Pseudo-transient Newton (Kelley & Keyes 1998, SIAM J. Numer. Anal. 35, 508): steps solve
  // (J - M/dtau) delta = -F, with M the identity on the node coordinates (the residual there is
  // the node velocity dX/dt in the capsule frame) and zero on U, kappa and the constraints; dtau
  // grows by switched evolution relaxation, dtau_(k+1) = dtau_k |F_k| / |F_(k+1)|, so the
  // iteration follows the physical relaxation towards the steady shape while far from it and
  // becomes Newton near it. J is the frozen-operator Jacobian with Broyden corrections; in kFull
  // mode, once the convergence is slow, the measured shape sensitivity too (GeometricTerm), or
  // from newton.krylov_from_intervals on the full Jacobian matrix-free (KrylovStep).
  bool Newton(const Problem& pr, double eps, double tolerance, double dtau, Eigen::VectorXd* Z,
              Evaluation* ev, Failure* why, NewtonMode mode);

  // The border of the arclength corrector's system: the column dF/deps and the row (tz^T, w2 te).
  struct KrylovBorder {
    Eigen::VectorXd F_eps, row_z;
    double row_eps = 0.0;
  };
  // The Newton step (J - M/dtau) step = rhs with the full Jacobian J, matrix-free (bordered by
  // `border` when given: the step then has one more row, eps): GMRES on forward differences of
  // the residual, preconditioned by the quasi-Newton matrix `quasi` (the frozen-operator
  // Jacobian with its Broyden correction, shifted and bordered likewise) and started from its
  // step, *step. False, with *step unchanged, when a product cannot be evaluated.
  // GMRES's limits: at most `products` (its restart length too) and the relative residual
  // `tolerance`; `reached` is set to the relative residual it reached.
  struct KrylovLimits {
    int products = 12;
    double tolerance = 0.05;
    double* reached = nullptr;
  };
  KrylovLimits NewtonKrylovLimits() const {
    return {options.newton.krylov_iterations, options.newton.krylov_tolerance, nullptr};
  }
  bool KrylovStep(const Problem& pr, double eps, const Eigen::VectorXd& Z, const Evaluation& ev,
                  const Eigen::PartialPivLU<Eigen::MatrixXd>& quasi, double dtau,
                  const KrylovBorder* border, const Eigen::VectorXd& rhs, Eigen::VectorXd* step,
                  const KrylovLimits& limits);

  // A converged point of the steady branch, on the current nodes.
  struct BranchPoint {
    Eigen::VectorXd Z;
    double eps = 0.0;
    Evaluation ev;
  };
  enum class BranchEnd { kTarget, kFold, kFailed };
  static constexpr int kMaxBranchSteps = 120;
  // The unit tangent (in the arclength metric diag(1, w2)) at `at`, oriented along (tz0, te0)
  // (capsule_branch.cc); false when the bordered system is singular or a shape degenerate.
  bool BranchTangent(const Problem& pr, const BranchPoint& at, const Eigen::MatrixXd& correction,
                     double w2, const Eigen::VectorXd& tz0, double te0, Eigen::VectorXd* tz,
                     double* te) const;
  // Newton on F(Z, eps) = 0 and the arclength condition <(tz, te), y - y_0> = 0 from the
  // predictor y_0 = *y; `correction` (the shape sensitivity) is Broyden-updated.
  bool ArclengthCorrect(const Problem& pr, double tolerance, const Eigen::VectorXd& tz, double te,
                        double w2, Eigen::MatrixXd* correction, BranchPoint* y, Failure* why);
  // Pseudo-arclength continuation from the converged (Z0, eps0) and *last towards pr.p.eps,
  // through turning points: kTarget with *last the steady shape there (to the velocity
  // tolerance); kFold when the branch turns back at *fold_eps and then runs away (beyond the
  // stretch or length bounds) without turning again; kFailed with `why` otherwise. Every point
  // is resolved (TailScore <= 1), or the branch ends as kUnderResolved; the nodes are clustered
  // on the way as in the continuation in eps (AdaptNodes, counting *remaps).
  // *start_rate is the growth rate (GrowthRate) at *last as given, from the full Jacobian the
  // continuation measures there anyway (NaN when it could not be formed).
  BranchEnd FollowBranch(const Problem& pr, double tolerance, const Eigen::VectorXd& Z0,
                         double eps0, BranchPoint* last, int* remaps, double* fold_eps,
                         double* start_rate, Failure* why);

  void Describe(const Problem& pr, const Eigen::VectorXd& Z, double eps, const Evaluation& ev,
                CapsuleSolution* out) const;

  CapsuleSolution Continue(const Problem& pr, Eigen::VectorXd Z, double eps_start);
  CapsuleSolution Sphere(const Problem& pr);
  CapsuleSolution Explicit(const Problem& pr, Eigen::VectorXd Z);
  // The capsule pre-inflated by routes.alpha continued from the sphere to max(p.eps, eps_detour),
  // then along Path to p.
  CapsuleSolution ViaPreInflation(const CapsuleParameters& p, double eps_detour);
  // The Evans-Skalak capsule with A = routes.es_A solved at p.eps, then along Path to p.
  CapsuleSolution ViaStifferArea(const CapsuleParameters& p);
  // The capsule with B = routes.bending solved at p.eps from the sphere, then B lowered there to
  // p's in geometric steps.
  CapsuleSolution ViaStifferBending(const CapsuleParameters& p);
  // From the steady s of `from` (same law kind) to `to`: the pre-inflation and law parameter at
  // from.eps, then eps to to.eps; s's failure when it is not steady, or the first failing step.
  CapsuleSolution Path(const CapsuleParameters& from, CapsuleSolution s,
                       const CapsuleParameters& to);

  // The start of a continuation from eps = 0 on uniform nodes: the inflated sphere, or for a
  // capsule nearly as wide as the tube (whose sphere would touch the wall) the squeezed spheroid
  // of its volume (CapsuleContinuationOptions::max_start_radius). Starts with an empty state
  // (no sensitivity, a new tube), so that a solve from the sphere, or a route's leg from it, is
  // the same whatever preceded it: where two equilibria lie close together (past a buckling
  // onset, forward/critical.h) the Newton path decides which one is found.
  Eigen::VectorXd ColdStart(double size) {
    SetMap(MaterialMap{});
    Adopt(nullptr);
    const double b = std::min(size, options.continuation.max_start_radius);
    return Pack(SpheroidNodes(size, b, sp), 2.0 * (1.0 - 0.5 * b * b), 0.0);
  }
};
}  // namespace capfit

#endif  // CAPFIT_FORWARD_CAPSULE_IMPL_H_
