#include "forward/tube.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace capfit {

bool TubeOptions::operator==(const TubeOptions& o) const {
  return std::tie(end_gap, wall_h, wall_h_max, wall_growth, disc_elements, nodes_per_element) ==
         std::tie(o.end_gap, o.wall_h, o.wall_h_max, o.wall_growth, o.disc_elements,
                  o.nodes_per_element);
}

bool TubeOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(end_gap >= 1.0)) return fail("end_gap must be >= 1 R");
  if (!(wall_h > 0.0 && wall_h <= wall_h_max)) return fail("need 0 < wall_h <= wall_h_max");
  if (!(wall_growth >= 1.0)) return fail("wall_growth must be >= 1");
  if (disc_elements < 1) return fail("disc_elements must be >= 1");
  if (nodes_per_element < 1 || nodes_per_element > 8) return fail("nodes_per_element out of [1, 8]");
  return true;
}

namespace {

// Breakpoints from 0 to length with first step h, growing by `growth` up to h_max; the last step
// is stretched so that the breakpoints end exactly at length.
std::vector<double> GradedSteps(double length, double h, double growth, double h_max) {
  std::vector<double> pts{0.0};
  double step = h;
  while (pts.back() + step < length - 0.5 * step) {
    pts.push_back(pts.back() + step);
    step = std::min(step * growth, h_max);
  }
  pts.push_back(length);
  return pts;
}

}  // namespace

TubeContainer MakeTubeContainer(double object_min, double object_max, const TubeOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("TubeOptions: " + error);
  TubeContainer c{Boundary({}, o.nodes_per_element)};
  c.x_min = object_min - o.end_gap;
  c.x_max = object_max + o.end_gap;
  // Wall breakpoints: uniform wall_h over the object (extended by half a radius), graded outside.
  const double core_lo = object_min - 0.5, core_hi = object_max + 0.5;
  const int core_n = std::max(1, static_cast<int>(std::ceil((core_hi - core_lo) / o.wall_h)));
  std::vector<double> xs;
  for (double d : GradedSteps(core_lo - c.x_min, o.wall_h, o.wall_growth, o.wall_h_max))
    xs.push_back(core_lo - d);
  std::reverse(xs.begin(), xs.end());
  for (int i = 1; i < core_n; ++i) xs.push_back(core_lo + (core_hi - core_lo) * i / core_n);
  for (double d : GradedSteps(c.x_max - core_hi, o.wall_h, o.wall_growth, o.wall_h_max))
    xs.push_back(core_hi + d);

  std::vector<std::shared_ptr<const MeridianElement>> els;
  for (int i = 0; i < o.disc_elements; ++i)
    els.push_back(std::make_shared<SegmentElement>(
        Eigen::Vector2d(c.x_min, double(i) / o.disc_elements),
        Eigen::Vector2d(c.x_min, double(i + 1) / o.disc_elements)));
  const int wall_first_element = static_cast<int>(els.size());
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    els.push_back(std::make_shared<SegmentElement>(Eigen::Vector2d(xs[i], 1.0),
                                                   Eigen::Vector2d(xs[i + 1], 1.0)));
  const int wall_end_element = static_cast<int>(els.size());
  for (int i = o.disc_elements; i > 0; --i)
    els.push_back(std::make_shared<SegmentElement>(
        Eigen::Vector2d(c.x_max, double(i) / o.disc_elements),
        Eigen::Vector2d(c.x_max, double(i - 1) / o.disc_elements)));
  c.boundary = Boundary(std::move(els), o.nodes_per_element);
  c.wall_first = wall_first_element * o.nodes_per_element;
  c.wall_end = wall_end_element * o.nodes_per_element;
  return c;
}

double ContainerPressureDrop(const TubeContainer& c, const Eigen::VectorXd& f) {
  double up = 0.0, down = 0.0;
  const Boundary& b = c.boundary;
  for (int i = 0; i < c.wall_first; ++i) up += b.node(i).weight * f[2 * i];
  for (int i = c.wall_end; i < b.num_nodes(); ++i) down += b.node(i).weight * f[2 * i];
  return -(up + down) / M_PI;  // disc area pi R^2
}

Eigen::RowVectorXd NormalFluxRow(const Boundary& b) {
  Eigen::RowVectorXd row(2 * b.num_nodes());
  for (int i = 0; i < b.num_nodes(); ++i)
    row.segment<2>(2 * i) = b.node(i).weight * b.node(i).normal.transpose();
  return row;
}

Eigen::VectorXd NormalColumn(const Boundary& b) {
  Eigen::VectorXd col(2 * b.num_nodes());
  for (int i = 0; i < b.num_nodes(); ++i) col.segment<2>(2 * i) = b.node(i).normal;
  return col;
}

ContainerSolver::ContainerSolver(const TubeContainer& container, const QuadratureOptions& q)
    : container_(container), quadrature_(q) {
  const Boundary& b = container_.boundary;
  targets_ = NodeTargets(b);
  const int n = 2 * b.num_nodes();
  Eigen::MatrixXd A(n + 1, n + 1);
  A.topLeftCorner(n, n) = -AssembleSingleLayer(targets_, b, q);
  A.topRightCorner(n, 1) = NormalColumn(b);
  A.bottomLeftCorner(1, n) = NormalFluxRow(b);
  A(n, n) = 0.0;
  lu_.compute(A);
}

Eigen::MatrixXd ContainerSolver::Solve(const Eigen::MatrixXd& rhs) const {
  const int n = static_cast<int>(rhs.rows());
  Eigen::MatrixXd bordered = Eigen::MatrixXd::Zero(n + 1, rhs.cols());
  bordered.topRows(n) = rhs;
  return lu_.solve(bordered).topRows(n);
}

ObjectOperator MakeObjectOperator(const ContainerSolver& cs, const Boundary& object) {
  const std::vector<Target> object_targets = NodeTargets(object);
  const Boundary& c = cs.container().boundary;
  ObjectOperator op;
  op.response = cs.Solve(AssembleSingleLayer(cs.targets(), object, cs.quadrature()));
  op.G = AssembleSingleLayer(object_targets, object, cs.quadrature()) +
         AssembleSingleLayer(object_targets, c, cs.quadrature()) * op.response;
  return op;
}

}  // namespace capfit
