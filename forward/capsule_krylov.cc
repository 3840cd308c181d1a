// The Newton step with the full Jacobian, matrix-free (Jacobian-free Newton-Krylov: Knoll &
// Keyes 2004, J. Comput. Phys. 193, 357, sections 2-3). The frozen-operator Jacobian misses
// (dG/dX) load/eps, the change of the single layer with the shape; measuring it column by column
// costs one operator evaluation per shape unknown (4N/3). GMRES (Saad & Schultz 1986; Eigen's
// unsupported implementation, Householder-based, Walker 1988) needs only products J v, each a
// forward difference of the residual along v, and converges in a few products when
// preconditioned by the quasi-Newton matrix it corrects (docs/numerics.md, "The Jacobian").
#include <Eigen/LU>
#include <unsupported/Eigen/IterativeSolvers>

#include "forward/capsule_impl.h"

namespace capfit {

bool CapsuleSolver::Impl::KrylovStep(const Problem& pr, double eps, const Eigen::VectorXd& Z,
                                     const Evaluation& ev,
                                     const Eigen::PartialPivLU<Eigen::MatrixXd>& quasi, double dtau,
                                     Eigen::VectorXd* step) {
  // v -> (J - M/dtau) v, J v by a forward difference of the residual along v (one operator
  // evaluation); after a failed evaluation (a perturbed shape out of bounds) the products are
  // zero and the step is not used.
  class ShiftedJacobian {
   public:
    ShiftedJacobian(Impl* solver, const Problem& pr, double eps, const Eigen::VectorXd& Z,
                    const Evaluation& ev, double dtau)
        : solver_(solver), pr_(pr), eps_(eps), Z_(Z), ev_(ev), dtau_(dtau) {}
    Eigen::Index rows() const { return Z_.size(); }
    Eigen::Index cols() const { return Z_.size(); }
    Eigen::VectorXd operator*(const Eigen::VectorXd& v) const {
      const int q = solver_->shape_unknowns();
      Eigen::VectorXd out = Eigen::VectorXd::Zero(v.size());
      const double norm = v.norm();
      if (failed_ || norm == 0.0) return out;
      const double h = DifferenceStep(pr_);
      if (solver_->meter) solver_->meter->CountSensitivityEvaluation();
      if (!solver_->Evaluate(pr_, Z_ + (h / norm) * v, eps_, &trial_)) {
        failed_ = true;
        return out;
      }
      out = (trial_.F - ev_.F) * (norm / h);
      out.head(q) -= v.head(q) / dtau_;
      return out;
    }
    bool failed() const { return failed_; }

   private:
    Impl* solver_;
    const Problem& pr_;
    double eps_;
    const Eigen::VectorXd& Z_;
    const Evaluation& ev_;
    double dtau_;
    mutable Evaluation trial_;
    mutable bool failed_ = false;
  };

  struct FactoredPreconditioner {
    const Eigen::PartialPivLU<Eigen::MatrixXd>& lu;
    Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return lu.solve(r); }
  };

  const ShiftedJacobian A(this, pr, eps, Z, ev, dtau);
  const FactoredPreconditioner P{quasi};
  Eigen::VectorXd x = *step;
  // (gmres takes the iteration count by reference and resets it: the restart length is apart.)
  const Eigen::Index restart = options.newton.krylov_iterations;
  Eigen::Index iterations = restart;
  double tolerance = options.newton.krylov_tolerance;
  Eigen::internal::gmres(A, Eigen::VectorXd(-ev.F), x, P, iterations, restart, tolerance);
  if (A.failed() || !x.allFinite()) return false;
  *step = x;
  return true;
}

}  // namespace capfit
