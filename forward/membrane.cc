#include "forward/membrane.h"

#include <cmath>
#include <cstdio>

namespace capfit {

bool MembraneModel::IsValid(std::string* error) const {
  if (!IsValidLaw(law, error)) return false;
  if (!(std::isfinite(a0) && a0 > 0.0)) {
    if (error) *error = "unstressed radius a0 must be > 0";
    return false;
  }
  if (!(std::isfinite(bending) && bending >= 0.0)) {
    if (error) *error = "bending modulus B must be >= 0";
    return false;
  }
  return true;
}

Eigen::Matrix2Xd SphereNodes(double a, const MeridianSpectral& spectral) {
  return SpheroidNodes(a, a, spectral);
}

Eigen::Matrix2Xd SpheroidNodes(double a, double b, const MeridianSpectral& spectral) {
  const Eigen::VectorXd& t = spectral.material_angle();
  const double c = a * a * a / (b * b);
  Eigen::Matrix2Xd X(2, t.size());
  for (int i = 0; i < t.size(); ++i) X.col(i) = Eigen::Vector2d(c * std::cos(t[i]), b * std::sin(t[i]));
  X(1, 0) = X(1, t.size() - 1) = 0.0;
  return X;
}

namespace {

bool Fail(std::string* error, const char* what, int node) {
  if (error) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "membrane node %d: %s", node, what);
    *error = buf;
  }
  return false;
}

bool CheckNodes(const Eigen::Matrix2Xd& X, int n, std::string* error, MembraneFailure* failure) {
  *failure = MembraneFailure::kDegenerate;
  if (X.cols() != n + 1) {
    if (error) *error = "membrane: number of nodes does not match the spectral transform";
    return false;
  }
  const double scale = X.cwiseAbs().maxCoeff();
  for (int i = 0; i <= n; ++i)
    if (!X.col(i).allFinite()) {
      *failure = MembraneFailure::kNonFinite;
      return Fail(error, "position is not finite", i);
    }
  if (!(scale > 0.0)) return Fail(error, "all nodes at the origin", 0);
  for (int i : {0, n})
    if (std::abs(X(1, i)) > 1e-12 * scale) return Fail(error, "pole is not on the axis (r != 0)", i);
  for (int i = 1; i < n; ++i)
    if (!(X(1, i) > 0.0)) return Fail(error, "interior node on or beyond the axis (r <= 0)", i);
  for (int i = 0; i < n; ++i)
    if ((X.col(i + 1) - X.col(i)).norm() <= 1e-10 * scale)
      return Fail(error, "coincides with the next node", i);
  return true;
}

}  // namespace

bool ComputeMembraneState(const Eigen::Matrix2Xd& X, const MembraneModel& model,
                          const MeridianSpectral& sp, MembraneState* s, std::string* error,
                          MembraneFailure* failure) {
  MembraneFailure ignored;
  if (!failure) failure = &ignored;
  const int n = sp.intervals();
  *failure = MembraneFailure::kInvalidModel;
  if (!model.IsValid(error) || !CheckNodes(X, n, error, failure)) return false;
  *failure = MembraneFailure::kDegenerate;
  const Eigen::VectorXd x = X.row(0).transpose(), r = X.row(1).transpose();
  const Eigen::VectorXd& theta = sp.material_angle();
  // phi-derivatives of the geometry (phi the spectral angle; d theta/d phi = g').
  const Eigen::VectorXd xt = sp.Derivative(x, Parity::kEven, 1);
  const Eigen::VectorXd xtt = sp.Derivative(x, Parity::kEven, 2);
  const Eigen::VectorXd rt = sp.Derivative(r, Parity::kOdd, 1);
  const Eigen::VectorXd rtt = sp.Derivative(r, Parity::kOdd, 2);
  const Eigen::VectorXd J = (xt.array().square() + rt.array().square()).sqrt();  // ds/dphi

  const int m = n + 1;
  s->lambda1 = J.cwiseQuotient(sp.material_angle_rate()) / model.a0;  // ds/dxi, xi = a0 theta
  s->lambda2.resize(m);
  s->C1.resize(m);
  s->C2.resize(m);
  s->T1.resize(m);
  s->T2.resize(m);
  s->tangent.resize(2, m);
  s->normal.resize(2, m);
  Eigen::VectorXd rs_over_r(m);  // (1/r) dr/ds, 0 at the poles where it multiplies O(theta^2)
  for (int i = 0; i < m; ++i) {
    if (!(J[i] > 1e-12 * model.a0)) return Fail(error, "vanishing stretch (degenerate spacing)", i);
    const bool pole = (i == 0 || i == n);
    s->tangent.col(i) = Eigen::Vector2d(xt[i], rt[i]) / J[i];
    s->normal.col(i) = Eigen::Vector2d(rt[i], -xt[i]) / J[i];
    s->C1[i] = (rtt[i] * xt[i] - xtt[i] * rt[i]) / (J[i] * J[i] * J[i]);
    s->lambda2[i] = pole ? s->lambda1[i] : r[i] / (model.a0 * std::sin(theta[i]));
    s->C2[i] = pole ? s->C1[i] : s->normal(1, i) / r[i];
    rs_over_r[i] = pole ? 0.0 : rt[i] / (J[i] * r[i]);
    const PrincipalTensions t = Tensions(model.law, s->lambda1[i], s->lambda2[i]);
    s->T1[i] = t.T1;
    s->T2[i] = t.T2;
  }
  const Eigen::VectorXd dT1ds = sp.Derivative(s->T1, Parity::kEven, 1).cwiseQuotient(J);
  s->load_tangential = dT1ds + rs_over_r.cwiseProduct(s->T1 - s->T2);
  s->load_normal = -(s->C1.cwiseProduct(s->T1) + s->C2.cwiseProduct(s->T2));

  s->m1 = Eigen::VectorXd::Zero(m);
  s->m2 = Eigen::VectorXd::Zero(m);
  if (model.bending > 0.0) {
    const double nu = BendingPoisson(model.law), c0 = 1.0 / model.a0;
    const Eigen::ArrayXd k1 = s->lambda1.array() * s->C1.array() - c0;
    const Eigen::ArrayXd k2 = s->lambda2.array() * s->C2.array() - c0;
    s->m1 = (model.bending * (k1 + nu * k2) / s->lambda2.array()).matrix();
    s->m2 = (model.bending * (k2 + nu * k1) / s->lambda1.array()).matrix();
    // Q = (r_s/r)(m2 - m1) - dm1/ds: odd, zero at the poles.
    const Eigen::VectorXd dm1ds = sp.Derivative(s->m1, Parity::kEven, 1).cwiseQuotient(J);
    Eigen::VectorXd Q = rs_over_r.cwiseProduct(s->m2 - s->m1) - dm1ds;
    Q[0] = Q[n] = 0.0;
    const Eigen::VectorXd dQds = sp.Derivative(Q, Parity::kOdd, 1).cwiseQuotient(J);
    // (1/r) d(rQ)/ds = dQ/ds + (r_s/r) Q, which tends to 2 dQ/ds at the poles.
    Eigen::VectorXd div = dQds + rs_over_r.cwiseProduct(Q);
    div[0] = 2.0 * dQds[0];
    div[n] = 2.0 * dQds[n];
    s->load_tangential -= s->C1.cwiseProduct(Q);
    s->load_normal -= div;
  }
  s->load.resize(2, m);
  for (int i = 0; i < m; ++i)
    s->load.col(i) = s->load_tangential[i] * s->tangent.col(i) + s->load_normal[i] * s->normal.col(i);
  *failure = MembraneFailure::kNonFinite;
  for (int i = 0; i < m; ++i)
    if (!s->load.col(i).allFinite()) return Fail(error, "load is not finite", i);
  *failure = MembraneFailure::kNone;
  return true;
}

}  // namespace capfit
