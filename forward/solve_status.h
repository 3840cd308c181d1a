// Outcome of a forward solve. A shape or number is reported as a result only with kSteady.
// SolveFailure says why a solve gave none, typed where it happened; callers branch on it, never
// on the message.
#ifndef CAPFIT_FORWARD_SOLVE_STATUS_H_
#define CAPFIT_FORWARD_SOLVE_STATUS_H_

#include <string>

namespace capfit {

enum class SolveStatus {
  kSteady,         // converged steady state
  kNoSteadyState,  // physics: the steady branch folds below the requested flow strength
  kNotConverged,   // the solver's limits (SolveFailure says which), never a physical statement
};

// kNone exactly with kSteady; kFold exactly with kNoSteadyState (a turning point of the steady
// branch located on resolved shapes, the branch followed round it); every other reason goes
// with kNotConverged.
enum class SolveFailure {
  kNone,
  kFold,           // the branch turns back at a located fold below the requested eps
  kUnderResolved,  // more resolution than the preset allows: spectral tails, or a film that closes
  kUnstable,       // a compressed equilibrium with a growing mode (max_growth_rate > 0)
  kStalled,        // Newton or the continuation stopped making progress, or hit a step limit
  kOutOfBounds,    // stretch or length beyond the solver's bounds (a branch that runs away)
  kSingular,       // a degenerate shape, a singular system, an uncheckable stability
  kNonFinite,      // a residual, step or descriptor that is not finite
  kTimeLimit,      // the wall-time limit
  kWorkLimit,      // the work budget (CapsuleSolverOptions::max_work): the same on any machine
  kStopped,        // stopped by request (CapsuleSolverOptions::stop)
  kInvalidInput,   // parameters or options out of range
};
inline constexpr int kSolveFailureKinds = 12;

inline const char* ToString(SolveFailure f) {
  switch (f) {
    case SolveFailure::kNone: return "none";
    case SolveFailure::kFold: return "fold";
    case SolveFailure::kUnderResolved: return "under_resolved";
    case SolveFailure::kUnstable: return "unstable";
    case SolveFailure::kStalled: return "stalled";
    case SolveFailure::kOutOfBounds: return "out_of_bounds";
    case SolveFailure::kSingular: return "singular";
    case SolveFailure::kNonFinite: return "non_finite";
    case SolveFailure::kTimeLimit: return "time_limit";
    case SolveFailure::kWorkLimit: return "work_limit";
    case SolveFailure::kStopped: return "stopped";
    case SolveFailure::kInvalidInput: return "invalid_input";
  }
  return "stalled";
}

// A limit (wall time, work) or a stop: a failure after which nothing more is tried, by the
// solver or by its caller.
inline bool IsStop(SolveFailure f) {
  return f == SolveFailure::kTimeLimit || f == SolveFailure::kWorkLimit ||
         f == SolveFailure::kStopped;
}

// The inverse of ToString; false for another name.
inline bool ParseSolveFailure(const std::string& name, SolveFailure* failure) {
  for (int k = 0; k < kSolveFailureKinds; ++k)
    if (name == ToString(static_cast<SolveFailure>(k))) {
      *failure = static_cast<SolveFailure>(k);
      return true;
    }
  return false;
}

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
