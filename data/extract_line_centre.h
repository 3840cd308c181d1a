// The sub-pixel centre of a dark line, shared by the tube-wall and outline kernels of capfit
// extract. A darkness image (positive where the image is darker than its background, zero far
// from any line) is sampled along given directions by OpenCV's bicubic interpolation
// (cv::remap), and the line's centre along each direction is the vertex of a least-squares
// parabola through the samples around the darkness maximum whose darkness is at least half of
// it. Choosing the samples by value rather than by a window of fixed width makes the window
// symmetric about the true centre of a symmetric line profile (a blurred line of any width), so
// the vertex is not pulled towards the sample grid. Coordinates follow data/image.h: pixel (i, j)
// has its centre at x = j + 1/2, y = i + 1/2.
#ifndef CAPFIT_DATA_EXTRACT_LINE_CENTRE_H_
#define CAPFIT_DATA_EXTRACT_LINE_CENTRE_H_

#include <Eigen/Core>

namespace capfit {

// Samples of `darkness` along the segments p_k + t n_k, t = -half_length + m step for
// m = 0 .. 2 half_length/step: row k holds point k's samples. Points are in pixel units (x, y);
// samples outside the image are 0.
Eigen::ArrayXXf SampleAlong(const Eigen::ArrayXXf& darkness, const Eigen::Matrix2Xd& points,
                            const Eigen::Matrix2Xd& directions, double half_length, double step);

struct LineCentre {
  bool found = false;  // a maximum inside the samples (not at an end) above min_peak
  double offset = 0;   // t of the centre
  double peak = 0;     // darkness at the maximum sample
};

// The line centre along one row of SampleAlong's samples (first sample at t = -half_length).
LineCentre FindLineCentre(const Eigen::Ref<const Eigen::ArrayXf>& samples, double half_length,
                          double step, double min_peak);

}  // namespace capfit

#endif  // CAPFIT_DATA_EXTRACT_LINE_CENTRE_H_
