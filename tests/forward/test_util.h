// Shared helpers for the forward tests: an adaptive reference quadrature (GSL QAGP, independent of
// the fixed rules under test) and a bordered single-layer Dirichlet solve on several boundaries.
#ifndef CAPFIT_TESTS_FORWARD_TEST_UTIL_H_
#define CAPFIT_TESTS_FORWARD_TEST_UTIL_H_

#include <gsl/gsl_integration.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <functional>
#include <vector>

#include "forward/boundary.h"
#include "forward/layer_assembly.h"
#include "forward/tube.h"

namespace capfit::testing {

// Adaptive integral of f over [points.front(), points.back()], singularities allowed at points.
inline double AdaptiveIntegral(const std::function<double(double)>& f, std::vector<double> points,
                               double epsrel = 1e-13) {
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(2000);
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<std::function<double(double)>*>(p))(x); };
  F.params = const_cast<std::function<double(double)>*>(&f);
  double result = 0.0, abserr = 0.0;
  gsl_integration_qagp(&F, points.data(), points.size(), 1e-15, epsrel, 2000, ws, &result, &abserr);
  gsl_integration_workspace_free(ws);
  return result;
}

// Solves sum_b -S[a <- b] f_b + lambda_a n_a = velocity_a on every boundary a, with the gauge
// integral f_a . n_a dS = 0 per boundary (each closed surface has the null vector n).
inline std::vector<Eigen::VectorXd> SolveDirichlet(const std::vector<const Boundary*>& bs,
                                                   const std::vector<Eigen::VectorXd>& velocity) {
  std::vector<int> offset{0};
  for (const Boundary* b : bs) offset.push_back(offset.back() + 2 * b->num_nodes());
  const int n = offset.back(), nb = static_cast<int>(bs.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + nb, n + nb);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + nb);
  for (int a = 0; a < nb; ++a) {
    const std::vector<Target> t = NodeTargets(*bs[a]);
    for (int b = 0; b < nb; ++b)
      A.block(offset[a], offset[b], offset[a + 1] - offset[a], offset[b + 1] - offset[b]) =
          -AssembleSingleLayer(t, *bs[b]);
    A.block(offset[a], n + a, offset[a + 1] - offset[a], 1) = NormalColumn(*bs[a]);
    A.block(n + a, offset[a], 1, offset[a + 1] - offset[a]) = NormalFluxRow(*bs[a]);
    rhs.segment(offset[a], offset[a + 1] - offset[a]) = velocity[a];
  }
  const Eigen::VectorXd sol = A.partialPivLu().solve(rhs);
  std::vector<Eigen::VectorXd> f;
  for (int a = 0; a < nb; ++a) f.push_back(sol.segment(offset[a], offset[a + 1] - offset[a]));
  return f;
}

// Nodal values (v, 0) stacked per node: a uniform axial velocity v.
inline Eigen::VectorXd UniformAxial(const Boundary& b, double v) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2 * b.num_nodes());
  for (int i = 0; i < b.num_nodes(); ++i) u[2 * i] = v;
  return u;
}

// Axial force: integral of f_x dS.
inline double AxialForce(const Boundary& b, const Eigen::VectorXd& f) {
  double s = 0.0;
  for (int i = 0; i < b.num_nodes(); ++i) s += b.node(i).weight * f[2 * i];
  return s;
}

}  // namespace capfit::testing

#endif  // CAPFIT_TESTS_FORWARD_TEST_UTIL_H_
