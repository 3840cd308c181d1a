#include "forward/layer_assembly.h"

#include <cmath>
#include <stdexcept>
#include <tuple>

#include "forward/element_quadrature.h"
#include "forward/ring_kernel.h"

namespace capfit {

bool QuadratureOptions::operator==(const QuadratureOptions& o) const {
  return std::tie(far_points, far_ratio, near_points, near_ratio, max_depth, self_points,
                  self_exponent) == std::tie(o.far_points, o.far_ratio, o.near_points,
                                             o.near_ratio, o.max_depth, o.self_points,
                                             o.self_exponent);
}

bool QuadratureOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (far_points < 1 || far_points > kMaxGaussPoints) return fail("far_points out of [1, 64]");
  if (near_points < 1 || near_points > kMaxGaussPoints) return fail("near_points out of [1, 64]");
  if (self_points < 1 || self_points > kMaxGaussPoints) return fail("self_points out of [1, 64]");
  if (!(far_ratio > 0.0) || !(near_ratio > 0.0)) return fail("far_ratio, near_ratio must be > 0");
  if (self_exponent < 1 || self_exponent > 12) return fail("self_exponent out of [1, 12]");
  if (max_depth < 1) return fail("max_depth must be >= 1");
  return true;
}

std::vector<Target> NodeTargets(const Boundary& boundary) {
  std::vector<Target> targets;
  targets.reserve(boundary.num_nodes());
  for (const BoundaryNode& n : boundary.nodes()) targets.push_back({n.x, &boundary, n.element, n.t});
  return targets;
}

std::vector<Target> PointTargets(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Target> targets;
  for (const Eigen::Vector2d& p : points) targets.push_back({p});
  return targets;
}

namespace {

constexpr int kMaxNodes = 8;

// Parameter of the target on element e of `source`, or NaN when it is not on it: tagged
// collocation nodes, or a target that coincides with an element end.
double SelfParameter(const Target& target, const Boundary& source, int e) {
  if (target.boundary == &source && target.element == e) return target.t;
  const MeridianElement& el = source.element(e);
  const double len = 2.0 * el.Eval(0.0).dx.norm();
  for (double end : {-1.0, 1.0})
    if ((el.Eval(end).x - target.x).norm() <= 1e-13 * len) return end;
  return std::nan("");
}

template <class Policy>
Eigen::MatrixXd Assemble(const std::vector<Target>& targets, const Boundary& source,
                         const QuadratureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("QuadratureOptions: " + error);
  using Block = typename Policy::Block;
  constexpr int kCols = Policy::kCols;
  const int p = source.nodes_per_element(), ne = source.num_elements();
  Eigen::MatrixXd A(2 * targets.size(), kCols * source.num_nodes());
  Block blocks[kMaxNodes];
  double phi[kMaxNodes];
  // Local Lagrange basis of the element: spread each sample over its p nodes.
  auto sink = [&](double t, const Block& k) {
    source.Basis(t, phi);
    for (int j = 0; j < p; ++j) blocks[j] += k * phi[j];
  };
  ElementQuadrature<Policy, decltype(sink)> quadrature(options, sink);
  // The far rule's samples are the same for every target, and its basis values (local to the
  // element) the same on every element; the kernel is evaluated per target on all its far
  // samples together.
  const GaussRule& rule = GaussLegendre(options.far_points);
  const FarRuleSamples far(source, ne, rule);
  const int qe = far.points;
  Eigen::MatrixXd basis(p, qe);
  for (int k = 0; k < qe; ++k) {
    source.Basis(rule.nodes[k], phi);
    for (int j = 0; j < p; ++j) basis(j, k) = phi[j];
  }
  const double scale = 1.0 / (8.0 * M_PI);
  std::vector<int> far_elements;
  RingSources sources;
  RingStokeslets scratch;
  std::vector<Block> kernel(ne * qe);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    far_elements.clear();
    for (int e = 0; e < ne; ++e) {
      const double t_self = SelfParameter(targets[i], source, e);
      if (std::isnan(t_self) && IsFar(options, targets[i].x, far.mid[e], far.len[e])) {
        far_elements.push_back(e);
        continue;
      }
      for (int j = 0; j < p; ++j) blocks[j].setZero();
      quadrature.Integrate(source.element(e), targets[i].x, t_self);
      for (int j = 0; j < p; ++j)
        A.template block<2, kCols>(2 * i, kCols * (e * p + j)) = scale * blocks[j];
    }
    far.Gather(far_elements, &sources);
    Policy::EvalWeighted(targets[i].x, sources, &scratch, kernel.data());
    for (int f = 0; f < static_cast<int>(far_elements.size()); ++f) {
      const int e = far_elements[f];
      for (int j = 0; j < p; ++j) {
        Block b = Block::Zero();
        for (int k = 0; k < qe; ++k) b += kernel[f * qe + k] * basis(j, k);
        A.template block<2, kCols>(2 * i, kCols * (e * p + j)) = scale * b;
      }
    }
  }
  return A;
}

}  // namespace

Eigen::MatrixXd AssembleSingleLayer(const std::vector<Target>& targets, const Boundary& source,
                                    const QuadratureOptions& options) {
  return Assemble<StokesletPolicy>(targets, source, options);
}

Eigen::MatrixXd AssembleDiscDoubleLayer(const std::vector<Target>& targets, const Boundary& source,
                                        const QuadratureOptions& options) {
  Eigen::MatrixXd A = Assemble<DiscDoubleLayerPolicy>(targets, source, options);
  for (int j = 0; j < source.num_nodes(); ++j) {
    const Eigen::Vector2d& n = source.node(j).normal;
    if (std::abs(n.y()) > 1e-12) throw std::invalid_argument("disc double layer: element not a disc");
    A.col(j) *= n.x();
  }
  return A;
}

}  // namespace capfit
