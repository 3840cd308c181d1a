// Complete elliptic integrals for the axisymmetric ring kernels, in the cancellation-free
// combinations the kernels need.
//
// With parameter m = k^2 and complementary parameter mc = 1 - m (passed separately, because near a
// ring mc is tiny and must be formed from the geometry, not as 1 - m):
//   K  = R_F(0, mc, 1),          E = K - m D,
//   D  = (K - E)/m = R_D(0, mc, 1)/3,   B = (E - mc K)/m = K - D,
//   DB = (D - B)/m = ((2 - m) K - 2 E)/m^2.
// K, E, D and B come from GSL's Carlson forms (Carlson 1995, Numer. Algorithms 10, 13). DB is not a
// GSL function: its closed form loses all digits as m -> 0 (field or source ring near the axis), so
// below kSeriesBelow it is summed from its Maclaurin series, whose coefficients follow from those of
// K and E (Abramowitz & Stegun 17.3.11-12). A test holds both branches to each other and to GSL.
#ifndef CAPFIT_FORWARD_ELLIPTIC_H_
#define CAPFIT_FORWARD_ELLIPTIC_H_

namespace capfit {

struct CompleteElliptic {
  double K, E, D, B, DB;
};

// Below this parameter DB is summed from its series (truncation < 1e-17 there).
inline constexpr double kEllipticSeriesBelow = 0.1;

// Requires 0 <= m < 1, mc = 1 - m > 0. Thread safe.
CompleteElliptic EvaluateCompleteElliptic(double m, double mc);

// DB from the series only (any m < 0.5); exposed for the test that compares both branches.
double EllipticDBSeries(double m);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_ELLIPTIC_H_
