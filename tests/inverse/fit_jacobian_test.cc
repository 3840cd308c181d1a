// The Jacobian of a fit's residuals from the forward solutions' sensitivities
// (FitResidual::Jacobian: CapsuleSolver::Sensitivity and distance_derivative.h) against central
// differences of the residual itself, for every law and both flow modes (one eps per profile
// fitted, and one G_s per capsule with eps_i = mu V_i / G_s).
//
// The data: a Skalak capsule's model profiles (alpha 4%, C 1, a/R 0.8, eps 0.03 and 0.08, fast
// preset) sampled at 61 points, with a deterministic ripple of 3e-3 R (about the examples' noise)
// and, for the full-outline case, the two halves apart; the Jacobian is taken at other parameters
// (alpha 3%), so the residuals are not small.
//
// The reference: central differences with steps of 1e-5 of max(|x|, 0.1), solves held to 1e-11
// V. Larger steps cross the kinks of |d| where the model curve passes a measured point: at 1e-4
// relative, columns differed by up to 0.7% (ES A) and 13% (NH G_s) with the node maps adapting
// and up to 0.5% on fixed nodes, growing as h^2; smaller ones meet the solves' tolerance. At this
// step the columns agree to 1.3e-6 to 7.4e-5 of their norm (measured), the worst being the
// reference's own noise (alpha, whose step is 1e-6); the test holds them to 1e-4.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "forward/presets.h"
#include "inverse/fit_layout.h"
#include "inverse/fit_residual.h"

namespace capfit {
namespace {

CapsuleSolverOptions TightFast() {
  CapsuleSolverOptions so;
  EXPECT_TRUE(ApplyPreset("fast", &so, nullptr));
  so.newton.velocity_tolerance = 1e-11;
  so.routes.cold_fallback = false;
  return so;
}

// Model profiles of Sk C = 1, alpha 4%, a/R 0.8 with a ripple; mu V = eps x 0.05 N/m.
MeasuredCapsule Rippled(bool full_outline) {
  MeasuredCapsule c;
  c.id = "rippled";
  c.size = 0.8;
  CapsuleSolver solver(TightFast());
  for (double eps : {0.03, 0.08}) {
    CapsuleParameters p;
    p.law = SkalakLaw{1.0};
    p.alpha = 0.04;
    p.size = 0.8;
    p.eps = eps;
    const CapsuleSolution s = solver.Solve(p);
    EXPECT_EQ(s.status, SolveStatus::kSteady) << s.message;
    MeasuredProfile m;
    m.name = "eps" + std::to_string(eps);
    m.eps = eps;
    m.mu_V = eps * 0.05;
    const Eigen::Matrix2Xd curve = CapsuleSolver::ProfileCurve(s, 61);
    m.points = curve;
    for (Eigen::Index j = 1; j + 1 < curve.cols(); ++j) m.points(1, j) += 3e-3 * std::sin(7.0 * j);
    if (full_outline) {
      m.samples.resize(2, 2 * curve.cols());
      m.samples << m.points, curve;
      for (Eigen::Index j = 1; j + 1 < curve.cols(); ++j)
        m.samples(1, curve.cols() + j) -= 2e-3 * std::cos(5.0 * j);
    }
    c.profiles.push_back(m);
  }
  return c;
}

void ExpectJacobianMatchesDifferences(const MeasuredCapsule& c, FitLaw law, bool shared_modulus) {
  FitOptions o;
  o.free_eps = !shared_modulus;
  MeasuredCapsule capsule = c;
  for (MeasuredProfile& m : capsule.profiles) (shared_modulus ? m.eps : m.mu_V) = std::nan("");
  const fit_internal::ParameterLayout L = fit_internal::MakeLayout(capsule, law, o);
  ASSERT_EQ(L.flow, shared_modulus ? fit_internal::FlowMode::kSharedModulus
                                   : fit_internal::FlowMode::kFreeEps);
  const fit_internal::HaltCheck halt;
  fit_internal::FitResidual residual(capsule, law, L, TightFast(), 3e-3, 1, &halt);
  std::vector<double> x;
  for (int k : L.free) x.push_back(L.specs[k].initial);
  x[0] = 0.03;
  if (shared_modulus) x.back() = 0.05;  // G_s: eps 0.03 and 0.08
  const int points = residual.points(), free = static_cast<int>(x.size());
  std::vector<double> r(points), jacobian(points * free);
  ASSERT_TRUE(residual.Evaluate(x.data(), r.data()));
  ASSERT_TRUE(residual.Jacobian(x.data(), jacobian.data()));
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
      jacobian.data(), points, free);
  for (int k = 0; k < free; ++k) {
    const double h = 1e-5 * std::max(std::abs(x[k]), 0.1);
    std::vector<double> plus = x, minus = x, r_plus(points), r_minus(points);
    plus[k] += h;
    minus[k] -= h;
    ASSERT_TRUE(residual.Evaluate(plus.data(), r_plus.data())) << L.names[L.free[k]];
    ASSERT_TRUE(residual.Evaluate(minus.data(), r_minus.data())) << L.names[L.free[k]];
    const Eigen::VectorXd fd = (Eigen::Map<const Eigen::VectorXd>(r_plus.data(), points) -
                                Eigen::Map<const Eigen::VectorXd>(r_minus.data(), points)) /
                               (2.0 * h);
    ASSERT_GT(fd.norm(), 0.0);
    EXPECT_LT((J.col(k) - fd).norm(), 1e-4 * fd.norm())
        << ToString(law) << " " << L.names[L.free[k]] << ": relative "
        << (J.col(k) - fd).norm() / fd.norm();
  }
}

TEST(FitJacobian, EveryLawWithEpsPerProfile) {
  const MeasuredCapsule c = Rippled(false);
  for (FitLaw law :
       {FitLaw::kSkalak, FitLaw::kMooneyRivlin, FitLaw::kEvansSkalak, FitLaw::kNeoHookean})
    ExpectJacobianMatchesDifferences(c, law, false);
}

TEST(FitJacobian, EveryLawWithASharedModulus) {
  const MeasuredCapsule c = Rippled(false);
  for (FitLaw law :
       {FitLaw::kSkalak, FitLaw::kMooneyRivlin, FitLaw::kEvansSkalak, FitLaw::kNeoHookean})
    ExpectJacobianMatchesDifferences(c, law, true);
}

// A full outline: the offset follows the averaged halves, the residuals are both halves' points.
TEST(FitJacobian, FullOutline) {
  ExpectJacobianMatchesDifferences(Rippled(true), FitLaw::kSkalak, true);
}

// A point not evaluated has no Jacobian (Ceres evaluates a point before it asks for one).
TEST(FitJacobian, OnlyAtAnEvaluatedPoint) {
  const MeasuredCapsule c = Rippled(false);
  FitOptions o;
  const fit_internal::ParameterLayout L = fit_internal::MakeLayout(c, FitLaw::kSkalak, o);
  const fit_internal::HaltCheck halt;
  fit_internal::FitResidual residual(c, FitLaw::kSkalak, L, TightFast(), 3e-3, 1, &halt);
  std::vector<double> x;
  for (int k : L.free) x.push_back(L.specs[k].initial);
  std::vector<double> jacobian(residual.points() * x.size());
  EXPECT_FALSE(residual.Jacobian(x.data(), jacobian.data()));
  EXPECT_EQ(residual.failed_jacobians(), 1);
}

}  // namespace
}  // namespace capfit
