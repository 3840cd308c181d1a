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
                                     const KrylovBorder* border, const Eigen::VectorXd& rhs,
                                     Eigen::VectorXd* step, const KrylovLimits& limits) {
  // v -> (J - M/dtau) v, J v by a forward difference of the residual along v (one operator
  // evaluation), bordered by (F_eps; row) when `border` is given; after a failed evaluation (a
  // perturbed shape out of bounds) the products are zero and the step is not used.
  class ShiftedJacobian {
   public:
    ShiftedJacobian(Impl* solver, const Problem& pr, double eps, const Eigen::VectorXd& Z,
                    const Evaluation& ev, double dtau, const KrylovBorder* border)
        : solver_(solver), pr_(pr), eps_(eps), Z_(Z), ev_(ev), dtau_(dtau), border_(border) {}
    Eigen::Index rows() const { return Z_.size() + (border_ ? 1 : 0); }
    Eigen::Index cols() const { return rows(); }
    Eigen::VectorXd operator*(const Eigen::VectorXd& v) const {
      const int q = solver_->shape_unknowns();
      const Eigen::Index m = Z_.size();
      Eigen::VectorXd out = Eigen::VectorXd::Zero(v.size());
      const double norm = v.head(m).norm();
      if (failed_) return out;
      if (norm > 0.0) {
        const double h = DifferenceStep(pr_);
        if (solver_->meter) solver_->meter->CountSensitivityEvaluation();
        if (!solver_->Evaluate(pr_, Z_ + (h / norm) * v.head(m), eps_, &trial_)) {
          failed_ = true;
          return out;
        }
        out.head(m) = (trial_.F - ev_.F) * (norm / h);
        out.head(q) -= v.head(q) / dtau_;
      }
      if (border_) {
        out.head(m) += border_->F_eps * v[m];
        out[m] = border_->row_z.dot(v.head(m)) + border_->row_eps * v[m];
      }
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
    const KrylovBorder* border_;
    mutable Evaluation trial_;
    mutable bool failed_ = false;
  };

  struct FactoredPreconditioner {
    const Eigen::PartialPivLU<Eigen::MatrixXd>& lu;
    Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return lu.solve(r); }
  };

  const ShiftedJacobian A(this, pr, eps, Z, ev, dtau, border);
  const FactoredPreconditioner P{quasi};
  Eigen::VectorXd x = *step;
  // (gmres takes the iteration count by reference and resets it: the restart length is apart.)
  const Eigen::Index restart = limits.products;
  Eigen::Index iterations = restart;
  double tolerance = limits.tolerance;
  Eigen::internal::gmres(A, rhs, x, P, iterations, restart, tolerance);
  if (limits.reached) *limits.reached = tolerance;
  if (A.failed() || !x.allFinite()) return false;
  *step = x;
  return true;
}

}  // namespace capfit
