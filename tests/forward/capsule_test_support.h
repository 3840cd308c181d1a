// Shared by the capsule and critical-capillary tests (capsule_test.cc, capsule_extremes_test.cc,
// critical_test.cc, critical_extremes_test.cc): solver options at a given resolution, a Skalak
// C = 1 capsule, and a solve that must be steady. The quick cases and the slow ones (label slow,
// docs/testing.md) are in separate executables so that a CTest label selects whole binaries.
#ifndef CAPFIT_TESTS_FORWARD_CAPSULE_TEST_SUPPORT_H_
#define CAPFIT_TESTS_FORWARD_CAPSULE_TEST_SUPPORT_H_

#include <gtest/gtest.h>

#include "forward/capsule.h"
#include "forward/critical.h"

namespace capfit {
namespace test_support {

inline CapsuleSolverOptions Options(int n = 32, bool adapt_nodes = true) {
  CapsuleSolverOptions o;
  o.resolution.membrane_intervals = n;
  o.resolution.adapt_nodes = adapt_nodes;
  return o;
}

inline CapsuleParameters Capsule(const MembraneLaw& law, double alpha, double size, double eps) {
  CapsuleParameters p;
  p.law = law;
  p.alpha = alpha;
  p.size = size;
  p.eps = eps;
  return p;
}

inline CapsuleParameters Skalak(double alpha, double size, double eps) {
  return Capsule(SkalakLaw{1.0}, alpha, size, eps);
}

inline CapsuleSolution SolveSteady(const CapsuleParameters& p, int n = 32,
                                   bool adapt_nodes = true) {
  CapsuleSolver solver(Options(n, adapt_nodes));
  CapsuleSolution s = solver.Solve(p);
  EXPECT_EQ(s.status, SolveStatus::kSteady) << s.message;
  EXPECT_EQ(s.failure, SolveFailure::kNone);
  EXPECT_LT(s.volume_error, 1e-10);
  return s;
}

// The critical capillary number of a Skalak C = 1 capsule at N = n, which must be found.
inline CriticalResult FindCritical(double alpha, double size, int n) {
  const CriticalResult r = FindCriticalCapillary(Options(n), Skalak(alpha, size, 0.0));
  EXPECT_EQ(r.status, SolveStatus::kSteady) << r.message;
  return r;
}

}  // namespace test_support
}  // namespace capfit

#endif  // CAPFIT_TESTS_FORWARD_CAPSULE_TEST_SUPPORT_H_
