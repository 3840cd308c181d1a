// Where a steady capsule solve spends its wall time, by component of the method (docs/scaling.md;
// bench/bim_benchmark reports the shares of its cold and warm solves). The times are exclusive:
// a component's time leaves out the components it calls, so that an operator evaluation made for
// the measured shape sensitivity counts as boundary integrals and container, and the Jacobian's
// share is the rest of the sensitivity. What no component claims (the Newton and continuation
// bookkeeping, node maps, projections, descriptors) is "other"; the shares sum to the solve's
// wall time.
#ifndef CAPFIT_FORWARD_SOLVE_COST_H_
#define CAPFIT_FORWARD_SOLVE_COST_H_

#include <array>
#include <chrono>
#include <string>

namespace capfit {

enum class SolveComponent {
  kOther,
  kMembrane,           // membrane mechanics of a shape: strains, tensions, load (eqs. 2.8-2.18)
  kBoundaryIntegrals,  // the single layers on and from the membrane (2.20, 2.21)
  kContainer,          // the tube's (W, S) factorisation and its response to the membrane
  kJacobian,           // the frozen-operator Jacobian and the rest of the measured sensitivity
  kLinearSolve,        // the Newton, bordered and tangent systems
  kStability,          // the linear stability check's projection and eigenvalues
};
inline constexpr int kSolveComponents = 7;
// "other", "membrane", "boundary_integrals", "container", "jacobian", "linear_solve",
// "stability": the names in JSON and benchmark counters.
const char* ToString(SolveComponent c);

struct SolveCost {
  std::array<double, kSolveComponents> seconds{};  // indexed by SolveComponent
  // Operator evaluations made to measure the shape sensitivity (by finite differences of the
  // residual), among the solution's operator_evaluations.
  int sensitivity_evaluations = 0;

  double& operator[](SolveComponent c) { return seconds[static_cast<int>(c)]; }
  double operator[](SolveComponent c) const { return seconds[static_cast<int>(c)]; }
  double Total() const;
  SolveCost& operator+=(const SolveCost& other);  // of several solves
  // The components' shares of Total(), largest first ("boundary_integrals 58%, ...").
  std::string BriefReport() const;
};

// Attributes the wall time of one solve to its components. Scope switches to a component for its
// lifetime and back to the one it interrupted; a null meter times nothing.
class CostMeter {
 public:
  using Clock = std::chrono::steady_clock;

  class Scope {
   public:
    Scope(CostMeter* meter, SolveComponent c)
        : meter_(meter), previous_(meter ? meter->Switch(c) : c) {}
    ~Scope() {
      if (meter_) meter_->Switch(previous_);
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    CostMeter* meter_;
    SolveComponent previous_;
  };

  CostMeter() : since_(Clock::now()) {}
  // The cost so far (the running component's time up to now).
  SolveCost Read();
  void CountSensitivityEvaluation() { ++cost_.sensitivity_evaluations; }

 private:
  SolveComponent Switch(SolveComponent c);
  SolveCost cost_;
  SolveComponent current_ = SolveComponent::kOther;
  Clock::time_point since_;
};

}  // namespace capfit

#endif  // CAPFIT_FORWARD_SOLVE_COST_H_
