#include "data/capsule_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace capfit {
namespace {

void SetError(std::string* error, const std::string& text) {
  if (error) *error = text;
}

bool Finite(double v) { return std::isfinite(v); }

// int_{-inf}^{x} Phi(u / sigma) du = sigma (t Phi(t) + phi(t)), t = x / sigma; a ramp at sigma 0.
double IntegratedPhi(double x, double sigma) {
  if (sigma <= 0) return std::max(x, 0.0);
  const double t = x / sigma;
  const double Phi = 0.5 * std::erfc(-t / std::sqrt(2.0));
  const double phi = std::exp(-0.5 * t * t) / std::sqrt(2.0 * M_PI);
  return sigma * (t * Phi + phi);
}

double Phi(double x, double sigma) {
  if (sigma <= 0) return x >= 0 ? 1.0 : 0.0;
  return 0.5 * std::erfc(-x / (sigma * std::sqrt(2.0)));
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Per pixel, the darkness of one closed polyline (header comment): distances of the sub-pixel
// centres to the nearest segment, found segment by segment within the band where the line's
// darkness is above 1e-9, then each sub-pixel's box-blur-box average.
Eigen::ArrayXXf OutlineDarkness(const Eigen::Matrix2Xd& outline, const CapsuleImageOptions& o) {
  const int n = o.supersampling;
  const int rows = o.height * n, cols = o.width * n;
  const double band = 0.5 * o.line_width + 6.0 * o.blur_sigma + 1.0;
  Eigen::ArrayXXf distance =
      Eigen::ArrayXXf::Constant(rows, cols, std::numeric_limits<float>::max());
  const Eigen::Index points = outline.cols();
  for (Eigen::Index k = 0; k < points; ++k) {
    const Eigen::Vector2d a = outline.col(k), b = outline.col((k + 1) % points);
    const Eigen::Vector2d lo = a.cwiseMin(b).array() - band, hi = a.cwiseMax(b).array() + band;
    // Sub-pixel (r, c) has its centre at ((c + 1/2) / n, (r + 1/2) / n).
    const int c0 = std::max(0, static_cast<int>(std::floor(lo.x() * n)));
    const int c1 = std::min(cols - 1, static_cast<int>(std::ceil(hi.x() * n)));
    const int r0 = std::max(0, static_cast<int>(std::floor(lo.y() * n)));
    const int r1 = std::min(rows - 1, static_cast<int>(std::ceil(hi.y() * n)));
    for (int c = c0; c <= c1; ++c)
      for (int r = r0; r <= r1; ++r) {
        const Eigen::Vector2d p((c + 0.5) / n, (r + 0.5) / n);
        distance(r, c) = std::min(distance(r, c), static_cast<float>(SegmentDistance(p, a, b)));
      }
  }
  Eigen::ArrayXXf darkness = Eigen::ArrayXXf::Zero(o.height, o.width);
  const double h = 1.0 / n;
  for (int j = 0; j < o.width; ++j)
    for (int i = 0; i < o.height; ++i) {
      double sum = 0;
      for (int c = j * n; c < (j + 1) * n; ++c)
        for (int r = i * n; r < (i + 1) * n; ++r)
          if (distance(r, c) < band)
            sum += LineDarkness(distance(r, c), o.line_width, o.blur_sigma, h);
      darkness(i, j) = static_cast<float>(sum / (n * n));
    }
  return darkness;
}

// A smooth random field of unit RMS: 64 plane waves of one wavelength (header comment).
Eigen::ArrayXXd Texture(const CapsuleImageOptions& o, std::mt19937_64& rng) {
  constexpr int kWaves = 64;
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  const double k = 2.0 * M_PI / o.texture_scale;
  Eigen::ArrayXXd field = Eigen::ArrayXXd::Zero(o.height, o.width);
  for (int w = 0; w < kWaves; ++w) {
    const double theta = angle(rng), phase = angle(rng);
    const double kx = k * std::cos(theta), ky = k * std::sin(theta);
    for (int j = 0; j < o.width; ++j)
      for (int i = 0; i < o.height; ++i)
        field(i, j) += std::cos(kx * (j + 0.5) + ky * (i + 0.5) + phase);
  }
  return field * std::sqrt(2.0 / kWaves);
}

}  // namespace

const char* ToString(ImageNoiseModel model) {
  return model == ImageNoiseModel::kGaussian ? "gaussian" : "shot";
}

bool ParseImageNoiseModel(std::string_view name, ImageNoiseModel* model) {
  for (ImageNoiseModel m : {ImageNoiseModel::kGaussian, ImageNoiseModel::kShot})
    if (name == ToString(m)) {
      *model = m;
      return true;
    }
  return false;
}

bool CapsuleImageOptions::IsValid(std::string* error) const {
  const auto bad = [error](const std::string& what) {
    SetError(error, "CapsuleImageOptions: " + what);
    return false;
  };
  // 2^26 pixels (8192 x 8192) bound the memory of the render (and its supersampled distances).
  if (width < 1 || height < 1 || static_cast<double>(width) * height > (1 << 26))
    return bad("width, height: expected 1 to 8192 x 8192 pixels");
  if (!Finite(axis_y) || !(tube_radius > 0) || !Finite(tube_radius))
    return bad("axis_y, tube_radius: expected a finite axis and a positive tube radius (px)");
  if (!(line_width > 0) || !Finite(line_width) || line_width > 100)
    return bad("line_width: expected a width in (0, 100] px");
  if (!(blur_sigma >= 0) || !Finite(blur_sigma) || blur_sigma > 50)
    return bad("blur_sigma: expected a blur in [0, 50] px");
  if (!(background > line_level) || !(line_level >= 0) || !(background <= 1))
    return bad("background, line_level: expected 0 <= line_level < background <= 1");
  if (!Finite(gradient_x) || !Finite(gradient_y) ||
      std::abs(gradient_x) + std::abs(gradient_y) >= 1)
    return bad(
        "gradient_x, gradient_y: expected |gradient_x| + |gradient_y| < 1 (the "
        "illumination stays positive)");
  if (!(texture >= 0) || texture > 1)
    return bad("texture: expected an RMS in [0, 1] of the contrast");
  if (!(texture_scale >= 2) || !Finite(texture_scale))
    return bad("texture_scale: expected a wavelength >= 2 px");
  if (!(noise >= 0) || noise > 1) return bad("noise: expected a level in [0, 1] of the contrast");
  if (supersampling < 1 || supersampling > 16) return bad("supersampling: expected 1 to 16");
  if (bits != 8 && bits != 16) return bad("bits: expected 8 or 16");
  return true;
}

double LineDarkness(double d, double w, double sigma, double h) {
  if (h <= 0) return Phi(d + 0.5 * w, sigma) - Phi(d - 0.5 * w, sigma);
  const auto F = [sigma](double x) { return IntegratedPhi(x, sigma); };
  const double a = d + 0.5 * w, b = d - 0.5 * w;
  return (F(a + 0.5 * h) - F(a - 0.5 * h) - F(b + 0.5 * h) + F(b - 0.5 * h)) / h;
}

GreyImage RenderCapsuleImage(const std::vector<Eigen::Matrix2Xd>& outlines,
                             const CapsuleImageOptions& o) {
  GreyImage image;
  image.bits = o.bits;
  if (!o.IsValid(nullptr)) return image;
  // Transmission of the lines together: prod_k (1 - d_k).
  Eigen::ArrayXXd clear = Eigen::ArrayXXd::Ones(o.height, o.width);
  if (o.draw_walls)
    for (int i = 0; i < o.height; ++i) {
      const double y = i + 0.5;  // rows are exact: the walls are horizontal
      const double top =
          LineDarkness(y - (o.axis_y - o.tube_radius), o.line_width, o.blur_sigma, 1);
      const double bottom =
          LineDarkness(y - (o.axis_y + o.tube_radius), o.line_width, o.blur_sigma, 1);
      clear.row(i) *= (1 - top) * (1 - bottom);
    }
  for (const Eigen::Matrix2Xd& outline : outlines)
    if (outline.cols() > 0) clear *= 1 - OutlineDarkness(outline, o).cast<double>();

  std::mt19937_64 rng(o.seed);
  Eigen::ArrayXXd level = o.background - o.contrast() * (1 - clear);
  if (o.texture > 0) level += o.texture * o.contrast() * Texture(o, rng);
  for (int j = 0; j < o.width; ++j)
    for (int i = 0; i < o.height; ++i)
      level(i, j) *= 1 + o.gradient_x * ((j + 0.5) / o.width - 0.5) +
                     o.gradient_y * ((i + 0.5) / o.height - 0.5);
  if (o.noise > 0) {
    std::normal_distribution<double> unit(0.0, 1.0);
    const double sigma = o.noise * o.contrast();
    for (int j = 0; j < o.width; ++j)
      for (int i = 0; i < o.height; ++i) {
        const double scale = o.noise_model == ImageNoiseModel::kGaussian
                                 ? 1.0
                                 : std::sqrt(std::max(level(i, j), 0.0) / o.background);
        level(i, j) += sigma * scale * unit(rng);
      }
  }
  image.value = level.cwiseMax(0.0).cwiseMin(1.0).cast<float>();
  return image;
}

}  // namespace capfit
