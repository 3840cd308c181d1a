// Complete elliptic integrals for the axisymmetric ring kernels, in the cancellation-free
// combinations the kernels need.
//
// With parameter m = k^2 and complementary parameter mc = 1 - m (passed separately, because near a
// ring mc is tiny and must be formed from the geometry, not as 1 - m):
//   K  = R_F(0, mc, 1),          E = K - m D,
//   D  = (K - E)/m = R_D(0, mc, 1)/3,   B = (E - mc K)/m = K - D,
//   DB = (D - B)/m = ((2 - m) K - 2 E)/m^2.
// Two implementations:
//  - EvaluateCompleteEllipticGsl: K and D from GSL's Carlson forms R_F, R_D (Carlson 1995,
//    Numer. Algorithms 10, 13), the reference;
//  - EvaluateCompleteElliptic (used by the kernels): for m >= kEllipticSeriesBelow, K and E by
//    the arithmetic-geometric mean (Abramowitz & Stegun 17.6) started from sqrt(mc); below, all
//    five from their Maclaurin series (A&S 17.3.11-12), which also avoid the cancellation of
//    (K - E)/m and ((2 - m)K - 2E)/m^2 near the axis. bench/bim_benchmark measured GSL's pair at
//    229 ns of a 241 ns kernel call; a test holds this version to GSL over 0 <= m < 1 (mc down
//    to 1e-16): K, E, D, B to 1e-14 and DB to 1e-13 relative. Below m = 0.1 both evaluations
//    take DB from the same series, which `SeriesMatchesClosedFormInOverlap` checks against the
//    closed form on 0.05 <= m <= 0.3.
// DB has no GSL form; EvaluateCompleteEllipticGsl sums its series below kEllipticSeriesBelow too.
//
// EvaluateCompleteElliptics is EvaluateCompleteElliptic for many parameters at once (the far-field
// samples of a layer assembly): the AGM runs on whole arrays, until every entry has converged, so
// that it vectorises; entries below kEllipticSeriesBelow are gathered and their series summed on
// arrays too. A converged AGM step changes nothing at double precision, so the entries agree with
// the one-at-a-time values to round-off (a few ulp; a test holds them to 1e-14 relative).
#ifndef CAPFIT_FORWARD_ELLIPTIC_H_
#define CAPFIT_FORWARD_ELLIPTIC_H_

#include <Eigen/Core>

namespace capfit {

struct CompleteElliptic {
  double K, E, D, B, DB;
};

// Below this parameter DB is summed from its series (truncation < 1e-17 there).
inline constexpr double kEllipticSeriesBelow = 0.1;

// Requires 0 <= m < 1, mc = 1 - m > 0. Thread safe.
CompleteElliptic EvaluateCompleteElliptic(double m, double mc);
CompleteElliptic EvaluateCompleteEllipticGsl(double m, double mc);

struct CompleteElliptics {
  Eigen::ArrayXd K, E, D, B, DB;
};

// Entry by entry as EvaluateCompleteElliptic(m[i], mc[i]); *out's arrays are resized to m.size()
// (reusing their storage when the size is unchanged).
void EvaluateCompleteElliptics(const Eigen::ArrayXd& m, const Eigen::ArrayXd& mc,
                               CompleteElliptics* out);

// DB from the series only (any m < 0.5); exposed for the test that compares both branches.
double EllipticDBSeries(double m);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_ELLIPTIC_H_
