#include "forward/elliptic.h"

#include "forward/gsl_errors.h"

#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_ellint.h>

#include <array>
#include <cmath>
#include <vector>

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

namespace {
const Series& SeriesCoefficients() {
  static const Series series = MakeSeries();
  return series;
}
const std::array<double, kSeriesTerms>& DBCoefficients() {
  static const std::array<double, kSeriesTerms> b = MakeDBSeries();
  return b;
}
}  // namespace

double EllipticDBSeries(double m) { return Horner(DBCoefficients(), m); }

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

namespace {
CompleteElliptic SeriesElliptic(double m) {
  const Series& series = SeriesCoefficients();
  CompleteElliptic r;
  r.K = Horner(series.K, m);
  r.E = Horner(series.E, m);
  r.D = Horner(series.D, m);
  r.B = r.K - r.D;
  r.DB = EllipticDBSeries(m);
  return r;
}
}  // namespace

CompleteElliptic EvaluateCompleteElliptic(double m, double mc) {
  if (m < kEllipticSeriesBelow) return SeriesElliptic(m);
  CompleteElliptic r;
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

void EvaluateCompleteElliptics(const Eigen::ArrayXd& m, const Eigen::ArrayXd& mc,
                               CompleteElliptics* out) {
  const Eigen::Index n = m.size();
  // The AGM of EvaluateCompleteElliptic on all entries; an entry that has converged takes further
  // steps unchanged (c is then zero or an ulp of a, whose square vanishes against 1).
  Eigen::ArrayXd a = Eigen::ArrayXd::Ones(n), b = mc.sqrt(), sum = 0.5 * m, c(n), an(n);
  double power = 0.5;
  bool last = false;
  for (int it = 0; it < 40; ++it) {
    c = 0.5 * (a - b);
    power *= 2.0;
    sum += power * c.square();
    an = 0.5 * (a + b);
    b = (a * b).sqrt();
    a = an;
    if (last) break;
    last = (c.abs() <= 1e-9 * a).all();
  }
  out->K = M_PI_2 / a;
  out->E = out->K * (1.0 - sum);
  out->D = (out->K - out->E) / m;
  out->B = out->K - out->D;
  out->DB = (out->D - out->B) / m;
  // The entries near the axis from the series, gathered so that the sums run on arrays too.
  std::vector<Eigen::Index> near;
  for (Eigen::Index i = 0; i < n; ++i)
    if (m[i] < kEllipticSeriesBelow) near.push_back(i);
  if (near.empty()) return;
  const Series& series = SeriesCoefficients();
  const Eigen::Index k = static_cast<Eigen::Index>(near.size());
  Eigen::ArrayXd x(k);
  for (Eigen::Index i = 0; i < k; ++i) x[i] = m[near[i]];
  Eigen::ArrayXd K(k), E(k), D(k), DB(k);
  const auto horner = [&x](const std::array<double, kSeriesTerms>& coefficients,
                           Eigen::ArrayXd* sum) {
    sum->setConstant(coefficients[kSeriesTerms - 1]);
    for (int i = kSeriesTerms - 2; i >= 0; --i) {
      *sum *= x;
      *sum += coefficients[i];
    }
  };
  horner(series.K, &K);
  horner(series.E, &E);
  horner(series.D, &D);
  horner(DBCoefficients(), &DB);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index j = near[i];
    out->K[j] = K[i];
    out->E[j] = E[i];
    out->D[j] = D[i];
    out->B[j] = K[i] - D[i];
    out->DB[j] = DB[i];
  }
}

}  // namespace capfit
