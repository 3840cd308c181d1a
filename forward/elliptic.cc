#include "forward/elliptic.h"

#include "forward/gsl_errors.h"

#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_ellint.h>

#include <array>
#include <cmath>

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


// Maclaurin coefficients (divided by pi/2): a_n of K, a_n/(1 - 2n) of E, 2n a_n/(2n - 1) of D
// (shifted by one power of m).
struct Series {
  std::array<double, kSeriesTerms> K, E, D;
};
Series MakeSeries() {
  Series s{};
  double a = 1.0;
  for (int n = 0; n < kSeriesTerms; ++n) {
    if (n > 0) a *= ((2.0 * n - 1.0) / (2.0 * n)) * ((2.0 * n - 1.0) / (2.0 * n));
    s.K[n] = M_PI_2 * a;
    s.E[n] = M_PI_2 * a / (1.0 - 2.0 * n);
  }
  a = 1.0;
  for (int n = 1; n <= kSeriesTerms; ++n) {
    a *= ((2.0 * n - 1.0) / (2.0 * n)) * ((2.0 * n - 1.0) / (2.0 * n));
    s.D[n - 1] = M_PI_2 * a * 2.0 * n / (2.0 * n - 1.0);
  }
  return s;
}

double Horner(const std::array<double, kSeriesTerms>& c, double m) {
  double sum = 0.0;
  for (int i = kSeriesTerms - 1; i >= 0; --i) sum = sum * m + c[i];
  return sum;
}

}  // namespace

double EllipticDBSeries(double m) {
  static const std::array<double, kSeriesTerms> b = MakeDBSeries();
  double sum = 0.0;
  for (int i = kSeriesTerms - 1; i >= 0; --i) sum = sum * m + b[i];
  return sum;
}

CompleteElliptic EvaluateCompleteEllipticGsl(double m, double mc) {
  SilenceGslErrors();
  CompleteElliptic r;
  r.K = gsl_sf_ellint_RF(0.0, mc, 1.0, GSL_PREC_DOUBLE);
  r.D = gsl_sf_ellint_RD(0.0, mc, 1.0, GSL_PREC_DOUBLE) / 3.0;
  r.E = r.K - m * r.D;
  r.B = r.K - r.D;
  r.DB = m < kEllipticSeriesBelow ? EllipticDBSeries(m) : (r.D - r.B) / m;
  return r;
}

CompleteElliptic EvaluateCompleteElliptic(double m, double mc) {
  CompleteElliptic r;
  if (m < kEllipticSeriesBelow) {
    static const Series series = MakeSeries();
    r.K = Horner(series.K, m);
    r.E = Horner(series.E, m);
    r.D = Horner(series.D, m);
    r.B = r.K - r.D;
    r.DB = EllipticDBSeries(m);
    return r;
  }
  // AGM from (1, sqrt(mc)): K = pi/(2 a_inf), E = K (1 - sum_n 2^(n-1) c_n^2), c_0^2 = m.
  double a = 1.0, b = std::sqrt(mc), sum = 0.5 * m, power = 0.5;
  // Quadratic convergence: once |c| <= 1e-9 a, one more step brings it below 1e-18 a (a test of
  // |c| against the round-off level itself could fail forever when a and b settle an ulp apart).
  bool last = false;
  for (int it = 0; it < 40; ++it) {
    const double c = 0.5 * (a - b);
    power *= 2.0;
    sum += power * c * c;
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
    if (last) break;
    last = std::abs(c) <= 1e-9 * a;
  }
  r.K = M_PI_2 / a;
  r.E = r.K * (1.0 - sum);
  r.D = (r.K - r.E) / m;
  r.B = r.K - r.D;
  r.DB = (r.D - r.B) / m;
  return r;
}

}  // namespace capfit
