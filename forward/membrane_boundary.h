// The capsule membrane as a surface of the boundary-integral equations.
//
// Geometry: the meridian through the material nodes X (2 x (N + 1), meridian_spectral.h) as its
// Chebyshev series, x(theta) = sum a_k cos k theta, r(theta) = sum b_k sin k theta, cut into N
// elements [theta_i, theta_i+1]. Density: the nodal load interpolated by the same series, its
// axial component as an even field and its radial component as an odd one, through the
// barycentric form of the cardinal functions (Berrut & Trefethen 2004, SIAM Review 46, 501) in
// z = cos theta. The single layer of the membrane is then spectrally accurate, like the
// membrane mechanics; the collocation points are the nodes themselves, poles included.
#ifndef CAPFIT_FORWARD_MEMBRANE_BOUNDARY_H_
#define CAPFIT_FORWARD_MEMBRANE_BOUNDARY_H_

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "forward/boundary.h"
#include "forward/layer_assembly.h"
#include "forward/meridian_spectral.h"

namespace capfit {

class MembraneBoundary {
 public:
  MembraneBoundary(const Eigen::Matrix2Xd& nodes, const MeridianSpectral& spectral);

  int intervals() const { return n_; }
  const Eigen::Matrix2Xd& nodes() const { return nodes_; }
  const MeridianElement& element(int e) const { return *elements_[e]; }
  // Position and d/dtheta at any material angle.
  CurvePoint At(double theta) const;
  // Cardinal weights at theta (each of size N + 1): field(theta) = sum_j w_j field_j, with
  // `even` for even fields (all nodes) and `odd` for odd fields (pole weights zero).
  void Cardinal(double theta, double* even, double* odd) const;

  // Calls f(theta, point, weight) at the Gauss-Legendre points of every element (16 per element:
  // the integrands here have trigonometric degree <= 3N over a width pi/N, error below 1e-14);
  // sum of weight * integrand(theta) approximates int_0^pi integrand dtheta.
  template <class F>
  void ForEachQuadraturePoint(F&& f) const {
    const GaussRule& rule = GaussLegendre(kQuadraturePoints);
    for (int e = 0; e < n_; ++e) {
      const double half = 0.5 * (theta_[e + 1] - theta_[e]);
      for (int q = 0; q < kQuadraturePoints; ++q) {
        const double theta = theta_[e] + half * (1.0 + rule.nodes[q]);
        f(theta, At(theta), half * rule.weights[q]);
      }
    }
  }
  static constexpr int kQuadraturePoints = 16;

  // Enclosed volume pi int r^2 |dx|, and its gradient with respect to the nodal coordinates
  // (stacked (x_j, r_j); exact for this discretisation: dV = 2 pi int r (dX . n) dl).
  double Volume() const;
  Eigen::VectorXd VolumeGradient() const;

 private:
  int n_;
  Eigen::Matrix2Xd nodes_;
  Eigen::VectorXd theta_, z_, w_even_, w_odd_, sin_theta_;
  std::shared_ptr<const Eigen::VectorXd> ax_, br_;  // series coefficients of x and r
  std::vector<std::shared_ptr<const MeridianElement>> elements_;
};

// Single layer of a nodal density on the membrane (stacked (f_x, f_r) per node), evaluated at the
// targets: 2 targets x 2 (N + 1), including 1/(8 pi). target_node[i] is the membrane node that
// target i sits on, or -1; the two elements meeting there get the singular rule.
Eigen::MatrixXd AssembleMembraneSingleLayer(const std::vector<Eigen::Vector2d>& targets,
                                            const std::vector<int>& target_node,
                                            const MembraneBoundary& membrane,
                                            const QuadratureOptions& options);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_MEMBRANE_BOUNDARY_H_
