#ifndef CAPFIT_INVERSE_FIT_RESIDUAL_H_
#define CAPFIT_INVERSE_FIT_RESIDUAL_H_

// The residual of a law fit, shared by the Ceres and NLopt backends (inverse/fit_backends.h):
// the forward model (forward/capsule.h) solved at every profile, and the distances of the
// measured points to its curve (inverse/profile_metrics.h). Internal to capfit_inverse.

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "forward/capsule.h"
#include "inverse/fit_layout.h"

namespace capfit {
namespace fit_internal {

// Why a fit must stop before its optimiser does: the law's wall-time limit, or the caller's stop.
enum class Halt { kNone, kTimeLimit, kStopped };

// The halt of one law fit, shared by its residuals and their forward solvers.
struct HaltCheck {
  Clock::time_point deadline = Clock::time_point::max();
  std::function<bool()> stop;
  Halt operator()() const {
    if (stop && stop()) return Halt::kStopped;
    return Clock::now() > deadline ? Halt::kTimeLimit : Halt::kNone;
  }
};

// The residual of the fit, shared by both backends: one forward solve per profile (warm started
// from the last steady solution of that profile), then the distances of the measured points to
// the model curve with the axial offset optimised, divided by sigma. Returns false when a
// profile has no steady shape at these parameters, or a number on the way is not finite (an
// infeasible point for the optimiser), and at once, without solving, once `halt` says so.
class FitResidual {
 public:
  FitResidual(const MeasuredCapsule& capsule, FitLaw law, const ParameterLayout& layout,
              CapsuleSolverOptions solver_options, double sigma, int threads, const HaltCheck* halt)
      : capsule_(capsule),
        law_(law),
        layout_(layout),
        sigma_(sigma),
        threads_(threads),
        halt_(halt) {
    solver_options.stop = [halt] { return (*halt)() != Halt::kNone; };
    for (size_t i = 0; i < capsule.profiles.size(); ++i) {
      solvers_.push_back(std::make_unique<CapsuleSolver>(solver_options));
      last_.emplace_back();
    }
    for (const MeasuredProfile& p : capsule.profiles) points_ += static_cast<int>(p.Samples().cols());
  }

  // Drops the last steady solutions, so that the next evaluation solves every profile afresh,
  // as the first does (a new start must not depend on the one tried before it).
  void Forget() { std::fill(last_.begin(), last_.end(), CapsuleSolution{}); }

  int points() const { return points_; }
  int evaluations() const { return evaluations_; }
  int failed() const { return failed_; }
  const std::map<std::string, int>& failures() const { return failures_; }
  const std::array<int, kEvaluationFailureKinds>& reasons() const { return reasons_; }

  double EpsOf(const std::vector<double>& all, size_t i) const {
    return layout_.Eps(capsule_, all, i);
  }

  // Solves every profile at the free parameters x (on up to `threads` threads: the profiles'
  // solvers are independent); fills residuals (size points()) and, when asked, the per-profile
  // fits.
  bool Evaluate(const double* x, double* residuals, std::vector<ProfileFit>* fits = nullptr,
                SolveStatus* worst = nullptr);

 private:
  const MeasuredCapsule& capsule_;
  FitLaw law_;
  const ParameterLayout& layout_;
  double sigma_;
  int threads_;
  const HaltCheck* halt_;
  int points_ = 0;
  std::vector<std::unique_ptr<CapsuleSolver>> solvers_;
  std::vector<CapsuleSolution> last_;
  int evaluations_ = 0, failed_ = 0;
  std::map<std::string, int> failures_;
  std::array<int, kEvaluationFailureKinds> reasons_{};
};
}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_RESIDUAL_H_
