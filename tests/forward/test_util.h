// Shared helper for the forward tests: an adaptive reference quadrature (GSL QAGP), independent of
// the fixed rules under test.
#ifndef CAPFIT_TESTS_FORWARD_TEST_UTIL_H_
#define CAPFIT_TESTS_FORWARD_TEST_UTIL_H_

#include <gsl/gsl_integration.h>

#include <functional>

#include "forward/gsl_errors.h"
#include <vector>


namespace capfit::testing {

// Adaptive integral of f over [points.front(), points.back()], singularities allowed at points.
inline double AdaptiveIntegral(const std::function<double(double)>& f, std::vector<double> points,
                               double epsrel = 1e-13) {
  SilenceGslErrors();  // a round-off warning of QAGP must not abort the test binary
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(2000);
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<std::function<double(double)>*>(p))(x); };
  F.params = const_cast<std::function<double(double)>*>(&f);
  double result = 0.0, abserr = 0.0;
  gsl_integration_qagp(&F, points.data(), points.size(), 1e-15, epsrel, 2000, ws, &result, &abserr);
  gsl_integration_workspace_free(ws);
  return result;
}

}  // namespace capfit::testing

#endif  // CAPFIT_TESTS_FORWARD_TEST_UTIL_H_
