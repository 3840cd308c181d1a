// Distances between a measured half-profile M and a model half-profile S (both ordered polylines
// (x, r) in R, profile_geometry.h; either orientation), with the model's axial position
// optimised: the capsule's place in the picture is arbitrary, so every metric is
//   D(M, S) = min over dx of d(M, S + dx e_x),
// and the optimal dx is returned. With d_C(p) the distance from p to the polyline C (point to
// segment) and L_C the length of C:
//   kRmsClosestPoint   sqrt( (1/L_M) integral over M of d_S^2 ds ), the trapezoid rule on M's
//                      points (weights by arc length, so the value does not depend on how M is
//                      sampled; discretisation error O(h^2));
//   kSymmetricRms      sqrt( (rms_M->S^2 + rms_S->M^2)/2 );
//   kHausdorff         max( max over M's points of d_S, max over S's points of d_M );
//   kSymmetricDifferenceArea  |A_M (sym. diff.) A_S|, A_C the meridian region between C and the
//                      axis (profile_geometry.h, MeridianPolygon): the integral of
//                      |w_M - w_S| over the plane, w the winding numbers, evaluated exactly
//                      for the polygons by vertical slabs: between consecutive vertex and
//                      crossing abscissae no edge starts, ends or crosses another, so each
//                      slab is a stack of trapezoids whose areas are width times the gap at
//                      mid-slab. Needs both polygons simple (else kNotSimple), but for
//                      loops at crossing_scale and below (a noisy outline's, as the loader
//                      accepts them, MeasuredProfile::crossing_scale): such a loop adds its
//                      area, once per unit of winding, of the order of the scale squared;
//   kDescriptors       sqrt( sum_k w_k (D_k(M) - D_k(S))^2 ), D = (Lx, Lfr, Ly, Cr) (below);
//                      translation invariant, so dx is only the alignment of the x-extents.
// Descriptors: Lx = max x - min x, Ly = 2 max r, Lfr = x(front pole) - x(rear pole) (the end
// points), Cr the meridian curvature at the rear pole, > 0 convex as in CapsuleSolution::Cr:
// the points of the rear end with r <= pole_fit_fraction * max r are fitted by least squares
// with x = c0 + c2 r^2 + c4 r^4 (the pole's symmetry makes x even in r), and Cr = 2 c2 (a circle
// of radius rho through the pole gives x - x_p = r^2/(2 rho) + O(r^4)).
// Offset search: dx0 aligns the mid-points of the two x-extents; d is sampled at coarse_samples
// points of [dx0 - offset_range, dx0 + offset_range], and the best sample and its neighbours
// bracket a minimum refined by GSL's Brent minimiser (gsl_min_fminimizer_brent) to
// offset_tolerance. A best sample at the edge of the range gives kNotConverged; equal
// neighbouring samples (a flat minimum, e.g. the area of nested shapes) keep the best sample.
#ifndef CAPFIT_INVERSE_PROFILE_METRICS_H_
#define CAPFIT_INVERSE_PROFILE_METRICS_H_

#include <Eigen/Core>
#include <limits>
#include <string>

#include "inverse/profile_status.h"

namespace capfit {

enum class ProfileMetric {
  kRmsClosestPoint,
  kSymmetricRms,
  kHausdorff,
  kSymmetricDifferenceArea,
  kDescriptors,
};

inline constexpr ProfileMetric kProfileMetrics[] = {
    ProfileMetric::kRmsClosestPoint, ProfileMetric::kSymmetricRms, ProfileMetric::kHausdorff,
    ProfileMetric::kSymmetricDifferenceArea, ProfileMetric::kDescriptors};

const char* ToString(ProfileMetric m);
// The inverse of ToString; false for another name.
bool ParseProfileMetric(const std::string& name, ProfileMetric* metric);

struct DescriptorOptions {
  double pole_fit_fraction = 0.35;  // rear-pole fit window, r <= fraction * max r (>= 3 points)
  // Weights of the squared differences; lengths in R and Cr in 1/R are both O(1) for a/R ~ 1.
  double weight_Lx = 1.0, weight_Lfr = 1.0, weight_Ly = 1.0, weight_Cr = 1.0;

  bool IsValid(std::string* error) const;
};

struct ProfileDescriptors {
  ProfileStatus status = ProfileStatus::kTooFewPoints;
  std::string message;
  double Lx = std::numeric_limits<double>::quiet_NaN();
  double Lfr = std::numeric_limits<double>::quiet_NaN();
  double Ly = std::numeric_limits<double>::quiet_NaN();
  double Cr = std::numeric_limits<double>::quiet_NaN();
};

ProfileDescriptors ComputeDescriptors(const Eigen::Matrix2Xd& half_profile,
                                      const DescriptorOptions& options = {});

struct ProfileDistanceOptions {
  ProfileMetric metric = ProfileMetric::kRmsClosestPoint;
  bool optimise_offset = true;
  double offset = 0.0;          // the model's shift dx when optimise_offset is false, in R
  double offset_range = 0.5;    // search dx0 +- range, in R
  int coarse_samples = 41;      // odd, so that dx0 itself is a sample
  // Brent's bracket width on dx, in R: far below any digitisation error; on noisy profiles the
  // minimum is too flat for Brent to narrow it to 1e-8 within max_iterations.
  double offset_tolerance = 1e-6;
  int max_iterations = 100;
  // The area metric's tolerance of self-crossings, in R (IsSimpleMeridian's scale): 0 refuses
  // every one.
  double crossing_scale = 0.0;
  DescriptorOptions descriptors;

  bool IsValid(std::string* error) const;
};

struct ProfileDistance {
  ProfileStatus status = ProfileStatus::kTooFewPoints;
  std::string message;
  double value = std::numeric_limits<double>::quiet_NaN();   // in R (area metric: R^2)
  double offset = std::numeric_limits<double>::quiet_NaN();  // optimal shift dx of the model
  int evaluations = 0;                                        // of d(M, S + dx e_x)
};

ProfileDistance ComputeProfileDistance(const Eigen::Matrix2Xd& measured,
                                       const Eigen::Matrix2Xd& model,
                                       const ProfileDistanceOptions& options = {});

// d_S(p) for each measured point p, the model polyline S shifted by dx along x (in R): the
// pointwise residuals behind kRmsClosestPoint, for least squares.
Eigen::VectorXd PointDistances(const Eigen::Matrix2Xd& measured, const Eigen::Matrix2Xd& model,
                               double dx);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_PROFILE_METRICS_H_
