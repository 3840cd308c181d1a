// The names of fit.h's enums, kept apart from the fitter (fit.cc) so that the result writers
// (data/fit_io) can name laws, backends and statuses without the fitting code.
#include "inverse/fit.h"

namespace capfit {

const char* ToString(FitLaw law) {
  switch (law) {
    case FitLaw::kSkalak: return "sk";
    case FitLaw::kMooneyRivlin: return "mr";
    case FitLaw::kNeoHookean: return "nh";
    case FitLaw::kEvansSkalak: return "es";
  }
  return "sk";
}

const char* ToString(FitBackend backend) {
  switch (backend) {
    case FitBackend::kCeres: return "ceres";
    case FitBackend::kNlopt: return "nlopt";
  }
  return "ceres";
}

const char* ToString(FitStatus status) {
  switch (status) {
    case FitStatus::kConverged: return "converged";
    case FitStatus::kNoSteadyState: return "no_steady_state";
    case FitStatus::kNotConverged: return "not_converged";
    case FitStatus::kInvalidInput: return "invalid_input";
  }
  return "not_converged";
}

}  // namespace capfit
