#include "data/extract_line_centre.h"

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "data/extract_cv.h"

namespace capfit {

Eigen::ArrayXXf SampleAlong(const Eigen::ArrayXXf& darkness, const Eigen::Matrix2Xd& points,
                            const Eigen::Matrix2Xd& directions, double half_length, double step) {
  const int n = static_cast<int>(points.cols());
  const int m = static_cast<int>(std::lround(2 * half_length / step)) + 1;
  const cv::Mat image = ToMat(darkness);
  cv::Mat map_x(n, m, CV_32F), map_y(n, m, CV_32F);
  for (int k = 0; k < n; ++k) {
    for (int s = 0; s < m; ++s) {
      const double t = -half_length + s * step;
      // cv::remap addresses pixel centres at integer coordinates: capfit's centres are at +1/2.
      map_x.at<float>(k, s) = static_cast<float>(points(0, k) + t * directions(0, k) - 0.5);
      map_y.at<float>(k, s) = static_cast<float>(points(1, k) + t * directions(1, k) - 0.5);
    }
  }
  cv::Mat sampled;
  cv::remap(image, sampled, map_x, map_y, cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar(0));
  return FromMat(sampled);
}

LineCentre FindLineCentre(const Eigen::Ref<const Eigen::ArrayXf>& samples, double half_length,
                          double step, double min_peak) {
  LineCentre c;
  const int m = static_cast<int>(samples.size());
  Eigen::Index best = 0;
  c.peak = samples.maxCoeff(&best);
  if (best == 0 || best == m - 1 || !(c.peak > min_peak)) return c;
  const float half = 0.5f * static_cast<float>(c.peak);
  int lo = static_cast<int>(best), hi = static_cast<int>(best);
  while (lo > 0 && samples(lo - 1) >= half) --lo;
  while (hi < m - 1 && samples(hi + 1) >= half) ++hi;
  if (lo == 0 || hi == m - 1 || hi - lo < 2) return c;  // the line is cut off or unresolved
  // Least squares d = a u^2 + b u + e in u = t - t_best (well conditioned near the vertex).
  Eigen::MatrixXd design(hi - lo + 1, 3);
  Eigen::VectorXd value(hi - lo + 1);
  for (int s = lo; s <= hi; ++s) {
    const double u = (s - best) * step;
    design.row(s - lo) << u * u, u, 1.0;
    value(s - lo) = samples(s);
  }
  const Eigen::Vector3d abc = design.colPivHouseholderQr().solve(value);
  if (!(abc(0) < 0)) return c;
  const double u0 = -abc(1) / (2 * abc(0));
  if (std::abs(u0) > (hi - lo) * step / 2) return c;  // the vertex must lie within the window
  c.offset = -half_length + best * step + u0;
  c.found = true;
  return c;
}

}  // namespace capfit
