// Critical capillary number (Lefebvre & Barthes-Biesel 2007, section 4.3 and table 1): the eps_c
// at which the capsule turns from slug (convex rear, Cr > 0) to parachute.
//
// March in eps along the branch continued from the inflated sphere, with warm-started steady
// solves (capsule.h), until the slug is lost, then refine the bracket with GSL's Brent root
// finder, each evaluation warm-started from the nearest steady solution (from the last stable
// slug below, once the loss is known to be by buckling). The slug is lost in one of two ways:
//  - the rear curvature changes sign (Cr = 0): near eps_c the rear tension passes through zero
//    and Cr falls very steeply, so the bracket is found before the root is refined
//    (docs/model.md, "The steady capsule");
//  - the convex rear, compressed (no or little pre-inflation, the paper's section 4.1), loses its
//    linear stability: there the branch crosses a second one, stable beyond, which the
//    presets do not resolve far (docs/model.md). Brent then refines the root of the largest
//    growth rate (CapsuleAcceptanceOptions::check_stability), which is smooth in eps on the
//    compressed branch, and the result is refused when the rate jumps across the final bracket
//    instead (a change of branch).
#ifndef CAPFIT_FORWARD_CRITICAL_H_
#define CAPFIT_FORWARD_CRITICAL_H_

#include <string>

#include "forward/capsule.h"

namespace capfit {

struct CriticalOptions {
  double eps_start = 0.005;  // first eps tried; halved (down to eps_min) until a slug is found
  double eps_min = 1e-4;
  double eps_step = 0.01;    // marching step
  double eps_max = 0.3;      // give up beyond
  double tolerance = 1e-4;   // on eps_c: the bracket narrower than both (absolute and
  double relative_tolerance = 1e-2;  // relative to eps_c)

  bool IsValid(std::string* error) const;
};

enum class SlugLoss {
  kRearInversion,  // Cr changes sign
  kBuckling,       // the compressed convex rear becomes linearly unstable
};

inline const char* ToString(SlugLoss t) {
  return t == SlugLoss::kRearInversion ? "rear_inversion" : "buckling";
}

struct CriticalResult {
  SolveStatus status = SolveStatus::kNotConverged;  // kSteady: eps_c found
  std::string message;
  SlugLoss transition = SlugLoss::kRearInversion;
  double eps_c = 0.0;
  double eps_lo = 0.0, eps_hi = 0.0;  // final bracket: a stable slug at eps_lo, none at eps_hi
  int solves = 0;
  double wall_seconds = 0.0;
};

// p.eps is ignored. solver_options (resolution, limits, stop) apply to every solve, except that
// the search stays on the branch from the sphere (no parachute route; a capsule wider than
// continuation.max_start_radius still starts pre-inflated, capsule.h). Its solvers are its own.
CriticalResult FindCriticalCapillary(const CapsuleSolverOptions& solver_options,
                                     CapsuleParameters p, const CriticalOptions& options = {});

}  // namespace capfit

#endif  // CAPFIT_FORWARD_CRITICAL_H_
