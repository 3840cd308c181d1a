#include "data/tube_walls.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "data/extract_line_centre.h"
#include "data/extract_util.h"

namespace capfit {
namespace {

using extract_internal::Format;
using extract_internal::Median;

// Columns' wall positions and which of them the line fit keeps.
struct WallPoints {
  std::vector<double> x, y;
  std::vector<bool> used;
};

struct LineFit {
  double c = 0, s = 0;  // y = c + s (x - x_ref)
  double rms = 0;
  int n = 0;
};

LineFit FitLine(const WallPoints& w, double x_ref) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < w.x.size(); ++k) {
    if (!w.used[k]) continue;
    const double u = w.x[k] - x_ref;
    n += 1;
    sx += u;
    sy += w.y[k];
    sxx += u * u;
    sxy += u * w.y[k];
  }
  LineFit f;
  f.n = static_cast<int>(n);
  if (n < 2) return f;
  const double det = n * sxx - sx * sx;
  f.s = det > 0 ? (n * sxy - sx * sy) / det : 0.0;
  f.c = (sy - f.s * sx) / n;
  double rss = 0;
  for (std::size_t k = 0; k < w.x.size(); ++k)
    if (w.used[k]) rss += std::pow(w.y[k] - f.c - f.s * (w.x[k] - x_ref), 2);
  f.rms = std::sqrt(rss / n);
  return f;
}

// Least squares with the outliers (beyond outlier_sigmas robust sigmas) dropped, repeatedly.
LineFit RobustLine(WallPoints* w, double x_ref, double outlier_sigmas) {
  LineFit f = FitLine(*w, x_ref);
  for (int iteration = 0; iteration < 5 && f.n >= 2; ++iteration) {
    std::vector<double> residual;
    for (std::size_t k = 0; k < w->x.size(); ++k)
      if (w->used[k]) residual.push_back(std::abs(w->y[k] - f.c - f.s * (w->x[k] - x_ref)));
    // A floor of 0.01 px: noise-free positions would otherwise drop their rounding errors.
    const double limit = outlier_sigmas * std::max(1.4826 * Median(residual), 0.01);
    bool changed = false;
    for (std::size_t k = 0; k < w->x.size(); ++k) {
      const bool keep = std::abs(w->y[k] - f.c - f.s * (w->x[k] - x_ref)) <= limit;
      if (keep != w->used[k]) changed = true;
      w->used[k] = keep;
    }
    f = FitLine(*w, x_ref);
    if (!changed) break;
  }
  return f;
}

// Each column's wall centre within half_width of the line y = c + s (x - x_ref).
WallPoints ColumnCentres(const Eigen::ArrayXXf& darkness, double x_ref, double c, double s,
                         double half_width, const TubeWallOptions& o, double min_peak) {
  const int cols = static_cast<int>(darkness.cols());
  Eigen::Matrix2Xd points(2, cols), directions(2, cols);
  for (int j = 0; j < cols; ++j) {
    points.col(j) << j + 0.5, c + s * (j + 0.5 - x_ref);
    directions.col(j) << 0.0, 1.0;
  }
  const Eigen::ArrayXXf samples = SampleAlong(darkness, points, directions, half_width, o.step_px);
  WallPoints w;
  for (int j = 0; j < cols; ++j) {
    const LineCentre centre =
        FindLineCentre(samples.row(j).transpose(), half_width, o.step_px, min_peak);
    if (!centre.found) continue;
    w.x.push_back(points(0, j));
    w.y.push_back(points(1, j) + centre.offset);
    w.used.push_back(true);
  }
  return w;
}

}  // namespace

const char* ToString(TubeWallStatus status) {
  switch (status) {
    case TubeWallStatus::kOk:
      return "ok";
    case TubeWallStatus::kInvalidOptions:
      return "invalid_options";
    case TubeWallStatus::kEmptyImage:
      return "empty_image";
    case TubeWallStatus::kNoTube:
      return "no_tube";
    case TubeWallStatus::kTooFewColumns:
      return "too_few_columns";
    case TubeWallStatus::kNotParallel:
      return "not_parallel";
  }
  return "unknown";
}

bool TubeWallOptions::IsValid(std::string* error) const {
  if (!(min_separation_px >= 4) || !(min_contrast > 0) || !(step_px > 0 && step_px <= 0.5) ||
      !(refine_half_width_px >= 4 * step_px) || !(search_half_width_px >= refine_half_width_px) ||
      !(outlier_sigmas > 0) || !(min_column_fraction > 0 && min_column_fraction <= 1) ||
      !(max_slope_difference > 0)) {
    *error =
        "tube wall options: expected min_separation_px >= 4, min_contrast > 0, step_px in "
        "(0, 0.5], search_half_width_px >= refine_half_width_px >= 4 step_px, outlier_sigmas > "
        "0, min_column_fraction in (0, 1], max_slope_difference > 0";
    return false;
  }
  return true;
}

std::string TubeWalls::BriefReport() const {
  if (!ok()) return std::string(ToString(status)) + ": " + message;
  if (!measured) return Format("given: R %.6g px, axis y = %.6g px, level", radius_px, axis_px);
  return Format("R %.4f +- %.4f px, axis y = %.4f +- %.4f px", radius_px, radius_error_px, axis_px,
                axis_error_px) +
         Format(" (at x = %.1f px), tilt %.4f +- %.4f deg", x_ref, tilt * 180 / M_PI,
                tilt_error * 180 / M_PI) +
         Format("; wall rms %.3f and %.3f px over %.0f and %.0f columns", walls[0].rms,
                walls[1].rms, walls[0].columns, walls[1].columns);
}

Eigen::Vector2d TubeWalls::ToTubeFrame(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d origin(x_ref, axis_px);
  return origin + Eigen::Rotation2Dd(-tilt) * (p - origin);
}

Eigen::Matrix2Xd TubeWalls::ToTubeFrame(const Eigen::Matrix2Xd& points) const {
  const Eigen::Vector2d origin(x_ref, axis_px);
  return (Eigen::Rotation2Dd(-tilt).toRotationMatrix() * (points.colwise() - origin)).colwise() +
         origin;
}

TubeWalls GivenTube(double radius_px, double axis_px) {
  TubeWalls t;
  t.radius_px = radius_px;
  t.axis_px = axis_px;
  t.walls[0].y = axis_px - radius_px;
  t.walls[1].y = axis_px + radius_px;
  return t;
}

TubeWalls FindTubeWalls(const Eigen::ArrayXXf& image, const TubeWallOptions& options) {
  TubeWalls t;
  auto fail = [&t](TubeWallStatus status, const std::string& message) {
    t.status = status;
    t.message = message;
    return t;
  };
  if (std::string error; !options.IsValid(&error))
    return fail(TubeWallStatus::kInvalidOptions, error);
  const int rows = static_cast<int>(image.rows()), cols = static_cast<int>(image.cols());
  if (rows < 8 || cols < 8)
    return fail(TubeWallStatus::kEmptyImage,
                Format("image of %.0f x %.0f px: expected at least 8 x 8 px", cols, rows));
  t.x_ref = cols / 2.0;
  t.measured = true;
  // Darkness against each column's median: the tube's bright interior and outside.
  Eigen::ArrayXXf darkness(rows, cols);
  std::vector<float> column(rows);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) column[i] = image(i, j);
    std::nth_element(column.begin(), column.begin() + rows / 2, column.end());
    darkness.col(j) = column[rows / 2] - image.col(j);
  }
  const Eigen::ArrayXf profile = darkness.rowwise().mean();
  int first[2] = {-1, -1};
  for (int i = 0; i < rows; ++i)
    if (first[0] < 0 || profile(i) > profile(first[0])) first[0] = i;
  for (int i = 0; i < rows; ++i)
    if (std::abs(i - first[0]) >= options.min_separation_px &&
        (first[1] < 0 || profile(i) > profile(first[1])))
      first[1] = i;
  if (first[1] < 0 || profile(first[1]) < options.min_contrast)
    return fail(
        TubeWallStatus::kNoTube,
        Format("no tube: expected two dark straight lines along the image (the walls), "
               "at least %g px apart, darker than their columns by %g of full scale; "
               "the darkest rows are y = %.0f and %.0f px",
               options.min_separation_px, options.min_contrast, first[0] + 0.5, first[1] + 0.5) +
            Format(" (darkness %.3g and %.3g); give --tube-radius-px and --axis-px",
                   profile(first[0]), first[1] < 0 ? 0.0 : profile(first[1])));
  if (first[0] > first[1]) std::swap(first[0], first[1]);

  WallPoints points[2];
  LineFit own[2];
  for (int k = 0; k < 2; ++k) {
    const double min_peak = 0.5 * profile(first[k]);
    points[k] = ColumnCentres(darkness, t.x_ref, first[k] + 0.5, 0.0, options.search_half_width_px,
                              options, min_peak);
    LineFit f = RobustLine(&points[k], t.x_ref, options.outlier_sigmas);
    if (f.n >= 2) {
      points[k] = ColumnCentres(darkness, t.x_ref, f.c, f.s, options.refine_half_width_px, options,
                                min_peak);
      f = RobustLine(&points[k], t.x_ref, options.outlier_sigmas);
    }
    own[k] = f;
    t.walls[k].y = f.c;
    t.walls[k].slope = f.s;
    t.walls[k].rms = f.rms;
    t.walls[k].columns = f.n;
    if (f.n < options.min_column_fraction * cols)
      return fail(TubeWallStatus::kTooFewColumns,
                  std::string("the ") + (k == 0 ? "upper" : "lower") +
                      Format(" wall near y = %.1f px is a line in %.0f of %.0f columns: expected "
                             "a straight wall across at least %.0f%% of the image",
                             first[k] + 0.5, f.n, cols, 100 * options.min_column_fraction));
  }
  if (std::abs(own[0].s - own[1].s) > options.max_slope_difference)
    return fail(TubeWallStatus::kNotParallel,
                Format("the walls' slopes %.4f and %.4f differ by more than %g: expected two "
                       "parallel walls",
                       own[0].s, own[1].s, options.max_slope_difference));

  // Both walls with one slope: y = c_k + s (x - x_ref).
  double mean_x[2], mean_y[2], n[2], sxx = 0, sxy = 0, rss = 0;
  for (int k = 0; k < 2; ++k) {
    mean_x[k] = mean_y[k] = n[k] = 0;
    for (std::size_t q = 0; q < points[k].x.size(); ++q) {
      if (!points[k].used[q]) continue;
      mean_x[k] += points[k].x[q];
      mean_y[k] += points[k].y[q];
      n[k] += 1;
    }
    mean_x[k] /= n[k];
    mean_y[k] /= n[k];
    for (std::size_t q = 0; q < points[k].x.size(); ++q) {
      if (!points[k].used[q]) continue;
      sxx += std::pow(points[k].x[q] - mean_x[k], 2);
      sxy += (points[k].x[q] - mean_x[k]) * (points[k].y[q] - mean_y[k]);
    }
  }
  const double s = sxy / sxx;
  double c[2];
  for (int k = 0; k < 2; ++k) {
    c[k] = mean_y[k] - s * (mean_x[k] - t.x_ref);
    for (std::size_t q = 0; q < points[k].x.size(); ++q)
      if (points[k].used[q])
        rss += std::pow(points[k].y[q] - c[k] - s * (points[k].x[q] - t.x_ref), 2);
  }
  const double var = rss / std::max(1.0, n[0] + n[1] - 3);
  const double var_s = var / sxx;
  const double d0 = mean_x[0] - t.x_ref, d1 = mean_x[1] - t.x_ref;
  const double var_c0 = var / n[0] + d0 * d0 * var_s, var_c1 = var / n[1] + d1 * d1 * var_s;
  const double cov = d0 * d1 * var_s;
  t.tilt = std::atan(s);
  t.tilt_error = std::sqrt(var_s) / (1 + s * s);
  const double cos_tilt = std::cos(t.tilt);
  t.radius_px = 0.5 * (c[1] - c[0]) * cos_tilt;
  t.radius_error_px = 0.5 * cos_tilt * std::sqrt(std::max(0.0, var_c0 + var_c1 - 2 * cov));
  // The axis point at x_ref, and its error normal to the axis.
  t.axis_px = 0.5 * (c[0] + c[1]);
  t.axis_error_px = 0.5 * cos_tilt * std::sqrt(std::max(0.0, var_c0 + var_c1 + 2 * cov));
  for (int k = 0; k < 2; ++k) {
    t.walls[k].y = c[k];
    t.walls[k].y_error = std::sqrt(k == 0 ? var_c0 : var_c1);
  }
  return t;
}

}  // namespace capfit
