// Outcome of a forward solve. A shape or number is reported as a result only with kSteady.
#ifndef CAPFIT_FORWARD_SOLVE_STATUS_H_
#define CAPFIT_FORWARD_SOLVE_STATUS_H_

#include <string>

namespace capfit {

enum class SolveStatus {
  kSteady,         // converged steady state
  kNoSteadyState,  // the object keeps deforming (e.g. neo-Hookean membrane at large flow strength)
  kNotConverged,   // the iteration failed, or a NaN or a bad residual was found
};

inline const char* ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSteady: return "steady";
    case SolveStatus::kNoSteadyState: return "no_steady_state";
    case SolveStatus::kNotConverged: return "not_converged";
  }
  return "not_converged";
}

// The inverse of ToString; false for another name.
inline bool ParseSolveStatus(const std::string& name, SolveStatus* status) {
  for (SolveStatus s :
       {SolveStatus::kSteady, SolveStatus::kNoSteadyState, SolveStatus::kNotConverged})
    if (name == ToString(s)) {
      *status = s;
      return true;
    }
  return false;
}

}  // namespace capfit

#endif  // CAPFIT_FORWARD_SOLVE_STATUS_H_
