#include "inverse/distance_derivative.h"

#include <algorithm>
#include <cmath>

#include "inverse/profile_metrics.h"

namespace capfit {
namespace fit_internal {
namespace {

// The trapezoid weights of MeanSquareDistance (profile_metrics.cc): half the lengths of the
// segments on either side of each point.
Eigen::VectorXd TrapezoidWeights(const Eigen::Matrix2Xd& p) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(p.cols());
  for (Eigen::Index i = 0; i + 1 < p.cols(); ++i) {
    const double half = 0.5 * (p.col(i + 1) - p.col(i)).norm();
    w[i] += half;
    w[i + 1] += half;
  }
  return w;
}

constexpr double kMove = 1e-7;  // the differences' step, in R

// The distances of the points at the offset o, their rate d_o, and g and g_o there (header
// comment), w the trapezoid weights.
struct OffsetCondition {
  Eigen::VectorXd d, d_o;
  double g = 0.0, g_o = 0.0;
  OffsetCondition(const Eigen::Matrix2Xd& points, const Eigen::VectorXd& w,
                  const Eigen::Matrix2Xd& curve, double o)
      : d(PointDistances(points, curve, o)) {
    const Eigen::VectorXd right = PointDistances(points, curve, o + kMove);
    const Eigen::VectorXd left = PointDistances(points, curve, o - kMove);
    d_o = (right - left) / (2.0 * kMove);
    const Eigen::ArrayXd d_oo = (right - 2.0 * d + left) / (kMove * kMove);
    g = (w.array() * d.array() * d_o.array()).sum();
    g_o = (w.array() * (d_o.array().square() + d.array() * d_oo)).sum();
  }
};

}  // namespace

double OptimalOffset(const Eigen::Matrix2Xd& points, const Eigen::Matrix2Xd& curve, double offset) {
  const Eigen::VectorXd w = TrapezoidWeights(points);
  double o = offset;
  for (int k = 0; k < kOffsetIterations; ++k) {
    const OffsetCondition c(points, w, curve, o);
    if (!(c.g_o > 0.0)) return offset;
    const double step = -c.g / c.g_o;
    if (!(std::abs(step) < 1e-4)) return offset;  // not Brent's neighbourhood: keep it
    o += step;
    if (std::abs(step) < 1e-13) break;
  }
  return o;
}

Eigen::MatrixXd DistanceDerivatives(const Eigen::Matrix2Xd& points, const Eigen::Matrix2Xd& samples,
                                    const Eigen::Matrix2Xd& curve,
                                    const std::vector<Eigen::Matrix2Xd>& motions, double offset) {
  const auto at = [&](const Eigen::Matrix2Xd& from, const Eigen::Matrix2Xd& c, double o) {
    return PointDistances(from, c, offset + o);
  };
  // What does not depend on the motion: g_o, and the samples' distances' rate in the offset.
  const Eigen::VectorXd w = TrapezoidWeights(points);
  const OffsetCondition c(points, w, curve, offset);
  const Eigen::VectorXd r_o =
      (at(samples, curve, kMove) - at(samples, curve, -kMove)) / (2.0 * kMove);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(samples.cols(), motions.size());
  for (size_t k = 0; k < motions.size(); ++k) {
    const Eigen::Matrix2Xd& motion = motions[k];
    const double largest = motion.cwiseAbs().maxCoeff();
    if (!(largest > 0.0)) continue;
    const double h = kMove / largest, delta = kMove;
    const Eigen::Matrix2Xd ahead = curve + h * motion, behind = curve - h * motion;
    // The offset's motion, from the points.
    const Eigen::VectorXd d_t = (at(points, ahead, 0.0) - at(points, behind, 0.0)) / (2.0 * h);
    const Eigen::VectorXd d_ot = (at(points, ahead, delta) - at(points, ahead, -delta) -
                                  at(points, behind, delta) + at(points, behind, -delta)) /
                                 (4.0 * h * delta);
    const double g_t =
        (w.array() * (d_t.array() * c.d_o.array() + c.d.array() * d_ot.array())).sum();
    const double offset_rate = c.g_o != 0.0 ? -g_t / c.g_o : 0.0;
    // The samples' distances at that offset.
    const Eigen::VectorXd r_t = (at(samples, ahead, 0.0) - at(samples, behind, 0.0)) / (2.0 * h);
    out.col(k) = r_t + offset_rate * r_o;
  }
  return out;
}

}  // namespace fit_internal
}  // namespace capfit
