// Parameter sensitivities of a steady solution by the implicit function theorem (capsule.h,
// CapsuleSensitivity): the linear systems J dZ_k = -dF/dp_k at the steady state F(Z, p) = 0,
// J = J_frozen + E the full Jacobian. Three ways, cheapest first:
//   1. E measured by the stability check at this very shape (a compressed membrane): direct LU.
//   2. Matrix-free GMRES (capsule_krylov.cc), preconditioned by the quasi-Newton matrix
//      J_frozen + E_warm that the solve leaves (E_warm the Broyden-corrected shape sensitivity of
//      its warm state): a few operator evaluations per parameter, to a relative residual of
//      kKrylovTolerance.
//   3. Where GMRES does not get there in kKrylovProducts, E measured (4N/3 evaluations): direct.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "forward/capsule_impl.h"

namespace capfit {
namespace {

// The preconditioned residual relative to the right-hand side. At 1e-6 the derivative of an MR
// fit's residuals in eps was off by 9e-5 of its norm (FitJacobian tests), at 1e-8 below 5e-5
// (the reference's own noise); the products' forward differences (DifferenceStep) are good to
// about 1e-7.
constexpr double kKrylovTolerance = 1e-8;
// Per parameter. Preconditioned by the Broyden-corrected shape sensitivity of a fit's warm solve,
// GMRES took 6 to 10 (sk_c1_a077, standard preset).
constexpr int kKrylovProducts = 20;

// p moved by h in parameter k (alpha or the law parameter; eps enters as 1/eps, handled apart).
CapsuleParameters Moved(const CapsuleParameters& p, ModelParameter k, double h) {
  CapsuleParameters q = p;
  if (k == ModelParameter::kAlpha)
    q.alpha += h;
  else
    q.law = WithLawParameter(p.law, LawParameter(p.law) + h);
  return q;
}

}  // namespace

CapsuleSensitivity CapsuleSolver::Sensitivity(const CapsuleSolution& s,
                                              const std::vector<ModelParameter>& parameters) {
  const Clock::time_point t0 = Clock::now();
  CapsuleSensitivity out;
  Impl* im = nullptr;
  const auto fail = [&](SolveFailure why, const std::string& what) {
    out.failure = why;
    out.message = "sensitivity: " + what;
    out.wall_seconds = Seconds(t0);
    if (im) {
      out.operator_evaluations = im->operator_evaluations;
      im->meter = nullptr;
    }
    return out;
  };
  if (s.status != SolveStatus::kSteady || s.nodes.cols() < 2)
    return fail(SolveFailure::kInvalidInput, "the solution is not steady");
  im = ImplFor(static_cast<int>(s.nodes.cols()) - 1, s.wall_h);
  if (!im)
    return fail(SolveFailure::kInvalidInput, "the solution's N or wall is not these options'");
  CostMeter meter;
  im->start = t0;
  im->meter = &meter;
  im->operator_evaluations = 0;
  im->SetMap(s.map);
  im->Adopt(s.warm.get());
  const Problem pr = MakeProblem(s.parameters);
  const double eps = s.parameters.eps;
  const Eigen::VectorXd Z = im->Pack(s.nodes, s.U, 0.0);
  const Eigen::Matrix2Xd X = im->NodesOf(Z);
  const int q = im->shape_unknowns(), m = q + 2, n = im->n();
  Evaluation ev;
  Eigen::MatrixXd J;
  if (!im->Evaluate(pr, Z, eps, &ev)) return fail(ev.error.reason, ev.error.what);
  if (!im->FrozenJacobian(pr, Z, eps, ev, &J))
    return fail(SolveFailure::kSingular, "degenerate shape in the Jacobian");
  const double lo = im->state.container_lo, hi = im->state.container_hi;

  // dF/dp_k = P G d(Delta f/eps)/dp_k: the shape rows only (V0 and the gauge do not depend on p).
  std::vector<Eigen::VectorXd> rhs;
  for (ModelParameter k : parameters) {
    Eigen::VectorXd dload;
    if (k == ModelParameter::kEps) {
      dload = -ev.load / (eps * eps);
    } else {
      // Central differences: the load is smooth in alpha and the law parameter (linear in C, Psi
      // and A for the tensions, not for the bending Poisson ratio). Their O(h^2) error is below
      // 1e-10 relative, their round-off about 1e-10 too.
      const double h = 1e-6 * std::max(1.0, k == ModelParameter::kAlpha
                                                ? std::abs(s.parameters.alpha)
                                                : std::abs(LawParameter(s.parameters.law)));
      Eigen::VectorXd plus, minus;
      MembraneState state;
      Failure why;
      if (!im->Load(MakeProblem(Moved(s.parameters, k, h)), X, &state, &plus, &why) ||
          !im->Load(MakeProblem(Moved(s.parameters, k, -h)), X, &state, &minus, &why))
        return fail(why.reason, why.what);
      dload = (plus - minus) / (2.0 * h * eps);
    }
    Eigen::VectorXd dF = Eigen::VectorXd::Zero(m);
    dF.head(q) = im->project * (ev.G * dload);
    rhs.push_back(-dF);
  }

  std::vector<Eigen::VectorXd> dZ;
  const auto direct = [&](const Eigen::MatrixXd& E) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(J + E);
    // A fold or bifurcation makes J singular, and the derivative does not exist there.
    if (!(lu.rcond() > 1e-13)) return false;
    dZ.clear();
    for (const Eigen::VectorXd& b : rhs) dZ.push_back(lu.solve(b));
    return true;
  };
  bool solved = false;
  // 1. The stability check's E, only when measured at this very shape: the check's reuse is
  // within 1e-3, the derivatives are held to 1e-4. "This very shape" to 1e-9: the load's spectral
  // derivatives raise the nodes' round-off (1e-15) to 3e-12 in the load.
  const CapsuleWarmState& state = im->state;
  if (state.checked.Near(X, ev.load / eps, lo, hi, 1e-9)) {
    if (!direct(state.checked.E))
      return fail(SolveFailure::kSingular, "the Jacobian is singular at this steady shape");
    solved = true;
  }
  // 2. GMRES, preconditioned by the solve's quasi-Newton matrix.
  if (!solved) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> quasi(
        state.geometric.rows() == m ? Eigen::MatrixXd(J + state.geometric) : J);
    solved = true;
    dZ.clear();
    for (const Eigen::VectorXd& b : rhs) {
      Eigen::VectorXd x = quasi.solve(b);
      double reached = 1.0;
      if (!x.allFinite() ||
          !im->KrylovStep(pr, eps, Z, ev, quasi, std::numeric_limits<double>::infinity(), nullptr,
                          b, &x, {kKrylovProducts, kKrylovTolerance, &reached}) ||
          !(reached <= kKrylovTolerance) || state.container_lo != lo || state.container_hi != hi) {
        solved = false;
        break;
      }
      dZ.push_back(x);
    }
  }
  // 3. E measured here.
  if (!solved) {
    Eigen::MatrixXd E;
    if (!im->GeometricTerm(pr, Z, eps, ev, J, &E))
      return fail(SolveFailure::kSingular, "degenerate shape in the shape sensitivity");
    // A perturbed shape that lengthened the tube mixed two tubes in E.
    if (state.container_lo != lo || state.container_hi != hi)
      return fail(SolveFailure::kSingular,
                  "the tube grew while the shape sensitivity was measured");
    if (!direct(E))
      return fail(SolveFailure::kSingular, "the Jacobian is singular at this steady shape");
  }
  for (const Eigen::VectorXd& d : dZ) {
    if (!d.allFinite()) return fail(SolveFailure::kNonFinite, "a derivative is not finite");
    const Eigen::VectorXd stacked = im->basis * d.head(q);
    out.nodes.push_back(Eigen::Map<const Eigen::Matrix2Xd>(stacked.data(), 2, n + 1));
    out.U.push_back(d[q]);
  }
  im->meter = nullptr;
  out.ok = true;
  out.operator_evaluations = im->operator_evaluations;
  out.wall_seconds = Seconds(t0);
  return out;
}

}  // namespace capfit
