// A shape atlas: steady model profiles precomputed on a grid over (law parameter, alpha, a/R,
// eps) for one membrane law (capfit atlas build; file format and reader in data/atlas_io.h), and
// their multilinear interpolation, which the fit's global stage searches instead of solving
// (FitOptions::atlases, inverse/fit.h).
//
// Each grid node holds its half-profile resampled to Atlas::points points equally spaced in arc
// length from the front pole to the rear pole (SampleModelProfile, below). Arc length, not
// the solver's material nodes or its spectral angle: the nodes' material map is re-clustered
// from shape to shape (parachute rims), so node i of two neighbouring shapes is not the same
// place, whereas point i at arc-length fraction i/(P-1) is, and it does not depend on the
// resolution N either. Before they are combined, the corners' curves are centred on the
// mid-point of their poles (the solver's axial position is arbitrary; the fit optimises the
// offset anyway).
//
// Interpolate() is multilinear over the cell that holds the query: 2^d corners for the d axes
// with more than one node (an axis with one node must be met exactly, to 1e-9 relative). It
// never extrapolates: a query outside an axis's range is kOutside, and a cell with a corner that
// is not steady (no shape stored) is kNotCovered, each with a message naming the axis or corner.
#ifndef CAPFIT_INVERSE_ATLAS_H_
#define CAPFIT_INVERSE_ATLAS_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "forward/capsule.h"

namespace capfit {

// The model's half-profile (x, r) in R at `points` equal arc-length steps, front pole first. The
// solver's nodes are spectrally accurate (forward/meridian_spectral.h), so the meridian is
// evaluated from its Chebyshev series at 2001 angles and resampled by arc length
// (ResampleByArcLength, inverse/profile_geometry.h): the cubic spline's O(h^4) error is then
// about 1e-12 R, far below any digitisation.
Eigen::Matrix2Xd SampleModelProfile(const CapsuleSolution& solution, int points);

// The axes, in the order of Atlas::axes and of the stored rows (eps fastest).
enum AtlasAxis { kAtlasLawParameter = 0, kAtlasAlpha = 1, kAtlasSize = 2, kAtlasEps = 3 };
inline constexpr int kAtlasAxes = 4;
const char* AtlasAxisName(int axis);  // "law parameter", "alpha", "a/R", "eps"

struct Atlas {
  std::string source;  // the file it came from, for messages
  std::string law;     // "sk", "mr", "nh", "es" (as capfit sweep --law)
  std::array<std::vector<double>, kAtlasAxes> axes;  // each strictly increasing, non-empty
  int points = 0;                                    // per curve
  double bending = 1e-5;                             // B of every shape (CapsuleParameters)
  // One per grid node, row-major over the axes (eps fastest); empty where not steady.
  std::vector<Eigen::Matrix2Xd> curves;

  bool IsValid(std::string* error) const;
  std::size_t Index(const std::array<std::size_t, kAtlasAxes>& node) const;
};

enum class AtlasStatus { kOk, kOutside, kNotCovered };

struct AtlasShape {
  AtlasStatus status = AtlasStatus::kOutside;
  std::string message;
  Eigen::Matrix2Xd curve;  // (x, r), front pole first, centred; when kOk
};

// The interpolated half-profile at `at` (law parameter, alpha, a/R, eps).
AtlasShape Interpolate(const Atlas& atlas, const std::array<double, kAtlasAxes>& at);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_ATLAS_H_
