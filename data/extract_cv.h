// Copies between capfit's column-major Eigen images (data/image.h) and OpenCV's row-major
// single-channel float matrices, for the extraction kernels that call OpenCV (blur, threshold,
// contours, remap). Only the kernels' .cc files include it, so the kernels' headers stay
// OpenCV-free.
#ifndef CAPFIT_DATA_EXTRACT_CV_H_
#define CAPFIT_DATA_EXTRACT_CV_H_

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace capfit {

using RowMajorArrayXXf = Eigen::Array<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

inline cv::Mat ToMat(const Eigen::ArrayXXf& image) {
  cv::Mat out(static_cast<int>(image.rows()), static_cast<int>(image.cols()), CV_32F);
  Eigen::Map<RowMajorArrayXXf>(out.ptr<float>(), image.rows(), image.cols()) = image;
  return out;
}

// `mat` must be CV_32F with one channel.
inline Eigen::ArrayXXf FromMat(const cv::Mat& mat) {
  const cv::Mat contiguous = mat.isContinuous() ? mat : mat.clone();
  return Eigen::Map<const RowMajorArrayXXf>(contiguous.ptr<float>(), mat.rows, mat.cols);
}

}  // namespace capfit

#endif  // CAPFIT_DATA_EXTRACT_CV_H_
