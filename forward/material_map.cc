#include "forward/material_map.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "forward/gsl_errors.h"

namespace capfit {
namespace {

// (1 - q)^2 times the continuous antiderivative of 1/(1 - 2 q cos t + q^2) (header comment).
double KernelIntegral(double t, double q) {
  const double k = (1.0 + q) / (1.0 - q);
  const double a =
      0.5 * t + std::atan((k - 1.0) * std::sin(t) / ((k + 1.0) + (1.0 - k) * std::cos(t)));
  return (1.0 - q) * (1.0 - q) * 2.0 / (1.0 - q * q) * a;
}

double Kernel(double t, double q) {
  return (1.0 - q) * (1.0 - q) / (1.0 - 2.0 * q * std::cos(t) + q * q);
}

// Root of f on [lo, hi] (f(lo) <= 0 <= f(hi), f increasing) by GSL Brent.
double Root(const std::function<double(double)>& f, double lo, double hi) {
  if (f(lo) >= 0.0) return lo;
  if (f(hi) <= 0.0) return hi;
  SilenceGslErrors();
  gsl_function F;
  F.function = [](double x, void* p) {
    return (*static_cast<const std::function<double(double)>*>(p))(x);
  };
  F.params = const_cast<std::function<double(double)>*>(&f);
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, lo, hi);
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(s);
    x = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-15,
                               0.0) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(s);
  return x;
}

// 1/(peak of P_q(phi - c) + P_q(phi + c) at phi = c), and the mean of P over a period.
double Normalisation(double c, double q) { return 1.0 / (1.0 + Kernel(2.0 * c, q)); }
double MeanOfP(double c, double q) { return 2.0 * (1.0 - q) / (1.0 + q) * Normalisation(c, q); }

}  // namespace

bool MaterialMap::IsValid(std::string* error) const {
  const char* what = nullptr;
  if (!(strength >= 0.0 && strength < 1.0))
    what = "material map strength must be in [0, 1)";
  else if (!(center >= 0.0 && center <= M_PI))
    what = "material map center must be in [0, pi]";
  else if (!(width > 0.0 && width < 1.0))
    what = "material map width must be in (0, 1)";
  // P can exceed its value at phi_c slightly when phi_c is near a pole (the two kernels merge).
  for (int k = 0; !what && k <= 256; ++k)
    if (!(MaterialAngleRate(M_PI * k / 256) > 0.0)) what = "material map is not monotone";
  if (what && error) *error = what;
  return what == nullptr;
}

double MaterialMap::MaterialAngleRate(double phi) const {
  if (IsIdentity()) return 1.0;
  const double q = 1.0 - width;
  const double P = (Kernel(phi - center, q) + Kernel(phi + center, q)) * Normalisation(center, q);
  return (1.0 - strength * P) / (1.0 - strength * MeanOfP(center, q));
}

double MaterialMap::MaterialAngle(double phi) const {
  if (IsIdentity()) return phi;
  const double q = 1.0 - width;
  const double integral = (KernelIntegral(phi - center, q) - KernelIntegral(-center, q) +
                           KernelIntegral(phi + center, q) - KernelIntegral(center, q)) *
                          Normalisation(center, q);
  return (phi - strength * integral) / (1.0 - strength * MeanOfP(center, q));
}

double MaterialMap::SpectralAngle(double theta) const {
  if (IsIdentity()) return theta;
  return Root([&](double phi) { return MaterialAngle(phi) - theta; }, 0.0, M_PI);
}

MaterialMap MaterialMap::ClusteredAt(double theta_c, double strength, double width) {
  MaterialMap map{strength, 0.0, width};
  if (map.IsIdentity()) return map;
  // g depends on phi_c; find the phi_c whose image is theta_c (g(phi_c; phi_c) is increasing).
  map.center = Root(
      [&](double c) {
        MaterialMap m{strength, c, width};
        return m.MaterialAngle(c) - theta_c;
      },
      0.0, M_PI);
  return map;
}

}  // namespace capfit
