#include "forward/ring_kernel.h"

#include <cmath>

#include "forward/elliptic.h"

namespace capfit {
namespace {

// The geometry both kernels share: xh = x - x0, ds = sigma - sigma0, dd = xh^2 + ds^2,
// rho^2 = dd + 4 sigma sigma0, m = 4 sigma sigma0/rho^2 and mc = dd/rho^2 (formed from dd, not
// as 1 - m, so that it keeps its digits near the ring).
struct RingGeometry {
  RingGeometry(const Eigen::Vector2d& field, const Eigen::Vector2d& source)
      : xh(source.x() - field.x()), s(source.y()), s0(field.y()), ds(s - s0),
        dd(xh * xh + ds * ds), rho2(dd + 4.0 * s * s0), rho(std::sqrt(rho2)),
        m(4.0 * s * s0 / rho2), mc(dd / rho2) {}
  double xh, s, s0, ds, dd, rho2, rho, m, mc;
};

}  // namespace

Eigen::Matrix2d RingStokeslet(const Eigen::Vector2d& field, const Eigen::Vector2d& source) {
  const RingGeometry g(field, source);
  const double xh = g.xh, s = g.s, s0 = g.s0, ds = g.ds, dd = g.dd, rho2 = g.rho2;
  const CompleteElliptic el = EvaluateCompleteElliptic(g.m, g.mc);
  const double w = ds * ds / dd;
  const double c = 4.0 * s / g.rho;
  const double e_dd = ds * el.E / dd;
  Eigen::Matrix2d M;
  M(0, 0) = c * (el.K + (1.0 - w) * el.E);
  M(0, 1) = c * xh * (e_dd + 2.0 * s0 * el.D / rho2);
  M(1, 0) = c * xh * (e_dd - 2.0 * s * el.D / rho2);
  M(1, 1) = c * (4.0 * s * s0 / rho2) * ((2.0 - w) * el.DB - (1.0 - w) * el.D);
  return M;
}

void EvaluateRingStokeslets(const Eigen::Vector2d& field, const RingSources& sources,
                            RingStokeslets* out) {
  const double x0 = field.x(), s0 = field.y();
  const Eigen::ArrayXd& s = sources.sigma;
  const Eigen::ArrayXd xh = sources.x - x0, ds = s - s0, dd = xh.square() + ds.square();
  const Eigen::ArrayXd rho2 = dd + 4.0 * s0 * s, m = 4.0 * s0 * s / rho2;
  EvaluateCompleteElliptics(m, dd / rho2, &out->elliptic);
  const CompleteElliptics& el = out->elliptic;
  // The expressions of RingStokeslet, with c = 4 sigma/rho times the weight.
  const Eigen::ArrayXd w = ds.square() / dd, c = 4.0 * s * sources.weight / rho2.sqrt();
  const Eigen::ArrayXd e_dd = ds * el.E / dd;
  out->xx = c * (el.K + (1.0 - w) * el.E);
  out->xs = c * xh * (e_dd + 2.0 * s0 * el.D / rho2);
  out->sx = c * xh * (e_dd - 2.0 * s * el.D / rho2);
  out->ss = c * m * ((2.0 - w) * el.DB - (1.0 - w) * el.D);
}

Eigen::Vector2d DiscDoubleLayer(const Eigen::Vector2d& field, const Eigen::Vector2d& source) {
  // In the plane of the disc the kernel vanishes identically (also at the field point itself).
  if (source.x() == field.x()) return Eigen::Vector2d::Zero();
  const RingGeometry g(field, source);
  const double xh = g.xh, s = g.s, s0 = g.s0, m = g.m, mc = g.mc, rho2 = g.rho2;
  const CompleteElliptic el = EvaluateCompleteElliptic(m, mc);
  // int_0^pi/2 dtheta/Delta^5 and int sin^2(theta)/Delta^5, Delta = sqrt(1 - m sin^2 theta).
  const double j5 = (2.0 * (2.0 - m) * el.E - mc * el.K) / (3.0 * mc * mc);
  const double s5 = (2.0 / 3.0) * (el.E / (mc * mc) - el.D / (2.0 * mc));
  const double scale = 4.0 / (rho2 * rho2 * g.rho);
  const double a5 = scale * j5;
  const double c5 = scale * (2.0 * s5 - j5);
  return Eigen::Vector2d(-6.0 * s * xh * xh * xh * a5, -6.0 * s * xh * xh * (s * c5 - s0 * a5));
}

}  // namespace capfit
