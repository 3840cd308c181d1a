// Synthetic microscope images of a capsule in the tube, with a known truth (capfit synth
// --format png|tiff|video): the two tube walls, horizontal lines at y = axis_y -/+ tube_radius,
// and any closed outlines (the capsule's edge), drawn as dark lines of width line_width on a
// bright background, blurred, lit unevenly, optionally textured and noisy. Pure Eigen.
//
// Where the truth is: the centre line of each dark line. A pixel's darkness is the fraction of
// the line profile it holds, integrated analytically: a line of width w is a box across its
// centre line, blurred by a Gaussian point-spread function of standard deviation blur_sigma,
// and averaged over the pixel's area (GreyImage's convention: pixel (i, j) covers x in [j, j+1],
// y in [i, i+1]). The walls are straight, so their pixels are exact. An outline is sampled on a
// supersampling x supersampling grid of sub-pixels, each given the box-blur-box average over its
// extent along the normal at its distance from the curve; the blur is thus applied across the
// line as if it were locally straight, which keeps the profile's minimum on the centre line (a
// full 2-d convolution would pull the minimum of a line curved with radius rho inwards by
// blur_sigma^2 / (2 rho), 0.06 px at 1.5 px and 20 px). Outlines are polylines: give them dense
// (capfit synth gives points 0.25 px apart, whose chords leave the curve by < 0.001 px).
//
// Intensity (fraction of full scale): I = L (background + texture contrast T - contrast D),
// contrast = background - line_level, D = 1 - prod_k (1 - d_k) the darkness of the lines k
// together, L = 1 + gradient_x (x/W - 1/2) + gradient_y (y/H - 1/2) the illumination, T a smooth
// random field of unit RMS (a sum of 64 cosines of wavelength texture_scale, random directions
// and phases). Noise: Gaussian of standard deviation noise * contrast (kGaussian), or shot noise
// whose variance scales with the intensity, (noise * contrast)^2 I / background (kShot), each
// pixel independent (std::mt19937_64 seeded with seed). Values are clamped to [0, 1].
#ifndef CAPFIT_DATA_CAPSULE_IMAGE_H_
#define CAPFIT_DATA_CAPSULE_IMAGE_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "data/image.h"

namespace capfit {

enum class ImageNoiseModel { kGaussian, kShot };
const char* ToString(ImageNoiseModel model);  // "gaussian", "shot"
bool ParseImageNoiseModel(std::string_view name, ImageNoiseModel* model);

struct CapsuleImageOptions {
  // Geometry, in px (x right, y down, as GreyImage).
  int width = 600, height = 300;
  double axis_y = 150.0;       // the tube's axis
  double tube_radius = 100.0;  // the walls' centre lines at axis_y -/+ tube_radius
  bool draw_walls = true;
  // Appearance.
  double line_width = 2.0;      // px, of the walls and the outline
  double blur_sigma = 1.5;      // px, the Gaussian point-spread function
  double background = 0.8;      // the bright level, fraction of full scale
  double line_level = 0.2;      // the level of an unblurred line's centre
  double gradient_x = 0.0;      // relative change of the illumination across the width
  double gradient_y = 0.0;      // ... and across the height
  double texture = 0.0;         // RMS of the background texture, fraction of the contrast
  double texture_scale = 40.0;  // px, its wavelength
  double noise = 0.0;           // noise standard deviation at the background, fraction of the
                                // contrast (the "2% of the contrast" is 0.02)
  ImageNoiseModel noise_model = ImageNoiseModel::kGaussian;
  std::uint64_t seed = 1;  // of the texture and the noise
  int supersampling = 4;   // sub-pixels per pixel side for the outlines
  int bits = 8;            // the bit depth the image is meant to be written with

  double contrast() const { return background - line_level; }
  bool IsValid(std::string* error) const;
};

// The darkness profile of a straight line of width w blurred by sigma and averaged over an
// extent h along its normal, at distance d of the centre of that extent from the centre line:
// (1/h) int_{d-h/2}^{d+h/2} [Phi((u + w/2)/sigma) - Phi((u - w/2)/sigma)] du (sigma = 0: a box).
double LineDarkness(double d, double w, double sigma, double h);

// Renders the tube (when draw_walls) and the closed outlines (2 x n polylines in px, each closed
// from its last point back to its first). Invalid options give an empty image.
GreyImage RenderCapsuleImage(const std::vector<Eigen::Matrix2Xd>& outlines,
                             const CapsuleImageOptions& options);

}  // namespace capfit

#endif  // CAPFIT_DATA_CAPSULE_IMAGE_H_
