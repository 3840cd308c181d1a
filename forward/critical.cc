#include "forward/critical.h"

#include <gsl/gsl_roots.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "forward/gsl_errors.h"

namespace capfit {

bool CriticalOptions::IsValid(std::string* error) const {
  if (!(eps_start > 0.0 && eps_step > 0.0 && eps_max > eps_start && tolerance > 0.0)) {
    if (error) *error = "need 0 < eps_start < eps_max, eps_step > 0, tolerance > 0";
    return false;
  }
  return true;
}

namespace {

// Cr(eps) by steady solves warm-started from the nearest steady solution seen so far.
struct RearCurvature {
  CapsuleSolver* solver = nullptr;
  CapsuleParameters p;
  CapsuleSolution lo, hi;  // last solutions with Cr > 0 and Cr < 0
  int solves = 0;
  std::string failure;

  bool Evaluate(double eps, double* cr) {
    p.eps = eps;
    const CapsuleSolution& start = (hi.status == SolveStatus::kSteady &&
                                    std::abs(hi.eps - eps) < std::abs(lo.eps - eps)) ? hi : lo;
    CapsuleSolution s = solver->Solve(p, start);
    ++solves;
    if (s.status != SolveStatus::kSteady) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "no steady shape at eps = %.5g: %s", eps, s.message.c_str());
      failure = buf;
      return false;
    }
    *cr = s.Cr;
    (s.Cr > 0.0 ? lo : hi) = std::move(s);
    return true;
  }
};

}  // namespace

CriticalResult FindCriticalCapillary(CapsuleSolver& solver, CapsuleParameters p,
                                     const CriticalOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  CriticalResult r;
  p.eps = o.eps_start;
  if (!o.IsValid(&r.message) || !p.IsValid(&r.message)) return r;
  RearCurvature f;
  f.solver = &solver;
  f.p = p;
  auto finish = [&](SolveStatus status, const std::string& message) {
    r.status = status;
    r.message = message;
    r.solves = f.solves;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  // Bracket.
  double cr = 0.0, eps = o.eps_start;
  if (!f.Evaluate(eps, &cr)) return finish(SolveStatus::kNotConverged, f.failure);
  if (cr <= 0.0) return finish(SolveStatus::kNotConverged, "Cr <= 0 already at eps_start: lower it");
  while (cr > 0.0) {
    eps += o.eps_step;
    if (eps > o.eps_max) return finish(SolveStatus::kNotConverged, "Cr stays positive up to eps_max");
    if (!f.Evaluate(eps, &cr)) return finish(SolveStatus::kNotConverged, f.failure);
  }
  // Refine with Brent on Cr(eps).
  SilenceGslErrors();
  struct Callback {
    RearCurvature* f;
    bool ok = true;
  } cb{&f};
  gsl_function F;
  F.function = [](double x, void* v) {
    Callback* c = static_cast<Callback*>(v);
    double value = 0.0;
    if (c->ok && !c->f->Evaluate(x, &value)) c->ok = false;
    return c->ok ? value : 0.0;
  };
  F.params = &cb;
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  // set() re-solves both ends; if they no longer straddle zero there is no bracket to refine.
  int status = gsl_root_fsolver_set(s, &F, f.lo.eps, f.hi.eps) == GSL_SUCCESS ? GSL_CONTINUE
                                                                               : GSL_EINVAL;
  for (int it = 0; it < 60 && status == GSL_CONTINUE && cb.ok; ++it) {
    gsl_root_fsolver_iterate(s);
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                    o.tolerance, 0.0);
  }
  r.eps_c = gsl_root_fsolver_root(s);
  r.eps_lo = gsl_root_fsolver_x_lower(s);
  r.eps_hi = gsl_root_fsolver_x_upper(s);
  gsl_root_fsolver_free(s);
  if (!cb.ok) return finish(SolveStatus::kNotConverged, f.failure);
  if (status == GSL_EINVAL)
    return finish(SolveStatus::kNotConverged, "Cr does not change sign on the re-solved bracket");
  if (status != GSL_SUCCESS) return finish(SolveStatus::kNotConverged, "root finder did not converge");
  // The final bracket must still straddle the sign change.
  double cr_lo = 0.0, cr_hi = 0.0;
  if (!f.Evaluate(r.eps_lo, &cr_lo) || !f.Evaluate(r.eps_hi, &cr_hi) || !(cr_lo > 0.0 && cr_hi <= 0.0))
    return finish(SolveStatus::kNotConverged, "final bracket does not straddle Cr = 0");
  return finish(SolveStatus::kSteady, "Cr changes sign");
}

}  // namespace capfit
