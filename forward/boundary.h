// Meridian boundaries for the axisymmetric boundary-integral method.
//
// A boundary is a curve in the meridian half-plane (x axial, sigma >= 0 radial) made of elements,
// each an exact map t in [-1, 1] -> (x, sigma). Densities (tractions) are discontinuous piecewise
// polynomials: on every element p collocation nodes sit at the p Gauss-Legendre points and the
// density is the Lagrange interpolant of degree p - 1 through them. Collocating at interior points
// keeps nodes off the axis and off corners (wall-disc junctions), where normals jump.
//
// Orientation: an element is traversed so that n = (dsigma/ds, -dx/ds) is the unit normal pointing
// into the suspending fluid (for a capsule or sphere: from the front pole to the rear pole; for the
// tube: up the upstream disc, downstream along the wall, down the downstream disc).
#ifndef CAPFIT_FORWARD_BOUNDARY_H_
#define CAPFIT_FORWARD_BOUNDARY_H_

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace capfit {

// Gauss-Legendre rule on [-1, 1] (from GSL's glfixed tables), for 1 <= n <= kMaxGaussPoints.
struct GaussRule {
  std::vector<double> nodes;
  std::vector<double> weights;
};
inline constexpr int kMaxGaussPoints = 64;
const GaussRule& GaussLegendre(int n);

struct CurvePoint {
  Eigen::Vector2d x;   // (x, sigma)
  Eigen::Vector2d dx;  // d(x, sigma)/dt
};

class MeridianElement {
 public:
  virtual ~MeridianElement() = default;
  virtual CurvePoint Eval(double t) const = 0;
};

// Straight segment from a (t = -1) to b (t = 1).
class SegmentElement final : public MeridianElement {
 public:
  SegmentElement(const Eigen::Vector2d& a, const Eigen::Vector2d& b) : a_(a), b_(b) {}
  CurvePoint Eval(double t) const override;

 private:
  Eigen::Vector2d a_, b_;
};

// Circular arc (x, sigma) = center + radius (cos theta, sin theta), theta from theta_a to theta_b.
class ArcElement final : public MeridianElement {
 public:
  ArcElement(const Eigen::Vector2d& center, double radius, double theta_a, double theta_b)
      : center_(center), radius_(radius), theta_a_(theta_a), theta_b_(theta_b) {}
  CurvePoint Eval(double t) const override;

 private:
  Eigen::Vector2d center_;
  double radius_, theta_a_, theta_b_;
};

struct BoundaryNode {
  Eigen::Vector2d x;
  Eigen::Vector2d normal;  // into the suspending fluid
  double weight;           // surface weight: integral over the surface of g = sum_i weight_i g_i
  int element;
  double t;
};

class Boundary {
 public:
  Boundary(std::vector<std::shared_ptr<const MeridianElement>> elements, int nodes_per_element);

  int num_elements() const { return static_cast<int>(elements_.size()); }
  int nodes_per_element() const { return nodes_per_element_; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  const MeridianElement& element(int e) const { return *elements_[e]; }
  const std::shared_ptr<const MeridianElement>& shared_element(int e) const { return elements_[e]; }
  const BoundaryNode& node(int i) const { return nodes_[i]; }
  const std::vector<BoundaryNode>& nodes() const { return nodes_; }
  // Values of the p Lagrange basis functions of an element at t.
  void Basis(double t, double* phi) const;
  // Surface integral (2 pi sigma dl) of a nodal scalar field.
  double Integrate(const Eigen::VectorXd& nodal) const;

 private:
  std::vector<std::shared_ptr<const MeridianElement>> elements_;
  int nodes_per_element_;
  std::vector<double> collocation_t_;
  std::vector<double> barycentric_w_;
  std::vector<BoundaryNode> nodes_;
};

// Element breakpoints: the upper half of a sphere of radius a centred at (xc, 0), front pole first,
// n elements uniform in polar angle.
Boundary MakeSphere(double a, double xc, int elements, int nodes_per_element);
// The same sphere seen from inside (a spherical container, normal pointing to its centre).
Boundary MakeSphericalContainer(double radius, int elements, int nodes_per_element);

}  // namespace capfit

#endif  // CAPFIT_FORWARD_BOUNDARY_H_
