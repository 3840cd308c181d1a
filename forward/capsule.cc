#include "forward/capsule.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iterator>

#include "forward/branch_fold.h"
#include "forward/gsl_errors.h"
#include "forward/membrane_boundary.h"
#include "forward/rigid_sphere.h"

namespace capfit {

bool CapsuleParameters::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!IsValidLaw(law, error)) return false;
  if (!(alpha >= 0.0 && alpha <= 0.5)) return fail("pre-inflation alpha must be in [0, 0.5]");
  if (!(size > 0.0 && size <= 1.0))
    return fail("size a/R must be in (0, 1]: a capsule wider than the tube is not modelled");
  if (!(eps >= 0.0 && eps <= 10.0)) return fail("capillary number eps must be in [0, 10]");
  if (!(bending >= 0.0 && bending <= 1.0)) return fail("bending modulus B must be in [0, 1]");
  return true;
}

bool CapsuleSolverOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (membrane_intervals < 8 || membrane_intervals > 512)
    return fail("membrane_intervals must be in [8, 512]");
  if (!(velocity_tolerance > 0.0)) return fail("velocity_tolerance must be > 0");
  if (max_newton_iterations < 1) return fail("max_newton_iterations must be >= 1");
  if (direct_iterations < 0) return fail("direct_iterations must be >= 0");
  if (!(min_eps_step > 0.0 && min_eps_step <= initial_eps_step && initial_eps_step <= max_eps_step))
    return fail("need 0 < min_eps_step <= initial_eps_step <= max_eps_step");
  if (max_continuation_steps < 1) return fail("max_continuation_steps must be >= 1");
  if (!(route_alpha > 0.0 && route_eps > 0.0 && route_first_eps > 0.0))
    return fail("route_alpha, route_eps and route_first_eps must be > 0");
  if (!(route_es_A > 0.0)) return fail("route_es_A must be > 0");
  if (!(max_start_radius > 0.0 && max_start_radius <= 1.0))
    return fail("max_start_radius must be in (0, 1]");
  if (!(explicit_step_factor > 0.0 && explicit_window > 0.0 && max_time_steps >= 1))
    return fail("explicit_step_factor, explicit_window and max_time_steps must be > 0");
  return tube.IsValid(error) && quadrature.IsValid(error);
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A problem instance: the parameters and what follows from them.
struct Problem {
  CapsuleParameters p;
  MembraneModel model;
  double V0 = 0.0;
  double prestress_pressure = 0.0;  // 2 T0/a, removed from the load (G annihilates it)
};

Problem MakeProblem(const CapsuleParameters& p) {
  Problem pr;
  pr.p = p;
  pr.model = {p.law, p.size / (1.0 + p.alpha), p.bending};
  pr.V0 = 4.0 / 3.0 * M_PI * p.size * p.size * p.size;
  pr.prestress_pressure = 2.0 * IsotropicTension(p.law, p.alpha) / p.size;
  return pr;
}

struct Evaluation {
  bool ok = false;
  std::string error;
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
double SpectralTail(const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size()) - 1;
  const int first = (2 * n) / 3;
  return c.tail(n + 1 - first).cwiseAbs().maxCoeff() / c.cwiseAbs().maxCoeff();
}

}  // namespace

struct CapsuleSolver::Impl {
  explicit Impl(const CapsuleSolverOptions& o)
      : options(o), sp(o.membrane_intervals), modes(std::max(4, (2 * o.membrane_intervals) / 3)) {
    // Shape unknowns: the Chebyshev coefficients a_0..a_M of x and b_1..b_(M-1) of r, M = 2N/3
    // (the 2/3 rule): the membrane mechanics and the integrals run on the N + 1 nodes, and the
    // residual is projected on the same M modes. Without this the collocation admits odd-even
    // (sawtooth) equilibria that the load hardly resists.
    const int n = o.membrane_intervals, M = modes, q = 2 * M;
    basis = Eigen::MatrixXd::Zero(2 * (n + 1), q);
    project = Eigen::MatrixXd::Zero(q, 2 * (n + 1));
    for (int j = 0; j <= n; ++j) {
      for (int k = 0; k <= M; ++k) basis(2 * j, k) = std::cos(k * sp.theta()[j]);
      for (int k = 1; k < M; ++k)
        basis(2 * j + 1, M + k) = (j == 0 || j == n) ? 0.0 : std::sin(k * sp.theta()[j]);
      Eigen::VectorXd unit = Eigen::VectorXd::Zero(n + 1);
      unit[j] = 1.0;
      const Eigen::VectorXd ce = sp.Coefficients(unit, Parity::kEven);
      const Eigen::VectorXd co = sp.Coefficients(unit, Parity::kOdd);
      for (int k = 0; k <= M; ++k) project(k, 2 * j) = ce[k];
      for (int k = 1; k < M; ++k) project(M + k, 2 * j + 1) = co[k];
    }
  }

  CapsuleSolverOptions options;
  MeridianSpectral sp;
  int modes;                // M
  Eigen::MatrixXd basis;    // stacked nodal (x_j, r_j) <- shape coefficients
  Eigen::MatrixXd project;  // shape/residual modes <- stacked nodal field (x even, r odd)
  std::shared_ptr<ContainerSolver> container;  // shared: a discarded attempt restores it
  double container_lo = 0.0, container_hi = 0.0;
  int operator_evaluations = 0;
  int iterations = 0;
  Eigen::MatrixXd geometric;  // last measured (dG/dX) load/eps, reused while shapes are close
  int geometric_iteration = -1000;  // value of `iterations` when it was measured
  static constexpr int kRefreshInterval = 12;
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
    bool Near(const Eigen::Matrix2Xd& X, const Eigen::VectorXd& f, double c_lo,
              double c_hi) const {
      if (E.size() == 0 || c_lo != lo || c_hi != hi) return false;
      const double scale = nodes.cwiseAbs().maxCoeff(), load = load_over_eps.cwiseAbs().maxCoeff();
      return (X - nodes).cwiseAbs().maxCoeff() <= kReuse * scale &&
             (f - load_over_eps).cwiseAbs().maxCoeff() <= kReuse * load;
    }
  } checked;
  // TailScore at the last rejected remap, kept across warm solves (which adopt the start's
  // nodes) so that a fit's many nearby solves do not retry it; reset by a solve from the sphere.
  double rejected_score = 0.0;
  Clock::time_point start;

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

  bool OutOfTime() const {
    return Seconds(start) > options.max_wall_seconds || (options.stop && options.stop());
  }
  // Why OutOfTime() is true.
  const char* StopReason() const {
    return options.stop && options.stop() ? "stopped by request" : "wall-time limit reached";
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
    geometric.resize(0, 0);
    geometric_iteration = -1000;
    checked = {};
  }

  // The shape Z (on the current nodes) re-interpolated at the material angles of `map`'s nodes
  // and projected on the shape modes there; U and kappa unchanged.
  Eigen::VectorXd Reexpress(const Eigen::VectorXd& Z, const MaterialMap& map) const {
    const int n = this->n(), q = shape_unknowns();
    const Eigen::VectorXd a = Z.head(modes + 1);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(modes);
    b.tail(modes - 1) = Z.segment(modes + 1, modes - 1);
    Eigen::Matrix2Xd X(2, n + 1);
    for (int j = 0; j <= n; ++j) {
      const double phi = sp.map().SpectralAngle(map.MaterialAngle(M_PI * j / n));
      X(0, j) = MeridianSpectral::Evaluate(a, Parity::kEven, phi, 0);
      X(1, j) = (j == 0 || j == n) ? 0.0 : MeridianSpectral::Evaluate(b, Parity::kOdd, phi, 0);
    }
    return Pack(X, Z[q], Z[q + 1]);
  }

  // Spectral tails of a converged shape (geometry, tension), relative to their largest mode.
  void Tails(const Eigen::VectorXd& Z, const Evaluation& ev, double* geometry,
             double* tension) const {
    *geometry = std::max(SpectralTail(Z.head(modes + 1)), SpectralTail(Z.segment(modes + 1, modes - 1)));
    *tension = SpectralTail(sp.Coefficients(ev.membrane.T1, Parity::kEven));
  }
  // The larger of the two tails relative to its threshold (1: at the resolution limit).
  double TailScore(const Eigen::VectorXd& Z, const Evaluation& ev) const {
    double geometry, tension;
    Tails(Z, ev, &geometry, &tension);
    return std::max(geometry / options.max_geometry_tail, tension / options.max_tension_tail);
  }

  // The next node map for a converged shape whose tails approach the resolution thresholds:
  // centred on the largest meridian curvature behind the equator (a parachute's rim), with the
  // node spacing there halved relative to the current map. False when no denser map is wanted
  // or allowed.
  // `score` is TailScore(Z, ev).
  bool DenserMap(const Evaluation& ev, double score, MaterialMap* map) const {
    static constexpr double kMaxStrength = 0.95;
    if (!options.adapt_nodes) return false;
    if (score <= options.adapt_tail_fraction || score <= 1.5 * rejected_score) return false;
    const double s = sp.map().strength;
    if (s >= kMaxStrength) return false;
    // The map's own modes decay as q^k = (1 - width)^k: keep them below 1e-5 at the last shape
    // mode, or the map itself is under-resolved.
    const double width = std::max(0.3, 1.0 - std::pow(1e-5, 1.0 / modes));
    const Eigen::VectorXd& theta = sp.material_angle();
    int rim = n();
    for (int j = 0; j <= n(); ++j)
      if (theta[j] > M_PI / 2 && ev.membrane.C1[j] > ev.membrane.C1[rim]) rim = j;
    *map = MaterialMap::ClusteredAt(theta[rim], std::min(kMaxStrength, 1.0 - 0.5 * (1.0 - s)), width);
    return true;
  }

  // Clusters the nodes while the converged shape Z at eps asks for it (DenserMap), re-converging
  // after each remap; a remap that does not re-converge, or does not lower the tails, is undone
  // (and not retried before the tails have grown by half). `previous` (the last continuation
  // point, for the secant predictor) follows the nodes.
  void AdaptNodes(const Problem& pr, double eps, double tolerance, Eigen::VectorXd* Z,
                  Evaluation* ev, Eigen::VectorXd* previous, int* remaps) {
    MaterialMap map;
    double score = TailScore(*Z, *ev);
    while (*remaps < options.max_remaps && DenserMap(*ev, score, &map)) {
      ++*remaps;
      const MaterialMap old = sp.map();
      Eigen::VectorXd Zr = Reexpress(*Z, map);
      const Eigen::VectorXd Pr = previous->size() ? Reexpress(*previous, map) : Eigen::VectorXd();
      SetMap(map);
      Evaluation trial;
      std::string why;
      const bool converged =
          Newton(pr, eps, tolerance, 100.0, &Zr, &trial, &why, NewtonMode::kFull);
      const double new_score = converged ? TailScore(Zr, trial) : score;
      if (!converged || new_score > 0.9 * score) {
        SetMap(old);
        rejected_score = score;
        return;
      }
      *Z = Zr;
      *ev = std::move(trial);
      *previous = Pr;
      score = new_score;
    }
  }

  // Axial extent of the meridian from the series (dense sampling).
  static void Extent(const MembraneBoundary& m, double* lo, double* hi) {
    *lo = 1e300;
    *hi = -1e300;
    const int samples = 8 * m.intervals();
    for (int k = 0; k <= samples; ++k) {
      const double x = m.At(M_PI * k / samples).x.x();
      *lo = std::min(*lo, x);
      *hi = std::max(*hi, x);
    }
  }

  void EnsureContainer(double lo, double hi) {
    if (container && lo >= container_lo && hi <= container_hi) return;
    container_lo = lo - 0.5;
    container_hi = hi + 0.5;
    container = std::make_shared<ContainerSolver>(
        MakeTubeContainer(container_lo, container_hi, options.tube), options.quadrature);
  }

  // Membrane load with the pre-stress pressure removed, stacked; false for degenerate shapes.
  bool Load(const Problem& pr, const Eigen::Matrix2Xd& X, MembraneState* s, Eigen::VectorXd* load,
            std::string* error) const {
    if (!ComputeMembraneState(X, pr.model, sp, s, error)) return false;
    load->resize(2 * (n() + 1));
    for (int j = 0; j <= n(); ++j)
      load->segment<2>(2 * j) = s->load.col(j) + pr.prestress_pressure * s->normal.col(j);
    return true;
  }

  bool Evaluate(const Problem& pr, const Eigen::VectorXd& Z, double eps, Evaluation* ev) {
    const int n = this->n(), q = shape_unknowns();
    const Eigen::Matrix2Xd X = NodesOf(Z);
    ev->ok = false;
    if (!Load(pr, X, &ev->membrane, &ev->load, &ev->error)) return false;
    if (ev->membrane.lambda1.maxCoeff() > options.max_lambda1) {
      ev->error = "meridian stretch beyond max_lambda1";
      return false;
    }
    const MembraneBoundary m(X, sp);
    Extent(m, &ev->x_min, &ev->x_max);
    const double length = ev->x_max - ev->x_min;
    if (!(length <= options.max_length)) {  // NaN too: the tube needs a length
      ev->error =
          std::isfinite(length) ? "capsule length beyond max_length" : "capsule length not finite";
      return false;
    }
    for (int j = 0; j <= n; ++j)
      if (X(1, j) >= 1.0) {
        ev->error = "membrane touches the tube wall";
        return false;
      }
    EnsureContainer(ev->x_min, ev->x_max);
    std::vector<Eigen::Vector2d> targets;
    std::vector<int> node;
    for (int j = 0; j <= n; ++j) {
      targets.push_back(X.col(j));
      node.push_back(j);
    }
    std::vector<Eigen::Vector2d> ctargets;
    for (const Target& t : container->targets()) ctargets.push_back(t.x);
    const QuadratureOptions& quad = options.quadrature;
    const Eigen::MatrixXd S_MM = AssembleMembraneSingleLayer(targets, node, m, quad);
    const Eigen::MatrixXd S_CM = AssembleMembraneSingleLayer(ctargets, {}, m, quad);
    const Eigen::MatrixXd S_MC =
        AssembleSingleLayer(PointTargets(targets), container->container().boundary, quad);
    ev->response = container->Solve(S_CM);
    ev->G = S_MM + S_MC * ev->response;
    ++operator_evaluations;
    // u = u_P - G f with the fluid traction f = -load/eps.
    ev->velocity = ev->G * ev->load / eps;
    for (int j = 0; j <= n; ++j) ev->velocity.segment<2>(2 * j) += PoiseuilleVelocity(X.col(j));
    const double U = Z[q], kappa = Z[q + 1];
    Eigen::VectorXd v = ev->velocity;  // u - U e_x - kappa n at the nodes
    for (int j = 0; j <= n; ++j) {
      v[2 * j] -= U + kappa * ev->membrane.normal(0, j);
      v[2 * j + 1] -= kappa * ev->membrane.normal(1, j);
    }
    ev->F.resize(q + 2);
    ev->F.head(q) = project * v;
    ev->velocity_residual = ev->F.head(q).cwiseAbs().maxCoeff();
    ev->volume = m.Volume();
    ev->F[q] = ev->volume / pr.V0 - 1.0;
    ev->F[q + 1] = 0.5 * (X(0, 0) + X(0, n));
    if (!ev->F.allFinite()) {
      ev->error = "non-finite residual";
      return false;
    }
    ev->ok = true;
    return true;
  }

  // Jacobian with G frozen: P (du_P/dX + (1/eps) G dload/dX) B, exact volume and gauge rows.
  bool FrozenJacobian(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                      const Evaluation& ev, Eigen::MatrixXd* J) const {
    const int n = this->n(), q = shape_unknowns(), m = q + 2;
    const Eigen::Matrix2Xd X = NodesOf(Z);
    Eigen::MatrixXd dv = Eigen::MatrixXd::Zero(2 * (n + 1), m);  // nodal residual per unknown
    const double h = 1e-7 * pr.p.size;
    MembraneState s;
    Eigen::VectorXd load;
    for (int c = 0; c < q; ++c) {
      const Eigen::VectorXd dX = basis.col(c);
      const Eigen::Matrix2Xd Xp = X + h * Eigen::Map<const Eigen::Matrix2Xd>(dX.data(), 2, n + 1);
      if (!Load(pr, Xp, &s, &load, nullptr)) return false;
      dv.col(c) = ev.G * ((load - ev.load) / (h * eps));
      for (int j = 0; j <= n; ++j) dv(2 * j, c) += -4.0 * X(1, j) * dX[2 * j + 1];  // du_P,x/dr
    }
    for (int j = 0; j <= n; ++j) {
      dv(2 * j, q) = -1.0;                                        // d/dU
      dv.block<2, 1>(2 * j, q + 1) = -ev.membrane.normal.col(j);  // d/dkappa
    }
    *J = Eigen::MatrixXd::Zero(m, m);
    J->topRows(q) = project * dv;
    J->block(q, 0, 1, q) = (MembraneBoundary(X, sp).VolumeGradient() / pr.V0).transpose() * basis;
    for (int k = 0; k <= modes; ++k) (*J)(q + 1, k) = (k % 2 == 0) ? 1.0 : 0.0;  // (x_0 + x_N)/2
    return true;
  }

  // The part of the Jacobian the frozen operator misses, (dG/dX) load / eps, by finite
  // differences of the full residual (one operator evaluation per unknown coordinate).
  bool GeometricTerm(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                     const Evaluation& ev, const Eigen::MatrixXd& J_frozen, Eigen::MatrixXd* E) {
    const int m = shape_unknowns() + 2;
    const double h = 1e-7 * pr.p.size;
    *E = Eigen::MatrixXd::Zero(m, m);
    Evaluation e2;
    for (int c = 0; c < shape_unknowns(); ++c) {
      Eigen::VectorXd Zp = Z;
      Zp[c] += h;
      if (!Evaluate(pr, Zp, eps, &e2)) return false;
      E->col(c) = (e2.F - ev.F) / h - J_frozen.col(c);
    }
    return true;
  }

  // Resolution check of a converged shape (CapsuleSolverOptions::max_geometry_tail).
  bool Resolved(const Eigen::VectorXd& Z, const Evaluation& ev, std::string* why) const {
    double tail_g, tail_t;
    Tails(Z, ev, &tail_g, &tail_t);
    if (tail_g <= options.max_geometry_tail && tail_t <= options.max_tension_tail) return true;
    char buf[320];
    const MaterialMap& map = sp.map();
    std::snprintf(buf, sizeof buf,
                  "under-resolved with N = %d (spectral tail: geometry %.1e, tension %.1e; nodes "
                  "%.1f times denser at theta = %.2f); use a finer preset", n(), tail_g, tail_t,
                  1.0 / map.MaterialAngleRate(map.center), map.MaterialAngle(map.center));
    *why = buf;
    return false;
  }

  // Largest real part of the eigenvalues of the shape dynamics dZ/dt = F(Z) linearised at a
  // converged state, with U and kappa eliminated through the volume and gauge constraints
  // (an index-2 system: the tangent space of the constraints, projected dynamics). Uses the full
  // Jacobian (frozen part plus the measured shape sensitivity). False if it cannot be formed.
  bool GrowthRate(const Problem& pr, const Eigen::VectorXd& Z, double eps, const Evaluation& ev,
                  double* rate) {
    Eigen::MatrixXd J, E;
    if (!FrozenJacobian(pr, Z, eps, ev, &J)) return false;
    const Eigen::Matrix2Xd X = NodesOf(Z);
    const Eigen::VectorXd load_over_eps = ev.load / eps;
    if (checked.Near(X, load_over_eps, container_lo, container_hi)) {
      E = checked.E;
    } else {
      const double lo = container_lo, hi = container_hi;
      if (!GeometricTerm(pr, Z, eps, ev, J, &E)) return false;
      // Not kept when a perturbed shape lengthened the tube: E then mixes two tubes.
      if (container_lo == lo && container_hi == hi) checked = {E, X, load_over_eps, lo, hi};
    }
    geometric = E;
    geometric_iteration = iterations;
    const Eigen::MatrixXd Jt = J + E;
    const int d = shape_unknowns();
    const Eigen::MatrixXd Jxx = Jt.topLeftCorner(d, d), Jxa = Jt.topRightCorner(d, 2);
    const Eigen::MatrixXd C = Jt.bottomLeftCorner(2, d);
    const Eigen::MatrixXd P =
        Eigen::MatrixXd::Identity(d, d) - Jxa * (C * Jxa).partialPivLu().solve(C);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullV);
    const Eigen::MatrixXd Q = svd.matrixV().rightCols(d - 2);
    const Eigen::EigenSolver<Eigen::MatrixXd> es(Q.transpose() * P * Jxx * Q, false);
    if (es.info() != Eigen::Success) return false;
    *rate = es.eigenvalues().real().maxCoeff();
    return std::isfinite(*rate);
  }

  // A tension below zero somewhere: the equilibrium may be unstable (check_stability).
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

  // kFull: the solver's iteration, at most max_newton_iterations. kProbe: a cheap attempt that may
  // fail, at most direct_iterations, with no measured shape sensitivity (2N operator
  // evaluations), given up at the first rejected step or residual that does not fall (the
  // successful probes of docs/accuracy.md fall at every iteration).
  enum class NewtonMode { kFull, kProbe };

  // Pseudo-transient Newton (Kelley & Keyes 1998, SIAM J. Numer. Anal. 35, 508): steps solve
  // (J - M/dtau) delta = -F, with M the identity on the node coordinates (the residual there is
  // the node velocity dX/dt in the capsule frame) and zero on U, kappa and the constraints; dtau
  // grows by switched evolution relaxation, dtau_(k+1) = dtau_k |F_k| / |F_(k+1)|, so the
  // iteration follows the physical relaxation towards the steady shape while far from it and
  // becomes Newton near it. J is the frozen-operator Jacobian with Broyden corrections, and in
  // kFull mode, when the convergence is slow, the measured shape sensitivity.
  bool Newton(const Problem& pr, double eps, double tolerance, double dtau, Eigen::VectorXd* Z,
              Evaluation* ev, std::string* why, NewtonMode mode) {
    const int q = shape_unknowns(), m = q + 2;
    const int max_iterations =
        mode == NewtonMode::kProbe ? options.direct_iterations : options.max_newton_iterations;
    if (!Evaluate(pr, *Z, eps, ev)) {
      *why = ev->error;
      return false;
    }
    Eigen::MatrixXd correction = geometric.rows() == m ? geometric : Eigen::MatrixXd::Zero(m, m);
    Eigen::MatrixXd J;
    if (!FrozenJacobian(pr, *Z, eps, *ev, &J)) {
      *why = "degenerate shape in the Jacobian";
      return false;
    }
    auto velocity_norm = [q](const Evaluation& e) { return e.F.head(q).norm(); };
    std::vector<double> history;
    for (int it = 0; it < max_iterations; ++it) {
      if (Converged(*ev, tolerance)) {
        // The Broyden-corrected shape sensitivity is the best guess for the next solve nearby
        // (a continuation step, or a fit's next evaluation).
        geometric = correction;
        return true;
      }
      if (mode == NewtonMode::kProbe && it > 0 && ev->velocity_residual >= history.back()) {
        *why = "probe: the residual stopped falling";
        return false;
      }
      history.push_back(ev->velocity_residual);
      // Slow convergence: the frozen operator misses too much; measure what it misses.
      // Refreshed at most every kRefreshInterval iterations of the whole solve (it costs 2N
      // operator evaluations); Broyden updates track it in between.
      if (mode == NewtonMode::kFull && it >= 2 && ev->velocity_residual > 0.3 * history[it - 2] &&
          iterations - geometric_iteration >= kRefreshInterval) {
        if (!GeometricTerm(pr, *Z, eps, *ev, J, &geometric)) {
          *why = "degenerate shape in the Jacobian";
          return false;
        }
        correction = geometric;
        geometric_iteration = iterations;
      }
      if (it >= 12 && ev->velocity_residual > history[it - 12] / 3.0) {
        *why = "iteration stagnated";
        return false;
      }
      if (OutOfTime()) {
        *why = StopReason();
        return false;
      }
      ++iterations;
      Eigen::MatrixXd A = J + correction;
      A.topLeftCorner(q, q).diagonal().array() -= 1.0 / dtau;
      Eigen::VectorXd step = A.partialPivLu().solve(-ev->F);
      if (!step.allFinite()) {
        *why = "singular Newton system";
        return false;
      }
      // Largest node displacement is at most the sum of the coefficient changes.
      const double max_move = step.head(q).cwiseAbs().sum();
      const double limit = 0.1 * pr.p.size;
      if (max_move > limit) step *= limit / max_move;
      Evaluation trial;
      if (!Evaluate(pr, *Z + step, eps, &trial) ||
          velocity_norm(trial) > 4.0 * velocity_norm(*ev)) {
        if (mode == NewtonMode::kProbe) {
          *why = "probe: step rejected" + (trial.ok ? std::string() : ": " + trial.error);
          return false;
        }
        dtau *= 0.25;  // too bold: back off towards the physical relaxation
        if (dtau < 1e-8) {
          *why = trial.ok ? "pseudo-time step collapsed" : trial.error;
          return false;
        }
        continue;
      }
      dtau *= std::clamp(velocity_norm(*ev) / velocity_norm(trial), 0.25, 10.0);
      const Eigen::VectorXd y = trial.F - ev->F;
      *Z += step;
      *ev = std::move(trial);
      if (!FrozenJacobian(pr, *Z, eps, *ev, &J)) {
        *why = "degenerate shape in the Jacobian";
        return false;
      }
      // Broyden: make J + correction satisfy the secant condition on the step just taken.
      correction += ((y - (J + correction) * step) * step.transpose()) / step.squaredNorm();
    }
    if (Converged(*ev, tolerance)) return true;
    *why = "iteration limit reached";
    return false;
  }

  void Describe(const Problem& pr, const Eigen::VectorXd& Z, double eps, const Evaluation& ev,
                CapsuleSolution* out) const;

  CapsuleSolution Continue(const Problem& pr, Eigen::VectorXd Z, double eps_start);
  CapsuleSolution Sphere(const Problem& pr);
  CapsuleSolution Explicit(const Problem& pr, Eigen::VectorXd Z);
  // The capsule pre-inflated by route_alpha continued from the sphere to max(p.eps, eps_detour),
  // its pre-inflation taken back to p.alpha there, then continued to p.eps.
  CapsuleSolution ViaPreInflation(const CapsuleParameters& p, double eps_detour);
  // The Evans-Skalak capsule with A = route_es_A solved at p.eps, then A lowered to p's there in
  // steps of a quarter of the way, each halved (at most four times) when it fails.
  CapsuleSolution ViaStifferArea(const CapsuleParameters& p);

  // The start of a continuation from eps = 0 on uniform nodes: the inflated sphere, or for a
  // capsule nearly as wide as the tube (whose sphere would touch the wall) the squeezed spheroid
  // of its volume (CapsuleSolverOptions::max_start_radius). Forgets what earlier solves measured
  // and the tube they lengthened, so that a solve from the sphere is the same in a reused solver
  // as in a fresh one: where two equilibria lie close together (past a buckling onset,
  // forward/critical.h) the Newton path decides which one is found.
  Eigen::VectorXd ColdStart(double size) {
    SetMap(MaterialMap{});
    ForgetSensitivities();
    container.reset();
    rejected_score = 0.0;
    const double b = std::min(size, options.max_start_radius);
    return Pack(SpheroidNodes(size, b, sp), 2.0 * (1.0 - 0.5 * b * b), 0.0);
  }
};

namespace {

// Maximises f over [lo, hi] from a bracketing guess (GSL Brent on -f); the guess itself if the
// maximum is at an end.
double Maximise(const std::function<double(double)>& f, double lo, double guess, double hi) {
  if (!(lo < guess && guess < hi && f(guess) > f(lo) && f(guess) > f(hi))) return guess;
  SilenceGslErrors();
  gsl_function F;
  F.function = [](double x, void* p) { return -(*static_cast<const std::function<double(double)>*>(p))(x); };
  F.params = const_cast<std::function<double(double)>*>(&f);
  gsl_min_fminimizer* s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  if (gsl_min_fminimizer_set(s, &F, guess, lo, hi) != GSL_SUCCESS) {
    gsl_min_fminimizer_free(s);
    return guess;
  }
  for (int it = 0; it < 100; ++it) {
    gsl_min_fminimizer_iterate(s);
    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(s), gsl_min_fminimizer_x_upper(s), 1e-12, 0.0) == GSL_SUCCESS)
      break;
  }
  const double x = gsl_min_fminimizer_x_minimum(s);
  gsl_min_fminimizer_free(s);
  return x;
}

bool SameLaw(const MembraneLaw& a, const MembraneLaw& b) {
  if (a.index() != b.index()) return false;
  if (const auto* sk = std::get_if<SkalakLaw>(&a)) return sk->C == std::get<SkalakLaw>(b).C;
  if (const auto* mr = std::get_if<MooneyRivlinLaw>(&a)) return mr->psi == std::get<MooneyRivlinLaw>(b).psi;
  return std::get<EvansSkalakLaw>(a).A == std::get<EvansSkalakLaw>(b).A;
}

// Every number a steady solution reports is finite: a NaN that passed the residual check (in a
// descriptor's maximisation, say) must not become a result.
bool FiniteSolution(const CapsuleSolution& s) {
  const double v[] = {
      s.U,  s.dp,  s.dp_reciprocal, s.Lx,    s.Ly,          s.Lfr,          s.Lm,      s.Cf,
      s.Cr, s.T1f, s.T1r,           s.T1max, s.lambda1_max, s.volume_error, s.residual};
  return s.nodes.allFinite() &&
         std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); });
}

// Largest value of f(theta) on [0, pi]: dense samples, then Brent around the best one.
double MaxOver(const std::function<double(double)>& f, int n) {
  const int samples = 8 * n;
  int best = 0;
  double fbest = -1e300;
  for (int k = 0; k <= samples; ++k) {
    const double v = f(M_PI * k / samples);
    if (v > fbest) {
      fbest = v;
      best = k;
    }
  }
  const double h = M_PI / samples;
  const double t = Maximise(f, std::max(0.0, (best - 1) * h), best * h, std::min(M_PI, (best + 1) * h));
  return std::max(fbest, f(t));
}

}  // namespace

void CapsuleSolver::Impl::Describe(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                                   const Evaluation& ev, CapsuleSolution* out) const {
  const int n = this->n();
  const Eigen::Matrix2Xd X = NodesOf(Z);
  const MembraneBoundary m(X, sp);
  const MembraneState& s = ev.membrane;
  out->nodes = X;
  out->map = sp.map();
  out->membrane = s;
  out->U = Z[shape_unknowns()];
  out->eps = eps;
  out->Lx = MaxOver([&](double t) { return m.At(t).x.x(); }, n) +
            MaxOver([&](double t) { return -m.At(t).x.x(); }, n);
  out->Ly = 2.0 * MaxOver([&](double t) { return m.At(t).x.y(); }, n);
  out->Lfr = X(0, 0) - X(0, n);
  out->Cf = s.C1[0];
  out->Cr = s.C1[n];
  out->T1f = s.T1[0];
  out->T1r = s.T1[n];
  const Eigen::VectorXd cT1 = sp.Coefficients(s.T1, Parity::kEven);
  const Eigen::VectorXd cL1 = sp.Coefficients(s.lambda1, Parity::kEven);
  out->T1max = MaxOver([&](double t) { return MeridianSpectral::Evaluate(cT1, Parity::kEven, t, 0); }, n);
  out->lambda1_max = MaxOver([&](double t) { return MeridianSpectral::Evaluate(cL1, Parity::kEven, t, 0); }, n);
  // Lm: the closed meridian (both halves), 2 int |X'| dtheta; the reciprocal identity's
  // integral of u_P . f dS with the nodal values interpolated by the even cardinal functions.
  double half_length = 0.0, reciprocal = 0.0;
  std::vector<double> even(n + 1), odd(n + 1);
  Eigen::VectorXd power(n + 1);  // u_P . f at the nodes, f = -load/eps the fluid traction
  for (int j = 0; j <= n; ++j)
    power[j] = -PoiseuilleVelocity(X.col(j)).dot(ev.load.segment<2>(2 * j)) / eps;
  m.ForEachQuadraturePoint([&](double t, const CurvePoint& p, double w) {
    half_length += p.dx.norm() * w;
    m.Cardinal(t, even.data(), odd.data());
    double g = 0.0;
    for (int j = 0; j <= n; ++j) g += even[j] * power[j];
    reciprocal += 2.0 * M_PI * p.x.y() * g * p.dx.norm() * w;
  });
  out->Lm = 2.0 * half_length;
  out->dp_reciprocal = reciprocal / M_PI;
  out->dp = ContainerPressureDrop(container->container(), ev.response * (-ev.load / eps));
  out->volume_error = std::abs(ev.volume / pr.V0 - 1.0);
  out->residual = ev.velocity_residual;
}

CapsuleSolution CapsuleSolver::Impl::Sphere(const Problem& pr) {
  // eps = 0: an infinitely stiff membrane keeps the inflated sphere and moves as a rigid sphere.
  CapsuleSolution out;
  RigidSphereOptions ro;
  ro.size = std::min(pr.p.size, 0.999);
  ro.tube = options.tube;
  ro.quadrature = options.quadrature;
  ro.sphere_elements = std::max(8, n() / 4);
  const RigidSphereResult r = SolveRigidSphereInTube(ro);
  const Eigen::Matrix2Xd X = SphereNodes(pr.p.size, sp);
  MembraneState s;
  std::string error;
  if (r.status != SolveStatus::kSteady || pr.p.size >= 1.0 ||
      !ComputeMembraneState(X, pr.model, sp, &s, &error)) {
    out.message = pr.p.size >= 1.0 ? "eps = 0 with a/R = 1: the sphere touches the wall"
                  : r.status != SolveStatus::kSteady ? "rigid sphere: " + r.message
                                                      : error;
    return out;
  }
  // Descriptors from the computed membrane state and geometry (the tests compare them with the
  // sphere's closed forms).
  const int n = this->n();
  const MembraneBoundary m(X, sp);
  out.status = SolveStatus::kSteady;
  out.message = "eps = 0: the inflated sphere, moving as a rigid sphere";
  out.nodes = X;
  out.membrane = s;
  out.U = r.U;
  out.dp = r.dp;
  out.dp_reciprocal = r.dp_reciprocal;
  out.Lx = out.Lfr = X(0, 0) - X(0, n);
  out.Ly = 2.0 * X.row(1).maxCoeff();
  out.Lm = 2.0 * pr.p.size * M_PI;  // the circle's perimeter; the series reproduce it exactly
  out.Cf = s.C1[0];
  out.Cr = s.C1[n];
  out.T1f = s.T1[0];
  out.T1r = s.T1[n];
  out.T1max = s.T1.maxCoeff();
  out.lambda1_max = s.lambda1.maxCoeff();
  out.volume_error = std::abs(m.Volume() / pr.V0 - 1.0);
  return out;
}

CapsuleSolution CapsuleSolver::Impl::Continue(const Problem& pr, Eigen::VectorXd Z,
                                              double eps_start) {
  CapsuleSolution out;
  const double target = pr.p.eps;
  // Intermediate continuation points need not be converged as tightly as the target.
  const double loose = std::max(options.velocity_tolerance, 1e-5);
  double eps_c = eps_start;
  double step = std::copysign(std::min(options.initial_eps_step, std::abs(target - eps_c)),
                              target - eps_c);
  Eigen::VectorXd Z_prev;
  double eps_prev = -1.0;
  std::vector<std::pair<double, double>> branch;  // (eps, Lx) of the converged points
  int remaps = 0;
  Evaluation ev;
  std::string why = "no continuation step taken";
  bool have_solution = false;
  int steps = 0;
  const auto accept = [&](Eigen::VectorXd& Zt, double eps_t, Evaluation& trial) {
    Z_prev = Z;
    eps_prev = eps_c;
    Z = std::move(Zt);
    eps_c = eps_t;
    branch.emplace_back(eps_c, trial.x_max - trial.x_min);
    ev = std::move(trial);
    have_solution = true;
  };
  if (eps_start == 0.0 && options.direct_iterations > 0 &&
      std::abs(target) > options.initial_eps_step) {
    // Straight to the target: the pseudo-transient iteration from the sphere follows the
    // capsule's relaxation in the flow, as the explicit method does, but with Newton's steps.
    // It is a probe (NewtonMode::kProbe), so that a failure costs a few evaluations. Its shape
    // is kept only when it is resolved, under tension everywhere (no stability question) and
    // asks for no node clustering, as the continuation's shape on the same uniform nodes would
    // (the same shape to the velocity tolerance in the measured cases, docs/accuracy.md).
    // Otherwise the continuation starts afresh, with the state it would have had, on the path
    // it takes without the probe: where a stalled continuation ends, and so its
    // no_steady_state verdict, depends on that path and its node maps (docs/model.md).
    // What a probe may change: the Broyden-corrected sensitivity it leaves on success, and the
    // tube around the capsule when it lengthens by more than the tube's margin (EnsureContainer).
    const Eigen::MatrixXd geometric_before = geometric;
    const std::shared_ptr<ContainerSolver> container_before = container;
    const double lo_before = container_lo, hi_before = container_hi;
    Eigen::VectorXd Zd = Z;
    Evaluation trial;
    MaterialMap denser;
    std::string unresolved;
    if (Newton(pr, target, options.velocity_tolerance, 0.5, &Zd, &trial, &why,
               NewtonMode::kProbe) &&
        Resolved(Zd, trial, &unresolved) && !Compressed(trial.membrane) &&
        !DenserMap(trial, TailScore(Zd, trial), &denser)) {
      steps = 1;
      accept(Zd, target, trial);
    } else {
      geometric = geometric_before;
      container = container_before;
      container_lo = lo_before;
      container_hi = hi_before;
    }
  }
  while (!(have_solution && eps_c == target) && steps < options.max_continuation_steps) {
    ++steps;
    const double eps_t = (step == 0.0 || std::abs(target - eps_c) <= std::abs(step)) ? target
                                                                                     : eps_c + step;
    Eigen::VectorXd Zt = Z;
    if (eps_prev >= 0.0 && eps_c != eps_prev)
      Zt += (Z - Z_prev) * ((eps_t - eps_c) / (eps_c - eps_prev));
    Evaluation trial;
    const int before = iterations;
    // From the sphere, a small pseudo-time step (the relaxation time of the capsule is O(1));
    // from a converged neighbour, almost pure Newton.
    const double dtau0 = have_solution || eps_start > 0.0 ? 100.0 : 0.5;
    bool converged = Newton(pr, eps_t, eps_t == target ? options.velocity_tolerance : loose,
                            dtau0, &Zt, &trial, &why, NewtonMode::kFull);
    // The node clustering (AdaptNodes) needs the spectral tails to grow through its window step
    // by step. A step past the resolution limit that more than doubles them is too long: Newton
    // landed on a shape the nodes cannot follow (MR Psi = 1, a/R 0.8, N = 32, from eps 0.023 to
    // 0.040: from 0.05 to 20 times the thresholds, where no remap re-converged; in
    // Capsule.StableAtTheExtremes), so it is retried shorter. Not on the first step of a warm
    // start, whose start shape has no evaluation to score.
    if (converged && have_solution) {
      const double score = TailScore(Zt, trial);
      if (score > 1.0 && score > 2.0 * TailScore(Z, ev)) {
        converged = false;
        why = "the step's shape is beyond the resolution";
      }
    }
    if (converged) {
      accept(Zt, eps_t, trial);
      AdaptNodes(pr, eps_c, eps_c == target ? options.velocity_tolerance : loose, &Z, &ev,
                 &Z_prev, &remaps);
      if (eps_c == target) break;
      // Aim at about five Newton iterations per step.
      const int used = iterations - before;
      step *= used <= 3 ? 2.0 : used <= 6 ? 1.3 : 0.7;
      step = std::copysign(std::min(std::abs(step), options.max_eps_step), step);
    } else {
      step *= 0.5;
      if (std::abs(step) < options.min_eps_step || OutOfTime()) break;
    }
  }
  out.continuation_steps = steps;
  if (have_solution && eps_c == target) {
    std::string why_not;
    if (!Resolved(Z, ev, &why_not)) {
      out.status = SolveStatus::kNotConverged;
      out.message = "converged but " + why_not;
      out.eps = eps_prev >= 0.0 ? eps_prev : 0.0;  // the target itself is not a usable result
      return out;
    }
    const bool compressed = Compressed(ev.membrane);
    double rate = std::numeric_limits<double>::quiet_NaN();
    if (options.check_stability && compressed) {
      if (!GrowthRate(pr, Z, eps_c, ev, &rate)) {
        out.status = SolveStatus::kNotConverged;
        out.message = "converged, but the stability of the compressed shape could not be checked";
        out.eps = eps_prev >= 0.0 ? eps_prev : 0.0;
        return out;
      }
      if (rate > 0.0) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "converged to an unstable equilibrium (compressive tension, growth rate "
                      "%.3g V/R): the physical shape buckles away from it", rate);
        out.status = SolveStatus::kNotConverged;
        out.message = buf;
        out.max_growth_rate = rate;
        out.eps = eps_prev >= 0.0 ? eps_prev : 0.0;
        return out;
      }
    }
    out.status = SolveStatus::kSteady;
    out.message = "converged";
    Describe(pr, Z, eps_c, ev, &out);
    out.max_growth_rate = rate;
    return out;
  }
  // Classify the failure: a branch that folds, lengthens ever faster or stretches beyond the
  // bounds has no steady state beyond; anything else did not converge.
  if (steps >= options.max_continuation_steps) why = "continuation step limit reached";
  if (OutOfTime()) why = StopReason();
  const BranchFold fold = FindFold(branch);
  // A branch steeper than this (0.2 R of length per 0.01 of eps) lengthens ever faster even where
  // it does not look like a fold yet (on the neo-Hookean capsule at N = 64, docs/model.md).
  constexpr double kRunawaySlope = 20.0;
  const bool folds = fold.found && fold.eps < target;
  const double slope = fold.slope;
  const bool runaway = why.find("max_lambda1") != std::string::npos ||
                       why.find("max_length") != std::string::npos || folds ||
                       slope > kRunawaySlope;
  char buf[400];
  if (folds)
    std::snprintf(buf, sizeof buf,
                  "no steady shape beyond the last steady eps: last steady eps = %.5g, where the "
                  "branch folds (dLx/deps = %.3g, growing like (eps* - eps)^(-1/2) with eps* = "
                  "%.5g): %s", eps_c, slope, fold.eps, why.c_str());
  else
    std::snprintf(buf, sizeof buf, "%s: last steady eps = %.5g (dLx/deps = %.3g there): %s",
                  runaway ? "no steady shape beyond the last steady eps" : "continuation stopped",
                  eps_c, slope, why.c_str());
  out.status = runaway ? SolveStatus::kNoSteadyState : SolveStatus::kNotConverged;
  out.message = buf;
  // Where a branch beyond the resolution stalls or folds depends on its node maps (docs/model.md).
  const double score = have_solution ? TailScore(Z, ev) : 0.0;
  if (score > 1.0) {
    std::snprintf(buf, sizeof buf,
                  "; the last steady shape is under-resolved (spectral tails %.3g times the "
                  "thresholds): a finer preset may go further", score);
    out.message += buf;
  }
  out.eps = eps_c;
  return out;
}

CapsuleSolution CapsuleSolver::Impl::ViaPreInflation(const CapsuleParameters& p,
                                                     double eps_detour) {
  CapsuleParameters q = p;
  q.alpha = options.route_alpha;
  q.eps = std::max(p.eps, eps_detour);
  CapsuleSolution s = Continue(MakeProblem(q), ColdStart(p.size), 0.0);
  // The pre-inflation removed in equal steps at the detour's eps, each from the previous shape.
  constexpr int kAlphaSteps = 5;
  for (int k = 1; k <= kAlphaSteps && s.status == SolveStatus::kSteady; ++k) {
    q.alpha = options.route_alpha + (p.alpha - options.route_alpha) * k / kAlphaSteps;
    s = Continue(MakeProblem(q), Pack(s.nodes, s.U, 0.0), q.eps);
  }
  if (s.status != SolveStatus::kSteady || q.eps == p.eps) return s;
  return Continue(MakeProblem(p), Pack(s.nodes, s.U, 0.0), q.eps);
}

CapsuleSolution CapsuleSolver::Impl::ViaStifferArea(const CapsuleParameters& p) {
  const double target = std::get<EvansSkalakLaw>(p.law).A;
  double A = options.route_es_A, step = 0.25 * (target - A);
  CapsuleParameters q = p;
  q.law = EvansSkalakLaw{A};
  CapsuleSolution s = Continue(MakeProblem(q), ColdStart(p.size), 0.0);
  for (int halvings = 0; s.status == SolveStatus::kSteady && A != target;) {
    const double next = std::abs(target - A) <= std::abs(step) ? target : A + step;
    q.law = EvansSkalakLaw{next};
    SetMap(s.map);  // a failed step may have moved the nodes
    CapsuleSolution t = Continue(MakeProblem(q), Pack(s.nodes, s.U, 0.0), p.eps);
    if (t.status == SolveStatus::kSteady) {
      s = std::move(t);
      A = next;
    } else if (++halvings > 4) {
      return t;
    } else {
      step *= 0.5;
    }
  }
  return s;
}

CapsuleSolution CapsuleSolver::Impl::Explicit(const Problem& pr, Eigen::VectorXd Z) {
  CapsuleSolution out;
  const int n = this->n(), q = shape_unknowns();
  const double eps = pr.p.eps;
  // Node velocity in the frame of the poles' mean axial velocity, stacked; false on failure.
  auto rate = [&](const Eigen::VectorXd& Zs, Evaluation* ev, Eigen::VectorXd* v, double* U) {
    if (!Evaluate(pr, Zs, eps, ev)) return false;
    *U = 0.5 * (ev->velocity[0] + ev->velocity[2 * n]);
    *v = ev->velocity;
    for (int j = 0; j <= n; ++j) (*v)[2 * j] -= *U;
    return true;
  };
  double h_min = 1e300;
  {
    const Eigen::Matrix2Xd X = NodesOf(Z);
    for (int j = 0; j < n; ++j) h_min = std::min(h_min, (X.col(j + 1) - X.col(j)).norm());
  }
  const double dt = options.explicit_step_factor * eps * h_min;
  const int window = std::max(1, static_cast<int>(std::ceil(options.explicit_window / dt)));
  Evaluation ev, ev2;
  Eigen::VectorXd v1, v2;
  double U = 0.0, U2 = 0.0, t1_prev = 0.0, dp_prev = 0.0;
  auto pressure_drop = [&](const Evaluation& e) {
    return ContainerPressureDrop(container->container(), e.response * (-e.load / eps));
  };
  for (int step = 0; step < options.max_time_steps; ++step) {
    if (OutOfTime()) {
      out.message = std::string(StopReason()) + " before the steady criteria held";
      return out;
    }
    if (!rate(Z, &ev, &v1, &U)) {
      out.message = "explicit step failed: " + ev.error;
      return out;
    }
    if (step % window == 0) {
      const double t1 = ev.membrane.T1.maxCoeff(), dp = pressure_drop(ev);
      const double time = window * dt;
      if (step > 0 && std::abs(t1 - t1_prev) / time < 1e-2 &&
          std::abs(dp - dp_prev) / time < 1e-2 / eps) {
        iterations = step;
        Z[q] = U;
        std::string why_not;
        if (!Resolved(Z, ev, &why_not)) {
          out.message = "steady criteria met but " + why_not;
          return out;
        }
        out.status = SolveStatus::kSteady;
        out.message = "paper's steady criteria met";
        Describe(pr, Z, eps, ev, &out);
        return out;
      }
      t1_prev = t1;
      dp_prev = dp;
    }
    // Heun: predictor with the rate at X, corrector with the average of both rates; then the
    // shape is projected on the resolved modes (the same 2/3 rule as the Newton unknowns).
    const Eigen::Matrix2Xd X = NodesOf(Z);
    const Eigen::Map<const Eigen::Matrix2Xd> V1(v1.data(), 2, n + 1);
    const Eigen::VectorXd Zp = Pack(X + dt * V1, U, 0.0);
    if (!rate(Zp, &ev2, &v2, &U2)) {
      out.message = "explicit step failed: " + ev2.error;
      return out;
    }
    const Eigen::Map<const Eigen::Matrix2Xd> V2(v2.data(), 2, n + 1);
    Z = Pack(X + 0.5 * dt * (V1 + V2), 0.5 * (U + U2), 0.0);
    iterations = step + 1;
  }
  out.message = "time-step limit reached before the steady criteria held";
  return out;
}

CapsuleSolver::CapsuleSolver(const CapsuleSolverOptions& options)
    : options_(options), impl_(std::make_unique<Impl>(options)) {}
CapsuleSolver::~CapsuleSolver() = default;

Eigen::Matrix2Xd CapsuleSolver::ProfileCurve(const CapsuleSolution& s, int points) {
  const int n = static_cast<int>(s.nodes.cols()) - 1;
  const MembraneBoundary m(s.nodes, MeridianSpectral(n, s.map));
  Eigen::Matrix2Xd curve(2, points);
  for (int k = 0; k < points; ++k) curve.col(k) = m.At(M_PI * k / (points - 1)).x;
  curve(1, 0) = curve(1, points - 1) = 0.0;
  return curve;
}

CapsuleSolution CapsuleSolver::Solve(const CapsuleParameters& p) {
  return Solve(p, CapsuleSolution{});
}

CapsuleSolution CapsuleSolver::Solve(const CapsuleParameters& p, const CapsuleSolution& start) {
  const Clock::time_point t0 = Clock::now();
  impl_->start = t0;
  impl_->operator_evaluations = 0;
  impl_->iterations = 0;
  impl_->geometric_iteration = -1000;
  CapsuleSolution out;
  std::string error;
  if (!p.IsValid(&error) || !options_.IsValid(&error)) {
    out.message = error;
    out.parameters = p;
    return out;
  }
  const Problem pr = MakeProblem(p);
  const int n = impl_->n();
  if (p.eps == 0.0) {
    impl_->SetMap(MaterialMap{});
    out = impl_->Sphere(pr);
  } else {
    const bool warm = options_.method == SteadyMethod::kNewton &&
                      start.status == SolveStatus::kSteady && start.nodes.cols() == n + 1 &&
                      start.parameters.law.index() == p.law.index() && start.eps > 0.0;
    const bool same = warm && start.parameters.size == p.size &&
                      start.parameters.alpha == p.alpha &&
                      start.parameters.bending == p.bending && SameLaw(start.parameters.law, p.law);
    if (warm) {
      impl_->SetMap(start.map);
      out = impl_->Continue(pr, impl_->Pack(start.nodes, start.U, 0.0), start.eps);
    }
    // A start with other parameters is only an initial shape: when it leads nowhere, the
    // continuation from the sphere decides.
    if (!warm || (!same && options_.cold_fallback && out.status != SolveStatus::kSteady)) {
      const bool newton = options_.method == SteadyMethod::kNewton;
      const bool squeezed =
          newton && p.size > options_.max_start_radius && p.alpha < options_.route_alpha;
      auto from_sphere = [&] {
        if (squeezed) return impl_->ViaPreInflation(p, 0.0);
        const Eigen::VectorXd Z = impl_->ColdStart(p.size);
        return newton ? impl_->Continue(pr, Z, 0.0) : impl_->Explicit(pr, Z);
      };
      auto via_parachute = [&] { return impl_->ViaPreInflation(p, options_.route_eps); };
      // (For a squeezed start from route_eps on, the two routes are the same solve.)
      const bool route = newton && options_.parachute_route && p.alpha < options_.route_alpha &&
                         !(squeezed && p.eps >= options_.route_eps);
      // In flow strong enough for a parachute the second route is tried first: the continuation
      // from the sphere then mostly stalls on the compressed branch, after a long search.
      const bool parachute_first = route && p.eps >= options_.route_first_eps;
      out = parachute_first ? via_parachute() : from_sphere();
      if (route && out.status == SolveStatus::kNotConverged) {
        CapsuleSolution other = parachute_first ? from_sphere() : via_parachute();
        if (other.status == SolveStatus::kSteady) {
          out = std::move(other);
        } else {
          const char* names[] = {"from the sphere: ", "via the pre-inflated parachute: "};
          out.message = names[parachute_first] + out.message + "; " + names[!parachute_first] +
                        other.message;
        }
      }
      const auto* es = std::get_if<EvansSkalakLaw>(&p.law);
      if (newton && es && es->A < options_.route_es_A && out.status == SolveStatus::kNotConverged) {
        CapsuleSolution other = impl_->ViaStifferArea(p);
        if (other.status == SolveStatus::kSteady)
          out = std::move(other);
        else
          out.message += "; via a stiffer area modulus: " + other.message;
      }
    }
  }
  out.parameters = p;
  if (out.status == SolveStatus::kSteady && !FiniteSolution(out)) {
    out.status = SolveStatus::kNotConverged;
    out.message = "converged, but a descriptor or node is not finite";
  }
  out.iterations = impl_->iterations;
  out.operator_evaluations = impl_->operator_evaluations;
  out.wall_seconds = Seconds(t0);
  return out;
}

}  // namespace capfit
