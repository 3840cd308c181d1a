#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <vector>

#include "forward/capsule_impl.h"
#include "forward/gsl_errors.h"
#include "forward/rigid_sphere.h"

namespace capfit {

namespace {

// Maximises f over [lo, hi] from a bracketing guess (GSL Brent on -f); the guess itself if the
// maximum is at an end.
double Maximise(const std::function<double(double)>& f, double lo, double guess, double hi) {
  if (!(lo < guess && guess < hi && f(guess) > f(lo) && f(guess) > f(hi))) return guess;
  SilenceGslErrors();
  gsl_function F;
  F.function = [](double x, void* p) {
    return -(*static_cast<const std::function<double(double)>*>(p))(x);
  };
  F.params = const_cast<std::function<double(double)>*>(&f);
  gsl_min_fminimizer* s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  if (gsl_min_fminimizer_set(s, &F, guess, lo, hi) != GSL_SUCCESS) {
    gsl_min_fminimizer_free(s);
    return guess;
  }
  for (int it = 0; it < 100; ++it) {
    gsl_min_fminimizer_iterate(s);
    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(s), gsl_min_fminimizer_x_upper(s), 1e-12,
                              0.0) == GSL_SUCCESS)
      break;
  }
  const double x = gsl_min_fminimizer_x_minimum(s);
  gsl_min_fminimizer_free(s);
  return x;
}

// Largest value of f(theta) on [0, pi]: dense samples, then Brent around the best one.
double MaxOver(const std::function<double(double)>& f, int n) {
  const int samples = 8 * n;
  int best = 0;
  double fbest = -1e300;
  for (int k = 0; k <= samples; ++k) {
    const double v = f(M_PI * k / samples);
    if (v > fbest) {
      fbest = v;
      best = k;
    }
  }
  const double h = M_PI / samples;
  const double t =
      Maximise(f, std::max(0.0, (best - 1) * h), best * h, std::min(M_PI, (best + 1) * h));
  return std::max(fbest, f(t));
}

}  // namespace

// Every number a steady solution reports is finite: a NaN that passed the residual check (in a
// descriptor's maximisation, say) must not become a result.
bool capsule_internal::FiniteSolution(const CapsuleSolution& s) {
  const double v[] = {
      s.U,  s.dp,  s.dp_reciprocal, s.Lx,    s.Ly,          s.Lfr,          s.Lm,      s.Cf,
      s.Cr, s.T1f, s.T1r,           s.T1max, s.lambda1_max, s.volume_error, s.residual};
  return s.nodes.allFinite() &&
         std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); });
}

void CapsuleSolver::Impl::Describe(const Problem& pr, const Eigen::VectorXd& Z, double eps,
                                   const Evaluation& ev, CapsuleSolution* out) const {
  const int n = this->n();
  const Eigen::Matrix2Xd X = NodesOf(Z);
  const MembraneBoundary m(X, sp);
  const MembraneState& s = ev.membrane;
  out->nodes = X;
  out->map = sp.map();
  out->membrane = s;
  out->U = Z[shape_unknowns()];
  out->eps = eps;
  out->Lx = MaxOver([&](double t) { return m.At(t).x.x(); }, n) +
            MaxOver([&](double t) { return -m.At(t).x.x(); }, n);
  out->Ly = 2.0 * MaxOver([&](double t) { return m.At(t).x.y(); }, n);
  out->Lfr = X(0, 0) - X(0, n);
  out->Cf = s.C1[0];
  out->Cr = s.C1[n];
  out->T1f = s.T1[0];
  out->T1r = s.T1[n];
  const Eigen::VectorXd cT1 = sp.Coefficients(s.T1, Parity::kEven);
  const Eigen::VectorXd cL1 = sp.Coefficients(s.lambda1, Parity::kEven);
  out->T1max =
      MaxOver([&](double t) { return MeridianSpectral::Evaluate(cT1, Parity::kEven, t, 0); }, n);
  out->lambda1_max =
      MaxOver([&](double t) { return MeridianSpectral::Evaluate(cL1, Parity::kEven, t, 0); }, n);
  // Lm: the closed meridian (both halves), 2 int |X'| dtheta; the reciprocal identity's
  // integral of u_P . f dS with the nodal values interpolated by the even cardinal functions.
  double half_length = 0.0, reciprocal = 0.0;
  std::vector<double> even(n + 1), odd(n + 1);
  Eigen::VectorXd power(n + 1);  // u_P . f at the nodes, f = -load/eps the fluid traction
  for (int j = 0; j <= n; ++j)
    power[j] = -PoiseuilleVelocity(X.col(j)).dot(ev.load.segment<2>(2 * j)) / eps;
  m.ForEachQuadraturePoint([&](double t, const CurvePoint& p, double w) {
    half_length += p.dx.norm() * w;
    m.Cardinal(t, even.data(), odd.data());
    double g = 0.0;
    for (int j = 0; j <= n; ++j) g += even[j] * power[j];
    reciprocal += 2.0 * M_PI * p.x.y() * g * p.dx.norm() * w;
  });
  out->Lm = 2.0 * half_length;
  out->dp_reciprocal = reciprocal / M_PI;
  out->dp = ContainerPressureDrop(state.container->container(), ev.response * (-ev.load / eps));
  out->volume_error = std::abs(ev.volume / pr.V0 - 1.0);
  out->residual = ev.velocity_residual;
}

CapsuleSolution CapsuleSolver::Impl::Sphere(const Problem& pr) {
  // eps = 0: an infinitely stiff membrane keeps the inflated sphere and moves as a rigid sphere.
  CapsuleSolution out;
  RigidSphereOptions ro;
  ro.size = std::min(pr.p.size, 0.999);
  ro.tube = options.tube;
  ro.quadrature = options.quadrature;
  ro.sphere_elements = std::max(8, n() / 4);
  const RigidSphereResult r = SolveRigidSphereInTube(ro);
  const Eigen::Matrix2Xd X = SphereNodes(pr.p.size, sp);
  MembraneState s;
  std::string error;
  if (r.status != SolveStatus::kSteady || pr.p.size >= 1.0 ||
      !ComputeMembraneState(X, pr.model, sp, &s, &error)) {
    if (pr.p.size >= 1.0)
      Fail(&out, {SolveFailure::kOutOfBounds, ""},
           "eps = 0 with a/R = 1: the sphere touches the wall");
    else
      Fail(&out, {SolveFailure::kSingular, ""},
           r.status != SolveStatus::kSteady ? "rigid sphere: " + r.message : error);
    return out;
  }
  // Descriptors from the computed membrane state and geometry (the tests compare them with the
  // sphere's closed forms).
  const int n = this->n();
  const MembraneBoundary m(X, sp);
  out.status = SolveStatus::kSteady;
  out.failure = SolveFailure::kNone;
  out.message = "eps = 0: the inflated sphere, moving as a rigid sphere";
  out.nodes = X;
  out.membrane = s;
  out.U = r.U;
  out.dp = r.dp;
  out.dp_reciprocal = r.dp_reciprocal;
  out.Lx = out.Lfr = X(0, 0) - X(0, n);
  out.Ly = 2.0 * X.row(1).maxCoeff();
  out.Lm = 2.0 * pr.p.size * M_PI;  // the circle's perimeter; the series reproduce it exactly
  out.Cf = s.C1[0];
  out.Cr = s.C1[n];
  out.T1f = s.T1[0];
  out.T1r = s.T1[n];
  out.T1max = s.T1.maxCoeff();
  out.lambda1_max = s.lambda1.maxCoeff();
  out.volume_error = std::abs(m.Volume() / pr.V0 - 1.0);
  return out;
}

Eigen::Matrix2Xd CapsuleSolver::ProfileCurve(const CapsuleSolution& s, int points) {
  const int n = static_cast<int>(s.nodes.cols()) - 1;
  const MembraneBoundary m(s.nodes, MeridianSpectral(n, s.map));
  Eigen::Matrix2Xd curve(2, points);
  for (int k = 0; k < points; ++k) curve.col(k) = m.At(M_PI * k / (points - 1)).x;
  curve(1, 0) = curve(1, points - 1) = 0.0;
  return curve;
}

}  // namespace capfit
