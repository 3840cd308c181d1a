#include "forward/layer_assembly.h"

#include <gtest/gtest.h>

#include <cmath>

#include "forward/ring_kernel.h"
#include "forward/tube.h"
#include "forward/validation.h"
#include "tests/forward/test_util.h"

namespace capfit {
namespace {

// Reference for one matrix entry: (1/8 pi) int_-1^1 M_ab(x0, x(t)) phi_k(t) |x'(t)| dt by
// adaptive GSL quadrature, with a breakpoint at the parameter nearest to the target.
double ReferenceEntry(const Boundary& b, int e, int k, int row, int col, const Eigen::Vector2d& x0,
                      double t_near) {
  auto integrand = [&](double t) {
    const CurvePoint p = b.element(e).Eval(t);
    double phi[8];
    b.Basis(t, phi);
    return RingStokeslet(x0, p.x)(row, col) * phi[k] * p.dx.norm() / (8.0 * M_PI);
  };
  std::vector<double> pts{-1.0};
  if (t_near > -1.0 + 1e-9 && t_near < 1.0 - 1e-9) pts.push_back(t_near);
  pts.push_back(1.0);
  return testing::AdaptiveIntegral(integrand, pts, 1e-14);
}

void ExpectElementMatches(const Boundary& b, int e, const Target& target, double t_near,
                          double tol) {
  const Eigen::MatrixXd A = AssembleSingleLayer({target}, b);
  const int p = b.nodes_per_element();
  for (int k = 0; k < p; ++k)
    for (int row = 0; row < 2; ++row)
      for (int col = 0; col < 2; ++col) {
        const double ref = ReferenceEntry(b, e, k, row, col, target.x, t_near);
        EXPECT_NEAR(A(row, 2 * (e * p + k) + col), ref, tol)
            << "element " << e << " basis " << k << " entry " << row << col;
      }
}

// Self element: the log-singular integral at each collocation node of a sphere element.
TEST(LayerAssembly, SelfElementMatchesAdaptiveQuadrature) {
  const Boundary sphere = MakeSphere(0.8, 0.0, 8, 3);
  for (int e : {0, 3}) {
    for (int k = 0; k < 3; ++k) {
      const BoundaryNode& n = sphere.node(e * 3 + k);
      ExpectElementMatches(sphere, e, {n.x, &sphere, e, n.t}, n.t, 1e-11);
    }
  }
}

// Near-singular: targets off the curve at distances down to 1e-5 of an element of length 0.3,
// the situation of a thin lubrication film between a capsule and the wall.
TEST(LayerAssembly, NearSingularMatchesAdaptiveQuadrature) {
  const Boundary sphere = MakeSphere(0.8, 0.0, 8, 3);
  const int e = 3;
  const double t_near = 0.3;
  const CurvePoint p = sphere.element(e).Eval(t_near);
  const Eigen::Vector2d normal(p.dx.y() / p.dx.norm(), -p.dx.x() / p.dx.norm());
  for (double gap : {1e-1, 1e-2, 1e-3, 1e-5}) {
    for (double side : {1.0, -1.0})
      ExpectElementMatches(sphere, e, {p.x + side * gap * normal}, t_near, 1e-11);
  }
  // A node of the neighbouring element, close to this element's end.
  const BoundaryNode& neighbour = sphere.node((e + 1) * 3);
  ExpectElementMatches(sphere, e, {neighbour.x, &sphere, e + 1, neighbour.t}, 1.0, 1e-11);
}

TEST(LayerAssembly, FarElementMatchesAdaptiveQuadrature) {
  const Boundary sphere = MakeSphere(0.5, 0.0, 8, 3);
  ExpectElementMatches(sphere, 2, {Eigen::Vector2d(2.0, 0.9)}, 0.0, 1e-12);
  ExpectElementMatches(sphere, 2, {Eigen::Vector2d(0.0, 0.0)}, 0.0, 1e-12);
}

// A uniform normal traction on a closed surface makes no velocity anywhere (its single layer is
// the flow of a uniform pressure: int J . n dS = 0 by the divergence theorem). Measured relative to
// the velocity of a uniform unit axial traction on the same surface, at the nodes and at points
// inside and outside.
double NormalLayerResidual(const Boundary& b) {
  std::vector<Target> targets = NodeTargets(b);
  for (const Target& t : PointTargets({{0.1, 0.3}, {0.0, 0.0}, {0.5, 0.95}, {-3.0, 0.5}}))
    targets.push_back(t);
  const Eigen::MatrixXd S = AssembleSingleLayer(targets, b);
  return (S * NormalColumn(b)).cwiseAbs().maxCoeff() /
         (S * UniformAxial(b, 1.0)).cwiseAbs().maxCoeff();
}

// On the tube container (wall and end discs, with corners) the normal is piecewise constant and
// represented exactly, so only quadrature error remains.
TEST(LayerAssembly, SingleLayerOfNormalVanishesOnTubeContainer) {
  EXPECT_LT(NormalLayerResidual(MakeTubeContainer(-0.8, 0.8, TubeOptions{}).boundary), 1e-10);
}

// On a sphere the normal is interpolated by the elements: the residual is discretisation error
// and must fall with refinement: measured 7e-8 with 16 elements and a ratio of 15.6 (order 4)
// to 32 elements; asserted: order above 3.5.
TEST(LayerAssembly, SingleLayerOfNormalVanishesOnSphere) {
  const double coarse = NormalLayerResidual(MakeSphere(0.7, 0.2, 16, 3));
  const double fine = NormalLayerResidual(MakeSphere(0.7, 0.2, 32, 3));
  EXPECT_LT(fine, 1e-8);
  EXPECT_GT(coarse / fine, std::pow(2.0, 3.5));
}

TEST(LayerAssembly, RejectsInvalidOptions) {
  QuadratureOptions o;
  o.self_exponent = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("self_exponent"), std::string::npos);
  const Boundary sphere = MakeSphere(0.5, 0.0, 4, 2);
  EXPECT_THROW(AssembleSingleLayer(NodeTargets(sphere), sphere, o), std::invalid_argument);
}

// Equal options are equal in every field: a change to any one makes them differ (a capsule solve
// reuses a warm start's tube factorisation and sensitivities only under equal options).
TEST(LayerAssembly, OptionsCompareEveryField) {
  const QuadratureOptions q;
  EXPECT_TRUE(q == QuadratureOptions{});
  for (int field = 0; field < 7; ++field) {
    QuadratureOptions o;
    int* ints[] = {&o.far_points, &o.near_points, &o.max_depth, &o.self_points, &o.self_exponent};
    double* doubles[] = {&o.far_ratio, &o.near_ratio};
    if (field < 5) ++*ints[field];
    else *doubles[field - 5] *= 1.5;
    EXPECT_TRUE(o != q) << "field " << field;
  }
  const TubeOptions t;
  EXPECT_TRUE(t == TubeOptions{});
  for (int field = 0; field < 6; ++field) {
    TubeOptions o;
    double* doubles[] = {&o.end_gap, &o.wall_h, &o.wall_h_max, &o.wall_growth};
    int* ints[] = {&o.disc_elements, &o.nodes_per_element};
    if (field < 4) *doubles[field] *= 1.5;
    else ++*ints[field - 4];
    EXPECT_TRUE(o != t) << "field " << field;
  }
}

}  // namespace
}  // namespace capfit
