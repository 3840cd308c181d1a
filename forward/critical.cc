#include "forward/critical.h"

#include <gsl/gsl_roots.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "forward/gsl_errors.h"

namespace capfit {

bool CriticalOptions::IsValid(std::string* error) const {
  if (!(eps_min > 0.0 && eps_start >= eps_min && eps_step > 0.0 && eps_max > eps_start &&
        tolerance > 0.0 && relative_tolerance > 0.0)) {
    if (error)
      *error = "need 0 < eps_min <= eps_start < eps_max, eps_step > 0, tolerances > 0";
    return false;
  }
  return true;
}

namespace {

// One point of the slug branch: a steady solve warm-started from the nearest steady solution
// seen so far, classified as a stable slug or not, with the value whose sign change Brent
// refines (Cr, or once the loss is known to be by buckling minus the growth rate, the rate
// itself on the second branch).
struct SlugBranch {
  CapsuleSolver* solver = nullptr;
  CapsuleParameters p;
  CapsuleSolution lo, hi;     // last steady solutions on either side: a stable slug, and not
  double lo_eps = 0.0, hi_eps = 0.0;  // (concave, or on the second branch past a buckling onset)
  bool have_hi = false;
  SlugLoss transition = SlugLoss::kRearInversion;
  int solves = 0;
  std::string failure;

  // False when the solve failed otherwise than by buckling; *slug tells which side eps is on.
  bool Evaluate(double eps, bool* slug, double* value) {
    p.eps = eps;
    // Without pre-inflation the slug's growth rate rises through zero at the buckling onset,
    // where the branch from the sphere crosses a second one and exchanges its stability with it
    // (their rates are opposite there, docs/model.md). So each solve continues from the last
    // stable slug below, on the branch from the sphere; one that slides onto the second branch,
    // stable past the onset, is told by its rate falling with eps where the slug's rises. It
    // counts as past the onset, its rate as the value: the two rates meet at zero, so the value
    // still changes sign continuously there.
    const bool buckling = transition == SlugLoss::kBuckling;
    const CapsuleSolution& start = !buckling && hi.status == SolveStatus::kSteady &&
                                           std::abs(hi.eps - eps) < std::abs(lo.eps - eps)
                                       ? hi
                                       : lo;
    CapsuleSolution s = solver->Solve(p, start);
    ++solves;
    const bool slid = buckling && s.status == SolveStatus::kSteady && eps > lo.eps &&
                      s.max_growth_rate < lo.max_growth_rate;
    const bool buckled = s.status == SolveStatus::kNotConverged && s.max_growth_rate > 0.0;
    if (s.status != SolveStatus::kSteady && !buckled) {
      char buf[320];
      std::snprintf(buf, sizeof buf, "no steady shape at eps = %.5g: %s", eps, s.message.c_str());
      failure = buf;
      return false;
    }
    *slug = !buckled && !slid && s.Cr > 0.0;
    if (transition == SlugLoss::kRearInversion)
      *value = buckled ? -1.0 : s.Cr;
    else if (slid)
      *value = s.max_growth_rate;
    else  // a slug without compression has no growth rate: it is simply stable
      *value = std::isnan(s.max_growth_rate) ? (*slug ? 1.0 : -1.0) : -s.max_growth_rate;
    if (*slug) {
      lo_eps = eps;
      lo = std::move(s);
    } else {
      hi_eps = eps;
      have_hi = true;
      if (buckled) transition = SlugLoss::kBuckling;
      if (s.status == SolveStatus::kSteady) hi = std::move(s);
    }
    return true;
  }
};

}  // namespace

CriticalResult FindCriticalCapillary(const CapsuleSolverOptions& solver_options,
                                     CapsuleParameters p, const CriticalOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  CriticalResult r;
  p.eps = o.eps_start;
  if (!o.IsValid(&r.message) || !p.IsValid(&r.message)) return r;
  CapsuleSolverOptions branch_options = solver_options;
  branch_options.routes.parachute = false;
  CapsuleSolver branch(branch_options);
  SlugBranch f;
  f.solver = &branch;
  f.p = p;
  auto finish = [&](SolveStatus status, const std::string& message) {
    r.status = status;
    r.message = message;
    r.transition = f.transition;
    r.solves = f.solves;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  // A slug to start from: eps_start, halved while the rear is already concave or buckled, or
  // the solve fails (a compressed rear can also be too sharp to resolve or stall the solver).
  bool slug = false;
  double value = 0.0;
  for (double eps = o.eps_start; !slug; eps *= 0.5) {
    if (eps < o.eps_min)
      return finish(SolveStatus::kNotConverged,
                    "no stable slug down to eps_min" +
                        (f.failure.empty() ? std::string() : " (last failure: " + f.failure + ")"));
    if (f.Evaluate(eps, &slug, &value)) f.failure.clear();
  }
  // Bracket: march up from the last slug; a step that fails otherwise is halved.
  double step = o.eps_step;
  while (!f.have_hi || f.hi_eps < f.lo_eps) {
    const double eps = f.lo_eps + step;
    if (eps > o.eps_max)
      return finish(SolveStatus::kNotConverged, "the rear stays convex and stable up to eps_max");
    if (!f.Evaluate(eps, &slug, &value)) {
      step *= 0.5;
      if (step < o.tolerance) return finish(SolveStatus::kNotConverged, f.failure);
    }
  }
  // Refine with Brent on the value whose sign changes at the transition found.
  const double from_eps = f.lo_eps, from_rate = f.lo.max_growth_rate;
  SilenceGslErrors();
  struct Callback {
    SlugBranch* f;
    bool ok = true;
  } cb{&f};
  gsl_function F;
  F.function = [](double x, void* v) {
    Callback* c = static_cast<Callback*>(v);
    bool slug = false;
    double value = 0.0;
    if (c->ok && !c->f->Evaluate(x, &slug, &value)) c->ok = false;
    return c->ok ? value : 0.0;
  };
  F.params = &cb;
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  // set() re-solves both ends; if they no longer straddle zero there is no bracket to refine.
  int status = gsl_root_fsolver_set(s, &F, f.lo_eps, f.hi_eps) == GSL_SUCCESS ? GSL_CONTINUE
                                                                               : GSL_EINVAL;
  for (int it = 0; it < 60 && status == GSL_CONTINUE && cb.ok; ++it) {
    gsl_root_fsolver_iterate(s);
    const double lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
    status = hi - lo < std::min(o.tolerance, o.relative_tolerance * lo) ? GSL_SUCCESS : GSL_CONTINUE;
  }
  r.eps_c = gsl_root_fsolver_root(s);
  r.eps_lo = gsl_root_fsolver_x_lower(s);
  r.eps_hi = gsl_root_fsolver_x_upper(s);
  gsl_root_fsolver_free(s);
  if (!cb.ok) return finish(SolveStatus::kNotConverged, f.failure);
  if (status == GSL_EINVAL)
    return finish(SolveStatus::kNotConverged, "no sign change on the re-solved bracket");
  if (status != GSL_SUCCESS) return finish(SolveStatus::kNotConverged, "root finder did not converge");
  // The final bracket must still straddle the transition when re-solved. Near eps_c the value
  // is at the level of its discretisation error, which depends on the node map the warm starts
  // carry, so Brent's last bracket (narrower than asked) need not reproduce: the check is made
  // on the bracket of the requested tolerance around the root, and that is the one reported.
  const double half = 0.5 * std::min(o.tolerance, o.relative_tolerance * r.eps_c);
  r.eps_lo = std::min(r.eps_lo, r.eps_c - half);
  r.eps_hi = std::max(r.eps_hi, r.eps_c + half);
  bool slug_lo = false, slug_hi = true;
  double value_lo = 0.0, value_hi = 0.0;
  if (!f.Evaluate(r.eps_lo, &slug_lo, &value_lo) || !f.Evaluate(r.eps_hi, &slug_hi, &value_hi) ||
      !(slug_lo && !slug_hi))
    return finish(SolveStatus::kNotConverged, "final bracket does not straddle the transition");
  // A buckling onset is a zero of the growth rate: at the bracket's ends the rate is no larger
  // than a crossing at the mean slope from the slug Brent started from allows (3 times, for its
  // curvature). A larger one is a jump between two branches (a/R 0.9 at N = 32: -1.6 on both
  // sides). A slug under tension everywhere has no rate to take the slope from: no check then.
  const double allowed = 3.0 * -from_rate / (r.eps_c - from_eps) * (r.eps_hi - r.eps_lo);
  if (f.transition == SlugLoss::kBuckling && std::isfinite(allowed) &&
      !(std::abs(value_lo) <= allowed && std::abs(value_hi) <= allowed))
    return finish(SolveStatus::kNotConverged,
                  "the growth rate jumps across the final bracket instead of passing through "
                  "zero: the slug changes branch there (under-resolved?)");
  return finish(SolveStatus::kSteady, f.transition == SlugLoss::kRearInversion
                                          ? "Cr changes sign"
                                          : "the compressed convex rear buckles (growth rate 0)");
}

}  // namespace capfit
