
// The parameter sensitivities of a steady solution (CapsuleSolver::Sensitivity, implicit function
// theorem) against central differences of steady solves at p +- h, started from the solution and
// held to a velocity tolerance of 1e-11 V on the same (uniform) nodes: each law, in tension and
// with a compressed rear (where the stability check's sensitivity is reused), in alpha, the law
// parameter and eps.
//
// The reference's error: O(h^2) truncation and the solves' tolerance over 2h, for h relative to the
// parameter, for the derivatives by GMRES (in tension) and by the stability check's measured
// shape sensitivity (compressed). On the compressed shape the truncation dominates: 1.2e-6, 1.1e-5,
// 1e-4 and 1.1e-3 of the largest node derivative at h = 3e-4, 1e-3, 3e-3 and 1e-2. In tension the
// tolerance does: dU/dC of Sk is off by 3.5e-5 at h = 1e-4. At h = 3e-4 (measured) the nodes'
// derivatives agree to 2e-7 to 1.3e-6 of their largest component and U's to 8e-8 to 7e-6 relative;
// the test holds them to 1e-5 and 2e-5.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "forward/capsule.h"
#include "tests/forward/capsule_test_support.h"

namespace capfit {
namespace {

using test_support::Capsule;

CapsuleSolverOptions Tight() {
  CapsuleSolverOptions o = test_support::Options(32, /*adapt_nodes=*/false);
  o.newton.velocity_tolerance = 1e-11;
  return o;
}

CapsuleParameters MovedBy(CapsuleParameters p, ModelParameter k, double h) {
  if (k == ModelParameter::kAlpha) p.alpha += h;
  if (k == ModelParameter::kEps) p.eps += h;
  if (k == ModelParameter::kLawParameter)
    p.law = WithLawParameter(p.law, LawParameter(p.law) + h);
  return p;
}

// `evaluations`: the operator evaluations the derivatives may take. By default fewer than measuring
// the shape sensitivity (2 M = 42 at N = 32): GMRES took 22 to 24 for the three parameters.
void ExpectDerivativesMatchDifferences(const CapsuleParameters& p,
                                       const std::vector<ModelParameter>& which,
                                       int evaluations = 2 * (2 * 32 / 3) - 1) {
  CapsuleSolver solver(Tight());
  const CapsuleSolution s = solver.Solve(p);
  ASSERT_EQ(s.status, SolveStatus::kSteady) << s.message;
  const CapsuleSensitivity d = solver.Sensitivity(s, which);
  EXPECT_LE(d.operator_evaluations, evaluations);
  ASSERT_TRUE(d.ok) << d.message;
  ASSERT_EQ(d.nodes.size(), which.size());
  for (size_t k = 0; k < which.size(); ++k) {
    const double value = which[k] == ModelParameter::kAlpha ? p.alpha
                         : which[k] == ModelParameter::kEps ? p.eps
                                                            : LawParameter(p.law);
    const double h = 3e-4 * std::max(std::abs(value), 0.01);
    const CapsuleSolution plus = solver.Solve(MovedBy(p, which[k], h), s);
    const CapsuleSolution minus = solver.Solve(MovedBy(p, which[k], -h), s);
    ASSERT_EQ(plus.status, SolveStatus::kSteady) << plus.message;
    ASSERT_EQ(minus.status, SolveStatus::kSteady) << minus.message;
    const Eigen::Matrix2Xd fd = (plus.nodes - minus.nodes) / (2.0 * h);
    const double scale = fd.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    EXPECT_LT((d.nodes[k] - fd).cwiseAbs().maxCoeff(), 1e-5 * scale)
        << "parameter " << static_cast<int>(which[k]);
    const double fd_U = (plus.U - minus.U) / (2.0 * h);
    EXPECT_NEAR(d.U[k], fd_U, 2e-5 * std::abs(fd_U) + 1e-9);
  }
}

const std::vector<ModelParameter> kAll = {ModelParameter::kAlpha, ModelParameter::kLawParameter,
                                          ModelParameter::kEps};

TEST(CapsuleSensitivity, SkalakInTension) {
  ExpectDerivativesMatchDifferences(Capsule(SkalakLaw{1.0}, 0.05, 0.8, 0.1), kAll);
}

TEST(CapsuleSensitivity, MooneyRivlinInTension) {
  ExpectDerivativesMatchDifferences(Capsule(MooneyRivlinLaw{0.5}, 0.05, 0.8, 0.05), kAll);
}

TEST(CapsuleSensitivity, EvansSkalakInTension) {
  ExpectDerivativesMatchDifferences(Capsule(EvansSkalakLaw{3.0}, 0.05, 0.8, 0.1), kAll);
}

// A compressive tension at the rear (ES A = 2.35, alpha 2.5%, a/R 0.83, eps 0.0286, stable:
// capsule_test.cc, StabilityCheckReusesANearbySensitivity): the stability check measured the
// shape sensitivity at the solution itself, and the derivatives take it, at the cost of one
// operator evaluation.
TEST(CapsuleSensitivity, CompressedRearReusesTheStabilityCheck) {
  ExpectDerivativesMatchDifferences(Capsule(EvansSkalakLaw{2.35}, 0.025, 0.83, 0.0286), kAll, 1);
}

TEST(CapsuleSensitivity, RefusesASolutionThatIsNotSteady) {
  CapsuleSolver solver(Tight());
  const CapsuleSensitivity d = solver.Sensitivity(CapsuleSolution{}, kAll);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.failure, SolveFailure::kInvalidInput);
}

}  // namespace
}  // namespace capfit
