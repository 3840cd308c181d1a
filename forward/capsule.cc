#include <algorithm>
#include <cstdio>
#include <string>
#include <tuple>
#include <utility>

#include "forward/capsule_impl.h"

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

namespace {
// Writes `what` to *error (when given) and returns false.
bool Invalid(std::string* error, const char* what) {
  if (error) *error = what;
  return false;
}
}  // namespace

bool CapsuleResolutionOptions::IsValid(std::string* error) const {
  if (membrane_intervals < 8 || membrane_intervals > 512)
    return Invalid(error, "resolution.membrane_intervals must be in [8, 512]");
  if (max_membrane_intervals != 0 &&
      (max_membrane_intervals < membrane_intervals || max_membrane_intervals > 512))
    return Invalid(error,
                   "resolution.max_membrane_intervals must be 0 or in "
                   "[membrane_intervals, 512]");
  if (!(adapt_tail_fraction > 0.0 && adapt_tail_fraction <= 1.0))
    return Invalid(error, "resolution.adapt_tail_fraction must be in (0, 1]");
  if (max_remaps < 0) return Invalid(error, "resolution.max_remaps must be >= 0");
  if (!(min_wall_h >= 0.0 && max_wall_to_film > 0.0))
    return Invalid(error, "resolution: need min_wall_h >= 0 and max_wall_to_film > 0");
  return true;
}

bool CapsuleAcceptanceOptions::IsValid(std::string* error) const {
  if (!(max_geometry_tail > 0.0 && max_tension_tail > 0.0))
    return Invalid(error, "acceptance.max_geometry_tail and max_tension_tail must be > 0");
  if (!(max_lambda1 > 1.0 && max_length > 0.0))
    return Invalid(error, "acceptance.max_lambda1 must be > 1 and max_length > 0");
  return true;
}

bool CapsuleNewtonOptions::IsValid(std::string* error) const {
  if (!(velocity_tolerance > 0.0)) return Invalid(error, "newton.velocity_tolerance must be > 0");
  if (max_iterations < 1) return Invalid(error, "newton.max_iterations must be >= 1");
  if (direct_iterations < 0) return Invalid(error, "newton.direct_iterations must be >= 0");
  if (krylov_from_intervals < 0) return Invalid(error, "newton.krylov_from_intervals must be >= 0");
  if (krylov_iterations < 1) return Invalid(error, "newton.krylov_iterations must be >= 1");
  if (!(krylov_tolerance > 0.0 && krylov_tolerance < 1.0))
    return Invalid(error, "newton.krylov_tolerance must be in (0, 1)");
  return true;
}

bool CapsuleContinuationOptions::IsValid(std::string* error) const {
  if (!(min_eps_step > 0.0 && min_eps_step <= initial_eps_step && initial_eps_step <= max_eps_step))
    return Invalid(error,
                   "continuation: need 0 < min_eps_step <= initial_eps_step <= max_eps_step");
  if (max_steps < 1) return Invalid(error, "continuation.max_steps must be >= 1");
  if (!(max_start_radius > 0.0 && max_start_radius <= 1.0))
    return Invalid(error, "continuation.max_start_radius must be in (0, 1]");
  return true;
}

bool CapsuleRouteOptions::IsValid(std::string* error) const {
  if (!(alpha > 0.0 && parachute_eps > 0.0 && first_eps > 0.0))
    return Invalid(error, "routes.alpha, parachute_eps and first_eps must be > 0");
  if (!(es_A > 0.0 && es_eps > 0.0)) return Invalid(error, "routes.es_A and es_eps must be > 0");
  if (!(bending >= 0.0)) return Invalid(error, "routes.bending must be >= 0");
  return true;
}

bool CapsuleExplicitOptions::IsValid(std::string* error) const {
  if (!(step_factor > 0.0 && window > 0.0 && max_time_steps >= 1))
    return Invalid(error, "time_integration: step_factor, window and max_time_steps must be > 0");
  return true;
}

bool CapsuleSolverOptions::IsValid(std::string* error) const {
  if (!(max_wall_seconds > 0.0)) return Invalid(error, "max_wall_seconds must be > 0");
  if (!(max_work >= 0.0)) return Invalid(error, "max_work must be >= 0 (0: none)");
  return resolution.IsValid(error) && acceptance.IsValid(error) && newton.IsValid(error) &&
         continuation.IsValid(error) && routes.IsValid(error) && time_integration.IsValid(error) &&
         tube.IsValid(error) && quadrature.IsValid(error);
}

namespace {

bool SameLaw(const MembraneLaw& a, const MembraneLaw& b) {
  if (a.index() != b.index()) return false;
  if (const auto* sk = std::get_if<SkalakLaw>(&a)) return sk->C == std::get<SkalakLaw>(b).C;
  if (const auto* mr = std::get_if<MooneyRivlinLaw>(&a))
    return mr->psi == std::get<MooneyRivlinLaw>(b).psi;
  return std::get<EvansSkalakLaw>(a).A == std::get<EvansSkalakLaw>(b).A;
}

// The next resolution: 1.5 N rounded up to a multiple of 8, at most `max`; 0 when there is none.
int FinerIntervals(int n, int max) {
  const int next = std::min(((3 * n / 2 + 7) / 8) * 8, max);
  return next > n ? next : 0;
}

// The same capsule but perhaps for eps.
bool SameCapsule(const CapsuleParameters& a, const CapsuleParameters& b) {
  return a.size == b.size && a.alpha == b.alpha && a.bending == b.bending && SameLaw(a.law, b.law);
}

}  // namespace

bool CapsuleSolver::Impl::Handover::BetterThan(const Handover& other,
                                               const CapsuleParameters& target) const {
  if (!valid) return false;
  if (!other.valid) return true;
  // 0: the target itself; 1: a route's intermediate capsule at the target's eps (a step of the
  // path in alpha or the law parameter); 2: another eps.
  const auto rank = [&target](const Handover& h) {
    return h.eps != target.eps ? 2 : SameCapsule(h.p, target) ? 0 : 1;
  };
  if (rank(*this) != rank(other)) return rank(*this) < rank(other);
  return score < other.score;
}

CapsuleSolver::CapsuleSolver(const CapsuleSolverOptions& options)
    : options_(options), impl_(std::make_unique<Impl>(options)) {}
CapsuleSolver::~CapsuleSolver() = default;

CapsuleSolver::Impl* CapsuleSolver::ImplFor(int intervals, double wall_h) {
  const double base_h = options_.tube.wall_h;
  if (wall_h == 0.0) wall_h = base_h;
  if (intervals == options_.resolution.membrane_intervals && wall_h == base_h) return impl_.get();
  if (intervals < options_.resolution.membrane_intervals ||
      intervals > std::max(options_.resolution.max_membrane_intervals,
                           options_.resolution.membrane_intervals) ||
      wall_h > base_h ||
      (wall_h < base_h &&
       !(options_.resolution.min_wall_h > 0.0 && wall_h >= options_.resolution.min_wall_h)))
    return nullptr;
  for (const std::unique_ptr<Impl>& f : finer_)
    if (f->n() == intervals && f->options.tube.wall_h == wall_h) return f.get();
  CapsuleSolverOptions o = options_;
  o.resolution.membrane_intervals = intervals;
  o.tube.wall_h = wall_h;
  finer_.push_back(std::make_unique<Impl>(o));
  return finer_.back().get();
}

CapsuleSolution CapsuleSolver::Solve(const CapsuleParameters& p) {
  return Solve(p, CapsuleSolution{});
}

CapsuleSolution CapsuleSolver::Solve(const CapsuleParameters& p, const CapsuleSolution& start) {
  const Clock::time_point t0 = Clock::now();
  CapsuleSolution out;
  std::string error;
  if (!p.IsValid(&error) || !options_.IsValid(&error)) {
    out.failure = SolveFailure::kInvalidInput;
    out.message = error;
    out.parameters = p;
    return out;
  }
  // Every solver this solve uses, each started once: the wall clock and its meter are the solve's.
  std::vector<Impl*> used;
  CostMeter meter;
  double work = 0.0;  // of every solver used, against max_work
  // What a solver carries from one continuation to the next (its warm state, its hand-over),
  // emptied at its first use in this solve and for the fallback from a failed warm start.
  const auto empty = [](Impl* s) {
    s->Adopt(nullptr);
    s->handover = {};
  };
  const auto begin = [&](Impl* s) {
    if (std::find(used.begin(), used.end(), s) != used.end()) return s;
    s->start = t0;
    s->meter = &meter;
    s->work = &work;
    s->operator_evaluations = 0;
    s->iterations = 0;
    empty(s);
    used.push_back(s);
    return s;
  };
  // Resolution that adapts: a shape the nodes of `coarse` do not resolve (its handover) is handed
  // to a solver with more intervals, which continues from it (re-sampled on its nodes, same node
  // map), and from there to p when it was a route's intermediate capsule; the result, and the
  // solver that produced it.
  const auto refine = [&](Impl* coarse, CapsuleSolution result) {
    Impl* current = coarse;
    for (int next;
         result.status != SolveStatus::kSteady && result.failure != SolveFailure::kFold &&
         !IsStop(result.failure) && current->handover.valid &&
         (next = FinerIntervals(current->n(), options_.resolution.max_membrane_intervals)) > 0;) {
      const Impl::Handover h = current->handover;
      // (N strictly grows, so this ends; a solver already used in this solve, the warm start's,
      // keeps its counters.)
      Impl* const fine = begin(ImplFor(next));
      // From a handed-over shape, re-sampled on the finer nodes (same node map), on to p; and, for
      // a route's intermediate capsule, the rest of the way at the finer resolution.
      const auto from = [&](const Impl::Handover& at) {
        fine->handover = {};
        CapsuleSolution shape;
        shape.nodes = at.nodes;
        shape.map = at.map;
        fine->SetMap(at.map);
        CapsuleSolution s = fine->Continue(
            MakeProblem(at.p), fine->Pack(ProfileCurve(shape, next + 1), at.U, 0.0), at.eps);
        if (!SameCapsule(at.p, p) || at.p.eps != p.eps) s = Intermediate(fine->Path(at.p, s, p));
        return s;
      };
      CapsuleSolution s = from(h);
      // A shape handed over, re-sampled on the new nodes, may not converge there at all (no
      // shape of their own to hand on): a converged shape of p beyond the old nodes, or one of
      // a stalled continuation that lies beyond the finer nodes' own fold. Then the finer solver
      // starts again from the last shape the old nodes resolved at least 0.5% short of it, on the
      // same continuation, a route's too (MR Psi 0, alpha 4%, a/R 0.9, eps 0.2, standard preset:
      // steady at N = 96 so, as it is warm started from a neighbour; docs/accuracy.md, "Verdicts
      // by path"; NH, alpha 3%, a/R 0.83, eps 0.24: N = 72 and 112 start so, and the fold at eps
      // 0.149727 is located at N = 112 and 160, where N = 48 stalled at 0.15185; Sk C = 1, alpha
      // 2%, a/R 1.0, eps 0.6: N = 72, handed N = 48's shape of the squeezed start's capsule
      // (pre-inflated by 2.5%) at eps 0.6, stagnated; started so, it goes on to N = 112, steady).
      if (s.status != SolveStatus::kSteady && !fine->handover.valid && h.last_resolved &&
          !IsStop(s.failure) && s.failure != SolveFailure::kFold) {
        const std::string first = s.message;
        s = from(*h.last_resolved);
        if (s.status != SolveStatus::kSteady)
          s.message += "; from the last resolved shape (eps " +
                       std::to_string(h.last_resolved->eps) + "), after: " + first;
      }
      if (s.status != SolveStatus::kSteady)
        s.message += "; refined from N = " + std::to_string(current->n()) + " to " +
                     std::to_string(next) + ", where: " + result.message;
      if (!s.last_shape.valid()) s.last_shape = result.last_shape;  // the finer N converged none
      result = std::move(s);
      current = fine;
    }
    return std::make_pair(std::move(result), current);
  };
  const Problem pr = MakeProblem(p);
  const bool newton = options_.method == SteadyMethod::kNewton;
  // A capsule nearly as wide as the tube with little pre-inflation, whose sphere would touch the
  // wall, starts from a squeezed spheroid through pre-inflation.
  const bool squeezed =
      newton && p.size > options_.continuation.max_start_radius && p.alpha < options_.routes.alpha;
  // The continuation from the inflated sphere, on solver s.
  const auto from_sphere_on = [&](Impl* s) {
    if (squeezed) return s->ViaPreInflation(p, 0.0);
    const Eigen::VectorXd Z = s->ColdStart(p.size);
    return newton ? s->Continue(pr, Z, 0.0) : s->Explicit(pr, Z);
  };
  // The film at the wall: a steady shape whose film (1 - Ly/2) is thinner than the wall elements
  // resolve (resolution.max_wall_to_film) is solved again from itself, at the same N, on walls
  // of half the element length, down to resolution.min_wall_h, until one resolves it;
  // under-resolved where none does. Sk C = 5, alpha 15%, a/R 1.0, eps 0.002 (film 0.009 R): wall
  // h 0.1 puts Lx 1.3e-3 R and dp 4% off; h 0.025, three film thicknesses, 8e-5 R and 0.24%
  // (docs/accuracy.md, "The film at the wall").
  const auto refine_wall = [&](Impl* current, CapsuleSolution result) {
    const double floor = options_.resolution.min_wall_h,
                 ratio = options_.resolution.max_wall_to_film;
    while (result.status == SolveStatus::kSteady && floor > 0.0) {
      const double film = 1.0 - 0.5 * result.Ly, h = current->options.tube.wall_h;
      if (h <= ratio * film) break;
      char what[200];
      if (h <= floor) {
        std::snprintf(what, sizeof what,
                      "converged, but the film at the wall (%.3g R) is thinner than wall elements "
                      "of %.3g R resolve (at most %g film thicknesses): use a finer preset",
                      film, h, ratio);
        result.status = SolveStatus::kNotConverged;
        result.failure = SolveFailure::kUnderResolved;
        result.message = what;
        break;
      }
      // From the shape, else (the film on the coarser wall may be far from the resolved one: Sk
      // C = 5, alpha 8%, a/R 1.0, eps 0.002 at N = 48 runs on 0.0088 R on wall elements of 0.1 R
      // and on 0.0132 R on 0.05 and 0.025 R, where Newton from it stagnates) from the sphere.
      const double next = std::max(0.5 * h, floor);
      Impl* const fine = begin(ImplFor(current->n(), next));
      fine->handover = {};
      fine->SetMap(result.map);
      CapsuleSolution s = fine->Continue(pr, fine->Pack(result.nodes, result.U, 0.0), p.eps);
      if (s.status != SolveStatus::kSteady && !IsStop(s.failure)) {
        const std::string first = s.message;
        s = from_sphere_on(fine);
        if (s.status != SolveStatus::kSteady) s.message += "; from the shape itself: " + first;
      }
      if (s.status != SolveStatus::kSteady) {
        std::snprintf(what, sizeof what,
                      "; solved again for its film at the wall (%.3g R) on wall elements of %.3g "
                      "R, from a steady shape on %.3g R",
                      film, next, h);
        s.message += what;
        if (!s.last_shape.valid()) s.last_shape = result.last_shape;
      }
      result = std::move(s);
      current = fine;
    }
    return std::make_pair(std::move(result), current);
  };
  Impl* const base = begin(impl_.get());
  Impl* solver = base;
  bool from_sphere_solved = false;  // the routes were tried (not a warm start alone)
  if (p.eps == 0.0) {
    base->SetMap(MaterialMap{});
    out = base->Sphere(pr);
  } else {
    // At the start's N, on the start's wall (refined for its film) where the options allow it,
    // else on theirs.
    Impl* warm_solver = nullptr;
    if (newton && start.status == SolveStatus::kSteady && start.nodes.cols() > 1 &&
        start.parameters.law.index() == p.law.index() && start.eps > 0.0) {
      const int n = static_cast<int>(start.nodes.cols()) - 1;
      warm_solver = ImplFor(n, start.wall_h);
      if (!warm_solver) warm_solver = ImplFor(n);
    }
    const bool warm = warm_solver != nullptr;
    const bool same = warm && SameCapsule(start.parameters, p);
    if (warm) {
      solver = begin(warm_solver);
      solver->SetMap(start.map);
      solver->Adopt(start.warm.get());
      out = solver->Continue(pr, solver->Pack(start.nodes, start.U, 0.0), start.eps);
    }
    // A start is only an initial shape: when it leads nowhere, the continuation from the sphere
    // decides, so that a verdict does not depend on the path. A fold located on the start's own
    // branch (same parameters, eps continued from the start's) is one.
    const bool fallback = warm && options_.routes.cold_fallback &&
                          out.status != SolveStatus::kSteady && !IsStop(out.failure) &&
                          !(same && out.failure == SolveFailure::kFold);
    // Without the fallback, a fold on the branch through another capsule's shape is unconfirmed.
    if (warm && !same && !options_.routes.cold_fallback && out.failure == SolveFailure::kFold) {
      out.status = SolveStatus::kNotConverged;
      out.failure = SolveFailure::kStalled;
      out.message =
          "a fold on the warm start's branch, not confirmed from the sphere: " + out.message;
    }
    if (!warm || fallback) {
      // The solve from the sphere starts empty, whatever the warm start's continuation left in
      // the solvers it used (its start's sensitivities and tube, a remap it rejected, a shape it
      // handed over), so that the fallback's verdict is that of a solve from the sphere.
      if (fallback)
        for (Impl* s : used) empty(s);
      solver = base;
      from_sphere_solved = true;
      auto from_sphere = [&] { return from_sphere_on(base); };
      auto via_parachute = [&] { return base->ViaPreInflation(p, options_.routes.parachute_eps); };
      // (For a squeezed start from routes.parachute_eps on, the two routes are the same solve.)
      const bool route = newton && options_.routes.parachute && p.alpha < options_.routes.alpha &&
                         !(squeezed && p.eps >= options_.routes.parachute_eps);
      // In flow strong enough for a parachute the second route is tried first: the continuation
      // from the sphere then mostly stalls on the compressed branch, after a long search.
      const bool parachute_first = route && p.eps >= options_.routes.first_eps;
      // Every route is tried before a failure is reported, also after a located fold: another
      // branch (a parachute reached through pre-inflation) may hold a steady shape. When all
      // fail, a fold (only ever found from the sphere) is the verdict, and otherwise the best
      // under-resolved shape (Handover::BetterThan) is where more resolution takes over (below).
      Impl::Handover handover;
      // `out` and its solver: a route's own at these nodes (base), or a refined one's.
      const auto try_also = [&](CapsuleSolution other, const std::string& name) {
        if (other.status == SolveStatus::kSteady) {
          out = std::move(other);
          solver = base;
          return;
        }
        other.message = out.message + "; " + name + other.message;
        if (other.failure == SolveFailure::kFold && out.failure != SolveFailure::kFold) {
          out = std::move(other);
          solver = base;
        } else {
          out.message = std::move(other.message);
        }
      };
      const auto keep_handover = [&] {
        if (!base->handover.BetterThan(handover, p)) return;
        handover = base->handover;
        solver = base;  // a shape not refined yet
      };
      out = parachute_first ? via_parachute() : from_sphere();
      keep_handover();
      // Resolution before the search from the sphere: when the parachute route reaches the
      // target's flow strength on shapes these nodes do not resolve, it is refined first, and
      // the continuation from the sphere (mostly a long stall on the compressed branch, above)
      // is tried only when that fails too. Sk C = 1, alpha 0, a/R 0.8, eps 0.6, standard
      // preset: the parachute route's capsule is under-resolved at eps 0.6 at N = 48 and steady
      // at N = 96, while the continuation from the sphere stalls at eps 0.02 after 11 s of the
      // solve's 37 s. (The other way round, in weak flow, the sphere's shape is a compressed
      // slug that more nodes do not make steady, where the parachute route is: alpha 0, eps
      // 0.012.)
      if (parachute_first && out.failure == SolveFailure::kUnderResolved && handover.valid &&
          handover.eps == p.eps) {
        base->handover = handover;
        std::tie(out, solver) = refine(base, std::move(out));
      }
      if (route && out.status != SolveStatus::kSteady && !IsStop(out.failure)) {
        const char* names[] = {"from the sphere: ", "via the pre-inflated parachute: "};
        out.message = names[parachute_first] + out.message;
        try_also(parachute_first ? from_sphere() : via_parachute(), names[!parachute_first]);
        keep_handover();
      }
      const auto* es = std::get_if<EvansSkalakLaw>(&p.law);
      if (newton && es && es->A < options_.routes.es_A && out.status != SolveStatus::kSteady &&
          !IsStop(out.failure)) {
        try_also(base->ViaStifferArea(p), "via a stiffer area modulus: ");
        keep_handover();
      }
      if (solver == base) base->handover = handover;
    }
  }
  std::tie(out, solver) = refine(solver, std::move(out));
  // The last route, for a compressed rim that the finest nodes the solve reached could not follow
  // in eps (CapsuleRouteOptions::bending); after a fold or a stop it is not tried.
  if (newton && from_sphere_solved && p.bending < options_.routes.bending &&
      out.status != SolveStatus::kSteady && !IsStop(out.failure) &&
      out.failure != SolveFailure::kFold && out.last_shape.valid() && out.last_shape.min_T1 < 0.0) {
    solver->handover = {};
    auto [bent, bent_solver] = refine(solver, solver->ViaStifferBending(p));
    if (bent.status == SolveStatus::kSteady) {
      out = std::move(bent);
      solver = bent_solver;
    } else {
      char buf[80];
      std::snprintf(buf, sizeof buf,
                    "; via a stiffer bending modulus (B = %g at N = %d): ", options_.routes.bending,
                    solver->n());
      out.message += buf + bent.message;
      if (IsStop(bent.failure)) out.failure = bent.failure;  // not every route was tried
    }
  }
  if (p.eps > 0.0) std::tie(out, solver) = refine_wall(solver, std::move(out));
  out.parameters = p;
  out.membrane_intervals = solver->n();
  out.wall_h = solver->options.tube.wall_h;
  if (out.status == SolveStatus::kSteady && !FiniteSolution(out)) {
    out.status = SolveStatus::kNotConverged;
    out.failure = SolveFailure::kNonFinite;
    out.message = "converged, but a descriptor or node is not finite";
  }
  if (out.status == SolveStatus::kSteady) {
    out.failure = SolveFailure::kNone;
    out.warm = std::make_shared<const CapsuleWarmState>(solver->state);
  }
  out.iterations = out.operator_evaluations = 0;
  for (Impl* s : used) {
    out.iterations += s->iterations;
    out.operator_evaluations += s->operator_evaluations;
    s->meter = nullptr;
    s->work = nullptr;
  }
  out.work = work;
  out.cost = meter.Read();
  out.wall_seconds = Seconds(t0);
  return out;
}

}  // namespace capfit
