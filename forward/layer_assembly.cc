#include "forward/layer_assembly.h"

#include <cmath>
#include <stdexcept>

#include "forward/ring_kernel.h"

namespace capfit {

bool QuadratureOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (far_points < 1 || far_points > kMaxGaussPoints) return fail("far_points out of [1, 64]");
  if (near_points < 1 || near_points > kMaxGaussPoints) return fail("near_points out of [1, 64]");
  if (self_points < 1 || self_points > kMaxGaussPoints) return fail("self_points out of [1, 64]");
  if (!(far_ratio > 0.0) || !(near_ratio > 0.0)) return fail("far_ratio, near_ratio must be > 0");
  if (!(self_grading > 0.0 && self_grading < 1.0)) return fail("self_grading must be in (0, 1)");
  if (!(self_cutoff > 0.0 && self_cutoff < 1.0)) return fail("self_cutoff must be in (0, 1)");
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

// Kernel policies: the block for one source point and, for the self piece, the integral of the
// log-singular part over a tiny piece next to the target.
struct StokesletPolicy {
  static constexpr int kCols = 2;
  using Block = Eigen::Matrix<double, 2, kCols>;
  static Block Eval(const Eigen::Vector2d& field, const Eigen::Vector2d& src) {
    return RingStokeslet(field, src);
  }
  // integral_0^delta -2 ln(speed * s) ds * speed, times the identity.
  static Block LogPiece(double speed, double delta) {
    return (-2.0 * speed * delta * (std::log(speed * delta) - 1.0)) * Block::Identity();
  }
};

struct DiscDoubleLayerPolicy {
  static constexpr int kCols = 1;
  using Block = Eigen::Matrix<double, 2, kCols>;
  static Block Eval(const Eigen::Vector2d& field, const Eigen::Vector2d& src) {
    return DiscDoubleLayer(field, src);
  }
  // On its own flat disc the double layer vanishes identically: nothing to add.
  static Block LogPiece(double, double) { return Block::Zero(); }
};

template <class Policy>
class ElementIntegrator {
 public:
  using Block = typename Policy::Block;

  ElementIntegrator(const Boundary& b, const QuadratureOptions& o) : b_(b), o_(o) {}

  // blocks[k] = integral over element e of K(x0, x(t)) phi_k(t) |x'(t)| dt.
  void Integrate(const Target& target, int e, Block* blocks) const {
    const int p = b_.nodes_per_element();
    for (int k = 0; k < p; ++k) blocks[k].setZero();
    const MeridianElement& el = b_.element(e);
    if (target.boundary == &b_ && target.element == e) {
      SelfSide(target.x, el, target.t, 1.0, blocks);
      SelfSide(target.x, el, target.t, -1.0, blocks);
      return;
    }
    const CurvePoint mid = el.Eval(0.0);
    const double len = 2.0 * mid.dx.norm();
    for (double end : {-1.0, 1.0}) {
      if ((el.Eval(end).x - target.x).norm() <= 1e-13 * len) {
        SelfSide(target.x, el, end, -end, blocks);
        return;
      }
    }
    if ((target.x - mid.x).norm() - 0.5 * len >= o_.far_ratio * len) {
      Piece(target.x, el, -1.0, 1.0, GaussLegendre(o_.far_points), blocks);
    } else {
      Bisect(target.x, el, -1.0, 1.0, 0, blocks);
    }
  }

 private:
  void Piece(const Eigen::Vector2d& x0, const MeridianElement& el, double ta, double tb,
             const GaussRule& rule, Block* blocks) const {
    const int p = b_.nodes_per_element();
    const double half = 0.5 * (tb - ta);
    const double mid = 0.5 * (ta + tb);
    double phi[kMaxNodes];
    for (std::size_t q = 0; q < rule.nodes.size(); ++q) {
      const double t = mid + half * rule.nodes[q];
      const CurvePoint pt = el.Eval(t);
      const Block kern = Policy::Eval(x0, pt.x) * (pt.dx.norm() * std::abs(half) * rule.weights[q]);
      b_.Basis(t, phi);
      for (int k = 0; k < p; ++k) blocks[k] += kern * phi[k];
    }
  }

  void Bisect(const Eigen::Vector2d& x0, const MeridianElement& el, double ta, double tb,
              int depth, Block* blocks) const {
    const CurvePoint mid = el.Eval(0.5 * (ta + tb));
    const double len = mid.dx.norm() * (tb - ta);
    if ((x0 - mid.x).norm() - 0.5 * len >= o_.near_ratio * len || depth >= o_.max_depth) {
      Piece(x0, el, ta, tb, GaussLegendre(o_.near_points), blocks);
      return;
    }
    const double tm = 0.5 * (ta + tb);
    Bisect(x0, el, ta, tm, depth + 1, blocks);
    Bisect(x0, el, tm, tb, depth + 1, blocks);
  }

  // The side of the element from t0 towards t0 + direction * (distance to that end), graded.
  void SelfSide(const Eigen::Vector2d& x0, const MeridianElement& el, double t0, double direction,
                Block* blocks) const {
    const double span = direction > 0 ? 1.0 - t0 : t0 + 1.0;
    if (span <= 0.0) return;
    const GaussRule& rule = GaussLegendre(o_.self_points);
    double outer = span;
    while (outer > o_.self_cutoff * span) {
      const double inner = outer * o_.self_grading;
      Piece(x0, el, t0 + direction * inner, t0 + direction * outer, rule, blocks);
      outer = inner;
    }
    // Closed form for the remaining piece [t0, t0 + outer]: kernel ~ log term, density ~ phi(t0).
    const int p = b_.nodes_per_element();
    double phi[kMaxNodes];
    b_.Basis(t0, phi);
    const Block log_piece = Policy::LogPiece(el.Eval(t0).dx.norm(), outer);
    for (int k = 0; k < p; ++k) blocks[k] += log_piece * phi[k];
  }

  const Boundary& b_;
  const QuadratureOptions& o_;
};

template <class Policy>
Eigen::MatrixXd Assemble(const std::vector<Target>& targets, const Boundary& source,
                         const QuadratureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("QuadratureOptions: " + error);
  constexpr int kCols = Policy::kCols;
  const int p = source.nodes_per_element();
  Eigen::MatrixXd A(2 * targets.size(), kCols * source.num_nodes());
  ElementIntegrator<Policy> integrator(source, options);
  typename Policy::Block blocks[kMaxNodes];
  const double scale = 1.0 / (8.0 * M_PI);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    for (int e = 0; e < source.num_elements(); ++e) {
      integrator.Integrate(targets[i], e, blocks);
      for (int k = 0; k < p; ++k)
        A.template block<2, kCols>(2 * i, kCols * (e * p + k)) = scale * blocks[k];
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
