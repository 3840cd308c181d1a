#include "data/capsule_image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace capfit {
namespace {

// A picture of the walls alone, noise-free.
CapsuleImageOptions Walls(double axis_y) {
  CapsuleImageOptions o;
  o.width = 40;
  o.height = 300;
  o.axis_y = axis_y;
  o.tube_radius = 100;
  return o;
}

// Vertex of the parabola through the log darkness, ln(background - I), of the column's darkest
// pixel and its two neighbours, searched in rows [from, to): the 3-point Gaussian fit an edge
// finder would make (exact for a Gaussian profile).
double ParabolaMinimum(const GreyImage& g, double background, int column, int from, int to) {
  int best = from;
  for (int i = from; i < to; ++i)
    if (g.value(i, column) < g.value(best, column)) best = i;
  const auto depth = [&](int i) { return -std::log(background - g.value(i, column)); };
  const double a = depth(best - 1), b = depth(best), c = depth(best + 1);
  return best + 0.5 + 0.5 * (a - c) / (a - 2 * b + c);
}

// The walls' dark minima lie at axis_y -/+ tube_radius. The profile is symmetric about the true
// line, so the only error is the 3-point fit's own sub-pixel bias, which depends on how far the
// profile (width sqrt(sigma^2 + w^2/12 + 1/12) = 1.63 px) is from a Gaussian: measured 0.0002
// px at most over the offsets below (a parabola through the intensities themselves: 0.018 px).
TEST(CapsuleImage, WallMinimumIsAtTheTruePosition) {
  double worst = 0;
  for (double axis : {150.0, 150.13, 150.25, 150.37, 150.5, 150.81}) {
    const GreyImage g = RenderCapsuleImage({}, Walls(axis));
    ASSERT_EQ(g.rows(), 300);
    const double top = ParabolaMinimum(g, 0.8, 20, 10, 100) - (axis - 100);
    const double bottom = ParabolaMinimum(g, 0.8, 20, 200, 290) - (axis + 100);
    EXPECT_NEAR(top, 0, 0.02) << "axis " << axis;
    EXPECT_NEAR(bottom, 0, 0.02) << "axis " << axis;
    worst = std::max({worst, std::abs(top), std::abs(bottom)});
  }
  std::printf("walls: the fitted minimum within %.5f px of the truth\n", worst);
}

// The darkness profile across a wall, D = (background - I) / contrast, is a box of width w
// blurred by sigma and averaged over the pixel: its mean is the wall and its variance
// sigma^2 + w^2/12 + 1/12 px^2. Summed over pixel centres the moments equal the integrals up to
// aliasing of order exp(-2 pi^2 var) < 1e-5 (Poisson summation), so 1e-3 px^2 leaves room only
// for float rounding.
TEST(CapsuleImage, BlurWidthIsAsGiven) {
  for (double sigma : {0.7, 1.5, 3.0}) {
    CapsuleImageOptions o = Walls(150.3);
    o.blur_sigma = sigma;
    const GreyImage g = RenderCapsuleImage({}, o);
    double m0 = 0, m1 = 0, m2 = 0;
    for (int i = 0; i < 100; ++i) {  // the upper wall, at 50.3
      const double d = (o.background - g.value(i, 5)) / o.contrast(), y = i + 0.5 - 50.3;
      m0 += d;
      m1 += d * y;
      m2 += d * y * y;
    }
    EXPECT_NEAR(m0, o.line_width, 1e-4) << "sigma " << sigma;  // the box's area
    EXPECT_NEAR(m1 / m0, 0.0, 1e-4) << "sigma " << sigma;
    EXPECT_NEAR(m2 / m0, sigma * sigma + (o.line_width * o.line_width + 1) / 12, 1e-3)
        << "sigma " << sigma;
  }
}

// A circle's darkness-weighted mean radius: for a profile f symmetric about the curve,
// int f(r - rho) r r dr / int f(r - rho) r dr = rho + var / rho, with var = sigma^2 + w^2/12 +
// h^2/12 (h = 1/supersampling, the sub-pixel's extent). Measured 0.0009 px from it; 0.01 px
// covers the polygon's chords (0.0002 px) and r taken at the pixels' centres (of order
// 1/(12 rho) = 0.002 px).
TEST(CapsuleImage, OutlineLineIsCentredOnTheCurve) {
  CapsuleImageOptions o;
  o.width = 200;
  o.height = 160;
  o.draw_walls = false;
  const double rho = 40, cx = 100.3, cy = 80.7;
  const int n = 1200;
  Eigen::Matrix2Xd circle(2, n);
  for (int k = 0; k < n; ++k)
    circle.col(k) << cx + rho * std::cos(2 * M_PI * k / n), cy + rho * std::sin(2 * M_PI * k / n);
  const GreyImage g = RenderCapsuleImage({circle}, o);
  double sum = 0, weighted = 0;
  for (int j = 0; j < o.width; ++j)
    for (int i = 0; i < o.height; ++i) {
      const double d = (o.background - g.value(i, j)) / o.contrast();
      sum += d;
      weighted += d * std::hypot(j + 0.5 - cx, i + 0.5 - cy);
    }
  const double h = 1.0 / o.supersampling;
  const double var = o.blur_sigma * o.blur_sigma + (o.line_width * o.line_width + h * h) / 12;
  EXPECT_NEAR(sum, 2 * M_PI * rho * o.line_width, 0.01 * sum);
  std::printf("circle: mean radius - (rho + var/rho) = %.5f px\n",
              weighted / sum - rho - var / rho);
  EXPECT_NEAR(weighted / sum, rho + var / rho, 0.01);
}

// Gaussian noise of noise * contrast: the sample standard deviation of N = 120000 pixels has a
// relative standard error of 1/sqrt(2N) = 0.2%; 1% is 5 of them. Shot noise scales its standard
// deviation by sqrt(I / background): half of it on a line at a quarter of the background.
TEST(CapsuleImage, NoiseLevelIsAsGiven) {
  CapsuleImageOptions o;
  o.width = 400;
  o.height = 300;
  o.draw_walls = false;
  o.noise = 0.02;
  const GreyImage g = RenderCapsuleImage({}, o);
  const double mean = g.value.cast<double>().mean();
  const double sd = std::sqrt((g.value.cast<double>() - mean).square().mean());
  EXPECT_NEAR(mean, o.background, 3 * 0.012 / std::sqrt(120000.0) + 1e-6);
  EXPECT_NEAR(sd, 0.02 * o.contrast(), 0.01 * 0.012);

  // Shot noise on a 60 px wide unblurred wall (level line_level = background / 4) and off it.
  o.noise_model = ImageNoiseModel::kShot;
  o.draw_walls = true;
  o.blur_sigma = 0;
  o.line_width = 60;
  const GreyImage s = RenderCapsuleImage({}, o);
  const auto band_sd = [&s](int from, int to) {
    const Eigen::ArrayXXd b = s.value.middleRows(from, to - from).cast<double>();
    return std::sqrt((b - b.mean()).square().mean());
  };
  const double dark = band_sd(25, 75), bright = band_sd(90, 210);  // the wall at 20 to 80
  EXPECT_NEAR(bright, 0.012, 0.03 * 0.012);
  EXPECT_NEAR(dark / bright, 0.5, 0.03);
}

TEST(CapsuleImage, IlluminationAndTexture) {
  CapsuleImageOptions o;
  o.width = 400;
  o.height = 300;
  o.draw_walls = false;
  o.gradient_x = 0.2;
  const GreyImage lit = RenderCapsuleImage({}, o);
  EXPECT_NEAR(lit.value(7, 0), 0.8 * (1 + 0.2 * (0.5 / 400 - 0.5)), 1e-6);
  EXPECT_NEAR(lit.value(7, 399), 0.8 * (1 + 0.2 * (399.5 / 400 - 0.5)), 1e-6);

  // A texture's spatial RMS over 10 x 7.5 wavelengths is its nominal one to a few percent (the
  // cross terms of the 64 waves average out only over the picture).
  o.gradient_x = 0;
  o.texture = 0.1;
  const GreyImage t = RenderCapsuleImage({}, o);
  const double rms = std::sqrt((t.value.cast<double>() - o.background).square().mean());
  EXPECT_NEAR(rms, 0.1 * o.contrast(), 0.1 * 0.1 * o.contrast());
  EXPECT_TRUE(RenderCapsuleImage({}, o).value.isApprox(t.value));  // seeded
  o.seed = 2;
  EXPECT_FALSE(RenderCapsuleImage({}, o).value.isApprox(t.value));
}

TEST(CapsuleImage, LineDarknessLimits) {
  // Unblurred and point-sampled: a box; fully inside a wide pixel: its width over the pixel's.
  EXPECT_EQ(LineDarkness(0.9, 2, 0, 0), 1.0);
  EXPECT_EQ(LineDarkness(1.1, 2, 0, 0), 0.0);
  EXPECT_NEAR(LineDarkness(0, 2, 0, 4), 0.5, 1e-12);
  EXPECT_NEAR(LineDarkness(0, 2, 1e-9, 4), 0.5, 1e-9);  // sigma -> 0 is continuous
  EXPECT_NEAR(LineDarkness(0.3, 2, 1.5, 1), LineDarkness(-0.3, 2, 1.5, 1), 1e-15);
}

TEST(CapsuleImage, RefusesBadOptions) {
  std::string error;
  EXPECT_TRUE(CapsuleImageOptions{}.IsValid(&error)) << error;
  CapsuleImageOptions o;
  o.line_width = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("line_width"), std::string::npos);
  o = {};
  o.line_level = 0.9;
  EXPECT_FALSE(o.IsValid(&error));
  o = {};
  o.gradient_x = 1.2;
  EXPECT_FALSE(o.IsValid(&error));
  o = {};
  o.bits = 12;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(RenderCapsuleImage({}, o).rows(), 0);
}

}  // namespace
}  // namespace capfit
