// Critical capillary number (Lefebvre & Barthes-Biesel 2007, section 4.3 and table 1): the eps_c
// at which the rear curvature Cr changes sign, i.e. the capsule turns from slug to parachute.
//
// March in eps with warm-started steady solves (capsule.h) until Cr < 0, then refine the bracket
// with GSL's Brent root finder on Cr(eps), each evaluation warm-started from the nearest steady
// solution. Near eps_c the rear tension passes through zero and Cr falls very steeply, so the
// bracket is found before the root is refined (design/forward-solver.md).
#ifndef CAPFIT_FORWARD_CRITICAL_H_
#define CAPFIT_FORWARD_CRITICAL_H_

#include <string>

#include "forward/capsule.h"

namespace capfit {

struct CriticalOptions {
  double eps_start = 0.005;  // first eps tried; Cr must be > 0 there
  double eps_step = 0.01;    // marching step
  double eps_max = 0.3;      // give up beyond
  double tolerance = 1e-4;   // on eps_c (absolute)

  bool IsValid(std::string* error) const;
};

struct CriticalResult {
  SolveStatus status = SolveStatus::kNotConverged;  // kSteady: eps_c found
  std::string message;
  double eps_c = 0.0;
  double eps_lo = 0.0, eps_hi = 0.0;  // final bracket: Cr(eps_lo) > 0 > Cr(eps_hi)
  int solves = 0;
  double wall_seconds = 0.0;
};

// p.eps is ignored. The solver's options (resolution) apply to every solve.
CriticalResult FindCriticalCapillary(CapsuleSolver& solver, CapsuleParameters p,
                                     const CriticalOptions& options = {});

}  // namespace capfit

#endif  // CAPFIT_FORWARD_CRITICAL_H_
