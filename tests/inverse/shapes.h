// Analytic meridian curves for the profile tests. The family
//   x(t) = A cos t - g sin^2 t,  r(t) = B sin t,  t in [0, pi]  (front pole t = 0)
// is a spheroid for g = 0 (a sphere for A = B) and a parachute for g > A/2: dx/dt =
// -sin t (A + 2 g cos t) changes sign at cos t* = -A/(2g), so x is not monotone along the
// contour and the rear pole sits in a dimple. Exact properties:
//   V = pi int_0^pi r^2 |dx/dt|-signed = pi B^2 int sin^3 t (A + 2 g cos t) dt = 4/3 pi A B^2
//     (the g term integrates to zero: int sin^3 t cos t dt = 0 on [0, pi]);
//   Lfr = 2A, Ly = 2B, Lx = A - x(t*) = A + g + A^2/(4g) (g > A/2), else 2A;
//   Cr = (A - 2g)/B^2: near t = pi, x + A = (A/2 - g) u^2 + O(u^4), r = B u + O(u^3), so
//     x + A = (A/2 - g) r^2/B^2 + O(r^4) and the curvature is 2 (A/2 - g)/B^2.
#ifndef CAPFIT_TESTS_INVERSE_SHAPES_H_
#define CAPFIT_TESTS_INVERSE_SHAPES_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "forward/capsule.h"

namespace capfit {
namespace test {

struct Meridian {
  double A = 0.8, B = 0.8, g = 0.0;

  Eigen::Vector2d At(double t) const {
    return {A * std::cos(t) - g * std::pow(std::sin(t), 2), B * std::sin(t)};
  }
  double Volume() const { return 4.0 / 3.0 * M_PI * A * B * B; }
  double Lx() const { return g > A / 2 ? A + g + A * A / (4 * g) : 2 * A; }
  double Cr() const { return (A - 2 * g) / (B * B); }
  // n intervals uniform in t, front pole first.
  Eigen::Matrix2Xd Profile(int n) const {
    Eigen::Matrix2Xd p(2, n + 1);
    for (int i = 0; i <= n; ++i) p.col(i) = At(M_PI * i / n);
    p(1, n) = 0.0;  // the rear pole exactly on the axis (sin(pi) is 1.2e-16 in doubles)
    return p;
  }
  // The poles and the n mid-points (i + 1/2) pi/n: sampled between Profile(n)'s points.
  Eigen::Matrix2Xd Interleaved(int n) const {
    Eigen::Matrix2Xd p(2, n + 2);
    p.col(0) = At(0.0);
    for (int i = 0; i < n; ++i) p.col(i + 1) = At(M_PI * (i + 0.5) / n);
    p.col(n + 1) = Eigen::Vector2d(At(M_PI).x(), 0.0);
    return p;
  }
};

inline Meridian Sphere(double a) { return {a, a, 0.0}; }
// Parachute: rear pole at x = -0.4 inside a rim reaching x = -0.757, Cr = -1.78; its full
// outline is not star-shaped about its centroid.
inline Meridian Parachute() { return {0.4, 0.75, 0.7}; }
// Deeper cup (rim at x = -0.83, pole at -0.3, Cr = -2.31): not even the half-profile is
// star-shaped about its centroid.
inline Meridian Cup() { return {0.3, 0.75, 0.8}; }

inline Eigen::Matrix2Xd Shuffled(const Eigen::Matrix2Xd& p, unsigned seed) {
  std::vector<int> order(p.cols());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::Matrix2Xd out(2, p.cols());
  for (int k = 0; k < p.cols(); ++k) out.col(k) = p.col(order[k]);
  return out;
}

// A closed outline: the upper half front to rear, then the mirrored lower half rear to front,
// leaving out the lower half's poles where they repeat the upper half's.
inline Eigen::Matrix2Xd FullOutline(const Eigen::Matrix2Xd& upper, const Eigen::Matrix2Xd& lower) {
  const Eigen::Index n = upper.cols(), m = lower.cols();
  std::vector<Eigen::Vector2d> v;
  for (Eigen::Index k = 0; k < n; ++k) v.push_back(upper.col(k));
  for (Eigen::Index k = m - 1; k >= 0; --k) {
    const bool repeated_pole = (k == 0 && lower.col(0) == upper.col(0)) ||
                               (k == m - 1 && lower.col(m - 1) == upper.col(n - 1));
    if (!repeated_pole) v.emplace_back(lower(0, k), -lower(1, k));
  }
  Eigen::Matrix2Xd out(2, v.size());
  for (size_t k = 0; k < v.size(); ++k) out.col(k) = v[k];
  return out;
}

inline Eigen::Matrix2Xd Reversed(const Eigen::Matrix2Xd& p) { return p.rowwise().reverse(); }

// The forward solver's Skalak capsules (C = 1, alpha 0.025, a/R 0.8, N = 32) at eps 0.02 (convex
// rear) and 0.06 (parachute, x not monotone along the meridian); the callers check the status.
inline std::vector<CapsuleSolution> ForwardSolverShapes() {
  CapsuleSolverOptions o;
  o.resolution.membrane_intervals = 32;
  CapsuleSolver solver(o);
  CapsuleParameters p;
  p.law = SkalakLaw{1.0};
  p.alpha = 0.025;
  p.size = 0.8;
  std::vector<CapsuleSolution> out;
  for (double eps : {0.02, 0.06}) {
    p.eps = eps;
    out.push_back(solver.Solve(p));
  }
  return out;
}

}  // namespace test
}  // namespace capfit

#endif  // CAPFIT_TESTS_INVERSE_SHAPES_H_
