#include "inverse/fit_minimum.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "inverse/fit_backends.h"

namespace capfit {
namespace fit_internal {
namespace {

std::string Point(const std::vector<double>& y) {
  std::string s = "(";
  char buf[32];
  for (size_t k = 0; k < y.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%s%.6g", k > 0 ? ", " : "", y[k]);
    s += buf;
  }
  return s + ")";
}

// 2 cost / (n - k), 1 when there are no more residuals than parameters.
double ResidualVariance(const Eigen::VectorXd& r, int k) {
  const Eigen::Index n = r.size();
  return n > k ? r.squaredNorm() / static_cast<double>(n - k) : 1.0;
}

}  // namespace

MinimumTest TestMinimum(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                        const std::vector<double>& x, const std::vector<double>& lower,
                        const std::vector<double>& upper, double variance_scale,
                        const CostAt& cost_at) {
  MinimumTest out;
  const Eigen::Index k = J.cols();
  const Eigen::VectorXd g = J.transpose() * r;
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < k; ++j) {
    const bool held = (x[j] <= lower[j] && g[j] > 0.0) || (x[j] >= upper[j] && g[j] < 0.0);
    if (!held) free.push_back(j);
  }
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(k);
  if (!free.empty()) {
    Eigen::MatrixXd JF(J.rows(), static_cast<Eigen::Index>(free.size()));
    for (size_t c = 0; c < free.size(); ++c) JF.col(c) = J.col(free[c]);
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(JF, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& s = svd.singularValues();
    Eigen::VectorXd inverse = Eigen::VectorXd::Zero(s.size());
    for (Eigen::Index i = 0, kept = KeptSingularValues(s); i < kept; ++i) inverse[i] = 1.0 / s[i];
    const Eigen::VectorXd dF =
        -svd.matrixV() * inverse.asDiagonal() * (svd.matrixU().transpose() * r);
    for (size_t c = 0; c < free.size(); ++c) delta[free[c]] = dF[c];
  }
  out.distance = std::sqrt((J * delta).squaredNorm() / variance_scale);
  char buf[160];
  if (!std::isfinite(out.distance)) {
    out.message = "the Gauss-Newton step at the final point is not finite";
    return out;
  }
  const auto stationary = [&](const char* why) {
    out.verdict = MinimumVerdict::kStationary;
    std::snprintf(buf, sizeof buf, "a minimum (its Gauss-Newton step %.2g standard errors long%s)",
                  out.distance, why);
    out.message = buf;
    return out;
  };
  if (out.distance <= kStationaryDistance) return stationary("");
  // The largest step along delta within the bounds.
  double t = 1.0;
  for (Eigen::Index j = 0; j < k; ++j) {
    if (x[j] + delta[j] > upper[j]) t = std::min(t, (upper[j] - x[j]) / delta[j]);
    if (x[j] + delta[j] < lower[j]) t = std::min(t, (lower[j] - x[j]) / delta[j]);
  }
  if (t * out.distance <= kStationaryDistance) return stationary(", leaving the bounds within one");
  const double cost = 0.5 * r.squaredNorm();
  bool failed = false;
  for (; t > 0.0 && t * out.distance > kStationaryDistance; t *= 0.5) {
    std::vector<double> y(x);
    for (Eigen::Index j = 0; j < k; ++j) y[j] = std::clamp(x[j] + t * delta[j], lower[j], upper[j]);
    double c = 0.0;
    EvaluationFailure why = EvaluationFailure::kNotConverged;
    if (cost_at(y, &c, &why)) {
      if (c < cost) {
        out.verdict = MinimumVerdict::kDescends;
        out.trial = y;
        out.trial_cost = c;
        std::snprintf(buf, sizeof buf,
                      "not a minimum: the cost falls from %.6g to %.6g along its Gauss-Newton "
                      "step (%.2g standard errors long) at ",
                      cost, c, out.distance);
        out.message = buf + Point(y);
        return out;
      }
      continue;
    }
    if (why == EvaluationFailure::kTimeLimit || why == EvaluationFailure::kWorkLimit ||
        why == EvaluationFailure::kStopped) {
      out.verdict = MinimumVerdict::kUndecided;
      out.failure = why;
      out.message = std::string("the test of the final point was cut short: ") + ToString(why);
      return out;
    }
    failed = true;
    out.trial = y;
    out.failure = why;
  }
  if (failed) {
    out.verdict = MinimumVerdict::kEdge;
    std::snprintf(buf, sizeof buf,
                  "the cost falls beyond the final point (its Gauss-Newton step is %.2g "
                  "standard errors long), where the forward solves fail (%s, nearest at ",
                  out.distance, ToString(out.failure));
    out.message = buf + Point(out.trial) + ")";
    return out;
  }
  return stationary(", the cost rising along it down to one");
}

MinimumTest TestMinimum(FitResidual* residual, const ParameterLayout& L,
                        const std::vector<double>& x, const std::vector<double>& r,
                        const Eigen::MatrixXd& J, double variance_scale) {
  std::vector<double> lower, upper;
  for (int k : L.free) {
    lower.push_back(L.specs[k].lower);
    upper.push_back(L.specs[k].upper);
  }
  std::vector<double> ry(r.size());
  const CostAt cost_at = [&](const std::vector<double>& y, double* cost,
                             EvaluationFailure* failure) {
    if (residual->Evaluate(y.data(), ry.data())) {
      *cost = 0.5 * Eigen::Map<const Eigen::VectorXd>(ry.data(), ry.size()).squaredNorm();
      return true;
    }
    *failure = residual->last_failure();
    return false;
  };
  return TestMinimum(J, Eigen::Map<const Eigen::VectorXd>(r.data(), r.size()), x, lower, upper,
                     variance_scale, cost_at);
}

double VarianceScale(const MeasuredCapsule& capsule, const Eigen::VectorXd& r, int k) {
  if (std::isfinite(capsule.sigma) && capsule.sigma > 0.0) return 1.0;
  return ResidualVariance(r, k);
}

double TestScale(const MeasuredCapsule& capsule, const Eigen::VectorXd& r, int k) {
  return std::max(VarianceScale(capsule, r, k), ResidualVariance(r, k));
}

}  // namespace fit_internal
}  // namespace capfit
