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
#include <mutex>
#include <string>
#include <vector>

#include "forward/capsule.h"
#include "inverse/fit_layout.h"
#include "inverse/shape_predictor.h"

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

// The forward solver's options in a fit: the preset's, each solve limited to
// FitOptions::max_solve_work and refined to at most max_membrane_intervals, and no solve from
// the sphere after a failed warm start (the optimiser treats the failure as an infeasible point
// and steps back). False, with *error, for an unknown preset.
bool FitSolverOptions(const FitOptions& options, CapsuleSolverOptions* so, std::string* error);

// The residual of the fit, shared by both backends: one forward solve per profile (warm started
// from that profile's steady shape predicted at these parameters from the ones solved nearby,
// shape_predictor.h, or, where Newton does not converge from there, continued to these
// parameters from the nearest steady shape in kApproachSteps steps), then the distances of the
// measured points to the model curve with the axial offset optimised, divided by sigma. Returns
// false when a profile has no steady shape at these parameters, or a number on the way is not
// finite (an infeasible point for the optimiser), and at once, without solving, once `halt` says
// so. A point evaluated successfully before is answered from memory (repeated()), not solved
// again.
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
    solver_options_ = solver_options;
    for (size_t i = 0; i < capsule.profiles.size(); ++i) {
      solvers_.push_back(std::make_unique<CapsuleSolver>(solver_options));
      last_.emplace_back();
      near_.emplace_back();
    }
    for (const MeasuredProfile& p : capsule.profiles) points_ += static_cast<int>(p.Samples().cols());
  }

  // Drops the last steady solutions, so that the next evaluation solves every profile afresh,
  // as the first does (a new start must not depend on the one tried before it).
  void Forget() {
    std::fill(last_.begin(), last_.end(), CapsuleSolution{});
    for (ShapePredictor& p : near_) p.Clear();
    recent_.clear();
    best_ = Evaluated{};
    last_jacobian_x_.clear();
  }

  // Each forward solve from now on stops after `work` units (forward/capsule.h, EvaluationWork),
  // as work_limit. The solvers are made anew: they hold working state only.
  void LimitSolveWork(double work) {
    CapsuleSolverOptions o = solver_options_;
    o.max_work = work;
    for (auto& s : solvers_) s = std::make_unique<CapsuleSolver>(o);
  }

  int points() const { return points_; }
  int evaluations() const { return evaluations_; }  // solved, not repeated
  int repeated() const { return repeated_; }        // points evaluated before, from memory
  int failed() const { return failed_; }
  const std::map<std::string, int>& failures() const { return failures_; }
  const std::array<int, kEvaluationFailureKinds>& reasons() const { return reasons_; }
  // The reason the last failed evaluation was counted under in reasons().
  EvaluationFailure last_failure() const { return last_failure_; }
  // The forward solves and sensitivities so far (FitWork's solve and sensitivity fields).
  FitWork work() const {
    const std::lock_guard<std::mutex> lock(work_mutex_);
    return work_;
  }

  double EpsOf(const std::vector<double>& all, size_t i) const {
    return layout_.Eps(capsule_, all, i);
  }
  // The forward model's parameters of profile i at the full parameter vector `all`.
  CapsuleParameters ParametersOf(const std::vector<double>& all, size_t i) const {
    CapsuleParameters p;
    p.law = MakeLaw(law_, layout_.law_index >= 0 ? all[layout_.law_index] : 1.0);
    p.alpha = all[0];
    p.size = capsule_.size;
    p.eps = EpsOf(all, i);
    return p;
  }

  // Solves every profile at the free parameters x (on up to `threads` threads: the profiles'
  // solvers are independent); fills residuals (size points()) and, when asked, the per-profile
  // fits.
  bool Evaluate(const double* x, double* residuals, std::vector<ProfileFit>* fits = nullptr,
                SolveStatus* worst = nullptr);

  // The Jacobian of the residuals at x (row-major, points() x free parameters), from the forward
  // solutions' sensitivities (CapsuleSolver::Sensitivity) and the distances' derivatives
  // (distance_derivative.h), without solving again: x must be a point evaluated successfully
  // (Evaluate, as Ceres does before it asks for a Jacobian). False, counted in
  // failed_jacobians(), when it was not or a sensitivity cannot be formed (a singular Jacobian at
  // a fold).
  bool Jacobian(const double* x, double* jacobian);
  int failed_jacobians() const { return failed_jacobians_; }

  // A successful evaluation at exactly x, from the last kRecalled ones (and the one of smallest
  // |r|): its residuals and fits, and its steady shapes as the next starts (without their warm
  // states); false when x is not among them. The optimisers end at a point they evaluated, but the solves since then
  // (a Jacobian's perturbed points, rejected trial steps) have moved the warm starts, and solving
  // that point again from them may fail where it succeeded: the fit's result must not depend on
  // that path.
  bool Recall(const double* x, double* residuals, std::vector<ProfileFit>* fits);
  static constexpr size_t kRecalled = 32;

 private:
  const MeasuredCapsule& capsule_;
  FitLaw law_;
  const ParameterLayout& layout_;
  double sigma_;
  int threads_;
  const HaltCheck* halt_;
  int points_ = 0;
  CapsuleSolverOptions solver_options_;
  std::vector<std::unique_ptr<CapsuleSolver>> solvers_;
  std::vector<CapsuleSolution> last_;
  std::vector<ShapePredictor> near_;  // per profile, the steady shapes solved nearby
  struct Evaluated {
    std::vector<double> x, residuals;
    std::vector<ProfileFit> fits;
    double squared_norm = 0.0;
  };
  std::vector<Evaluated> recent_;  // the last kRecalled successful evaluations, oldest first
  Evaluated best_;                 // the successful one of smallest |r| (empty x: none yet)
  // Profile i continued from its steady shape s to the parameters p in kApproachSteps equal
  // steps of (alpha, law parameter, eps), each a warm solve from the last, the last step left to
  // the caller: its shape at the second to last step, or, with *failure set, the failed solve.
  // Newton's basin can be smaller than a fit's step: MR of data/examples/sk_c1_a095 at eps 0.375
  // does not converge from (alpha, Psi) = (0.25, 0) at (0.2427, 0.0528) in one step, but does in
  // four (FitResidual.ContinuesWhereNewtonDoesNotConverge; docs/results.md, "Warm starts").
  CapsuleSolution Approach(size_t i, CapsuleSolution s, const CapsuleParameters& p,
                           std::string* failure);
  static constexpr int kApproachSteps = 4;
  // The successful evaluation at exactly x (recent_ or best_), or nullptr.
  const Evaluated* Find(const double* x) const;
  int evaluations_ = 0, failed_ = 0, repeated_ = 0, failed_jacobians_ = 0;
  std::vector<double> last_jacobian_x_, last_jacobian_;  // the last Jacobian and its point
  // solvers_[i]->Solve(p, start), counted in work_ (from the profiles' threads).
  CapsuleSolution Solve(size_t i, const CapsuleParameters& p, const CapsuleSolution& start);
  mutable std::mutex work_mutex_;
  FitWork work_;
  std::map<std::string, int> failures_;
  std::array<int, kEvaluationFailureKinds> reasons_{};
  EvaluationFailure last_failure_ = EvaluationFailure::kNotConverged;
};
}  // namespace fit_internal
}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_RESIDUAL_H_
