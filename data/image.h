// A grey image as capfit's image kernels take it (data/capsule_image.h renders one, data/image_io.h
// reads and writes them, the extraction in capfit extract measures one): intensities as floats in
// [0, 1] of the file's full scale, whatever its bit depth, colour averaged to grey. Pixel (i, j) is
// row i (image y, down) and column j (image x, right); its centre is at x = j + 1/2, y = i + 1/2 in
// pixel units, the convention of the profile files (docs/formats.md).
#ifndef CAPFIT_DATA_IMAGE_H_
#define CAPFIT_DATA_IMAGE_H_

#include <Eigen/Core>

namespace capfit {

struct GreyImage {
  Eigen::ArrayXXf value;  // rows x columns, in [0, 1] of full scale
  int bits = 8;           // the bit depth it was read with or is to be written with: 8 or 16

  int rows() const { return static_cast<int>(value.rows()); }
  int cols() const { return static_cast<int>(value.cols()); }
};

}  // namespace capfit

#endif  // CAPFIT_DATA_IMAGE_H_
