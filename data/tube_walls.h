// The tube's two walls in an image of the tube (capfit extract, docs/images.md): two parallel,
// roughly horizontal dark lines. Method: the darkness of each column against its median (the
// bright tube interior) is averaged along the rows, and its two strongest maxima at least
// min_separation_px apart are the walls' first rows. In every column, the wall's sub-pixel centre
// is then the line centre of data/extract_line_centre.h (bicubic samples along y, a parabola
// through the samples above half the maximum) within search_half_width_px of the first row, then
// within refine_half_width_px of a first line fit. Each wall is fitted as a straight line by
// least squares, dropping columns more than outlier_sigmas robust standard deviations (1.4826
// MAD) off the line (a capsule crossing the wall's search band, dirt, a scratch), and the two
// slopes must agree; the final fit gives both walls one slope. The tilt is that slope's angle,
// the radius half the walls' perpendicular distance and the axis their mid-line, with standard
// errors from the line fit's residuals (independent columns assumed). ToTubeFrame rotates image
// points by minus the tilt about the axis point at the reference column, so that in the tube
// frame the axis is the horizontal line y = axis_px.
#ifndef CAPFIT_DATA_TUBE_WALLS_H_
#define CAPFIT_DATA_TUBE_WALLS_H_

#include <Eigen/Core>
#include <string>

namespace capfit {

struct TubeWallOptions {
  double min_separation_px = 20;       // between the two walls' lines
  double min_contrast = 0.02;          // the walls' darkness in the row average, full scale
  double search_half_width_px = 12;    // first pass about the row average's maximum
  double refine_half_width_px = 6;     // second pass about the first line fit
  double step_px = 0.25;               // sample spacing along each column
  double outlier_sigmas = 4;           // columns farther off the line are dropped
  double min_column_fraction = 0.5;    // of the image's columns, per wall, after the outliers
  double max_slope_difference = 0.01;  // between the walls' own fits (0.57 degrees)
  bool IsValid(std::string* error) const;
};

enum class TubeWallStatus {
  kOk,
  kInvalidOptions,
  kEmptyImage,     // fewer than 8 rows or columns
  kNoTube,         // not two dark lines of min_contrast min_separation_px apart
  kTooFewColumns,  // a wall found in fewer than min_column_fraction of the columns
  kNotParallel,    // the two lines' slopes differ by more than max_slope_difference
};
const char* ToString(TubeWallStatus status);  // "ok", "invalid_options", "empty_image", ...

struct WallLine {
  double y = 0;  // at the reference column, px
  double y_error = 0;
  double slope = 0;  // dy/dx of its own fit
  double rms = 0;    // of the columns' residuals, px
  int columns = 0;   // used in the fit
};

struct TubeWalls {
  TubeWallStatus status = TubeWallStatus::kOk;
  std::string message;  // empty when ok
  double x_ref = 0;     // the reference column's x (the image's centre), px
  WallLine walls[2];    // the upper (smaller y) and the lower wall
  double tilt = 0;      // the axis's angle to the image's x axis, radians (y down: clockwise)
  double tilt_error = 0;
  double radius_px = 0;  // half the walls' perpendicular distance
  double radius_error_px = 0;
  double axis_px = 0;  // y of the axis at x_ref
  double axis_error_px = 0;
  bool measured = false;  // found in the image (false: given)

  bool ok() const { return status == TubeWallStatus::kOk; }
  std::string BriefReport() const;
  // An image point (x, y) in the tube frame: rotated by -tilt about (x_ref, axis_px).
  Eigen::Vector2d ToTubeFrame(const Eigen::Vector2d& p) const;
  Eigen::Matrix2Xd ToTubeFrame(const Eigen::Matrix2Xd& points) const;
};

// Finds the walls in `image` (grey values, dark walls on a brighter tube).
TubeWalls FindTubeWalls(const Eigen::ArrayXXf& image, const TubeWallOptions& options = {});

// A tube given by its radius and axis (flags): level, without uncertainty.
TubeWalls GivenTube(double radius_px, double axis_px);

}  // namespace capfit

#endif  // CAPFIT_DATA_TUBE_WALLS_H_
