#include "forward/elliptic.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_ellint.h>

#include <array>

namespace capfit {
namespace {

constexpr int kSeriesTerms = 26;

// DB = ((2-m)K - 2E)/m^2 = (pi/2) sum_{n>=2} b_n m^(n-2) with a_n = ((2n-1)!!/(2n)!!)^2 the
// coefficients of (2/pi)K, a_n/(1-2n) those of (2/pi)E, hence b_n = 4 n a_n/(2n-1) - a_(n-1).
std::array<double, kSeriesTerms> MakeDBSeries() {
  std::array<double, kSeriesTerms> b{};
  double a_prev = 0.25;  // a_1
  for (int n = 2; n < kSeriesTerms + 2; ++n) {
    const double ratio = (2.0 * n - 1.0) / (2.0 * n);
    const double a_n = a_prev * ratio * ratio;
    b[n - 2] = M_PI_2 * (4.0 * n * a_n / (2.0 * n - 1.0) - a_prev);
    a_prev = a_n;
  }
  return b;
}

// GSL's default handler aborts the process; capfit validates its inputs and never wants that.
bool DisableGslAbort() {
  gsl_set_error_handler_off();
  return true;
}

}  // namespace

double EllipticDBSeries(double m) {
  static const std::array<double, kSeriesTerms> b = MakeDBSeries();
  double sum = 0.0;
  for (int i = kSeriesTerms - 1; i >= 0; --i) sum = sum * m + b[i];
  return sum;
}

CompleteElliptic EvaluateCompleteElliptic(double m, double mc) {
  static const bool gsl_quiet = DisableGslAbort();
  (void)gsl_quiet;
  CompleteElliptic r;
  r.K = gsl_sf_ellint_RF(0.0, mc, 1.0, GSL_PREC_DOUBLE);
  r.D = gsl_sf_ellint_RD(0.0, mc, 1.0, GSL_PREC_DOUBLE) / 3.0;
  r.E = r.K - m * r.D;
  r.B = r.K - r.D;
  r.DB = m < kEllipticSeriesBelow ? EllipticDBSeries(m) : (r.D - r.B) / m;
  return r;
}

}  // namespace capfit
