// Quadrature of a ring kernel over one meridian element, independent of how the density is
// represented: every weighted kernel sample K(x0, x(t)) |x'(t)| w is handed to a sink together
// with its parameter t, and the sink multiplies by whatever basis it uses (local Lagrange
// polynomials for the rigid boundaries, global Chebyshev cardinal functions for the membrane).
// The rules (far, near by bisection, self by grading) are described in layer_assembly.h.
#ifndef CAPFIT_FORWARD_ELEMENT_QUADRATURE_H_
#define CAPFIT_FORWARD_ELEMENT_QUADRATURE_H_

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "forward/boundary.h"
#include "forward/layer_assembly.h"
#include "forward/ring_kernel.h"

namespace capfit {

// A policy is a kernel: Eval(field, source) one sample, EvalWeighted(field, sources, out) the
// weighted samples of many sources at once (out[i] = Eval(field, source i) * weight i).
struct StokesletPolicy {
  static constexpr int kCols = 2;
  using Block = Eigen::Matrix<double, 2, kCols>;
  static Block Eval(const Eigen::Vector2d& field, const Eigen::Vector2d& src) {
    return RingStokeslet(field, src);
  }
  static void EvalWeighted(const Eigen::Vector2d& field, const RingSources& sources,
                           RingStokeslets* scratch, Block* out) {
    EvaluateRingStokeslets(field, sources, scratch);
    for (Eigen::Index i = 0; i < sources.x.size(); ++i)
      out[i] << scratch->xx[i], scratch->xs[i], scratch->sx[i], scratch->ss[i];
  }
};

struct DiscDoubleLayerPolicy {
  static constexpr int kCols = 1;
  using Block = Eigen::Matrix<double, 2, kCols>;
  static Block Eval(const Eigen::Vector2d& field, const Eigen::Vector2d& src) {
    return DiscDoubleLayer(field, src);
  }
  static void EvalWeighted(const Eigen::Vector2d& field, const RingSources& sources,
                           RingStokeslets*, Block* out) {
    for (Eigen::Index i = 0; i < sources.x.size(); ++i)
      out[i] = Eval(field, Eigen::Vector2d(sources.x[i], sources.sigma[i])) * sources.weight[i];
  }
};

// The far rule applies: the target x0 is far_ratio element lengths beyond the element (measured
// from its midpoint `mid`, less half its length `len`). Assemblies that batch the far samples
// (EvalWeighted) use the same test.
inline bool IsFar(const QuadratureOptions& o, const Eigen::Vector2d& x0, const Eigen::Vector2d& mid,
                  double len) {
  return (x0 - mid).norm() - 0.5 * len >= o.far_ratio * len;
}

// The far rule's samples of every element of a boundary, the same for every target: each
// element's midpoint and length (for IsFar), and at each rule point its position and weight
// |x'(t)| w, element e's at [e * points, (e + 1) * points).
struct FarRuleSamples {
  int points = 0;
  std::vector<Eigen::Vector2d> mid, x;
  std::vector<double> len, weight;

  // `elements` with element(e) for e < count (a Boundary or a MembraneBoundary).
  template <class Elements>
  FarRuleSamples(const Elements& elements, int count, const GaussRule& rule)
      : points(static_cast<int>(rule.nodes.size())),
        mid(count),
        x(count * points),
        len(count),
        weight(count * points) {
    for (int e = 0; e < count; ++e) {
      const MeridianElement& el = elements.element(e);
      const CurvePoint m = el.Eval(0.0);
      mid[e] = m.x;
      len[e] = 2.0 * m.dx.norm();
      for (int k = 0; k < points; ++k) {
        const CurvePoint p = el.Eval(rule.nodes[k]);
        x[e * points + k] = p.x;
        weight[e * points + k] = p.dx.norm() * rule.weights[k];
      }
    }
  }

  // The samples of `far_elements`, in that order, as one batch for EvalWeighted.
  void Gather(const std::vector<int>& far_elements, RingSources* out) const {
    const Eigen::Index count = static_cast<Eigen::Index>(far_elements.size()) * points;
    out->x.resize(count);
    out->sigma.resize(count);
    out->weight.resize(count);
    Eigen::Index l = 0;
    for (int e : far_elements)
      for (int k = 0; k < points; ++k, ++l) {
        const int q = e * points + k;
        out->x[l] = x[q].x();
        out->sigma[l] = x[q].y();
        out->weight[l] = weight[q];
      }
  }
};

// Integrates over element `el` for the field point x0. t_self in [-1, 1] is the parameter of x0
// when it lies on the element (NaN otherwise). sink(t, weighted_block) receives the samples.
template <class Policy, class Sink>
class ElementQuadrature {
 public:
  using Block = typename Policy::Block;

  ElementQuadrature(const QuadratureOptions& o, Sink& sink) : o_(o), sink_(sink) {}

  void Integrate(const MeridianElement& el, const Eigen::Vector2d& x0, double t_self) {
    if (!std::isnan(t_self)) {
      SelfSide(el, x0, t_self, 1.0);
      SelfSide(el, x0, t_self, -1.0);
      return;
    }
    const CurvePoint mid = el.Eval(0.0);
    const double len = 2.0 * mid.dx.norm();
    if (IsFar(o_, x0, mid.x, len)) {
      Piece(el, x0, -1.0, 1.0, GaussLegendre(o_.far_points));
    } else {
      Bisect(el, x0, -1.0, 1.0, 0);
    }
  }

 private:
  void Piece(const MeridianElement& el, const Eigen::Vector2d& x0, double ta, double tb,
             const GaussRule& rule) {
    const double half = 0.5 * (tb - ta), mid = 0.5 * (ta + tb);
    for (std::size_t q = 0; q < rule.nodes.size(); ++q) {
      const double t = mid + half * rule.nodes[q];
      const CurvePoint pt = el.Eval(t);
      sink_(t, Block(Policy::Eval(x0, pt.x) * (pt.dx.norm() * std::abs(half) * rule.weights[q])));
    }
  }

  void Bisect(const MeridianElement& el, const Eigen::Vector2d& x0, double ta, double tb,
              int depth) {
    const double tm = 0.5 * (ta + tb);
    const CurvePoint mid = el.Eval(tm);
    const double len = mid.dx.norm() * (tb - ta);
    if ((x0 - mid.x).norm() - 0.5 * len >= o_.near_ratio * len || depth >= o_.max_depth) {
      Piece(el, x0, ta, tb, GaussLegendre(o_.near_points));
      return;
    }
    Bisect(el, x0, ta, tm, depth + 1);
    Bisect(el, x0, tm, tb, depth + 1);
  }

  // The side of the element from t0 towards its end in `direction`, as one piece mapped by
  // t = t0 + direction * span * u^p (p = self_exponent): the log singularity at u = 0 becomes
  // u^(p-1) ln u, smooth enough for self_points Gauss points in u.
  void SelfSide(const MeridianElement& el, const Eigen::Vector2d& x0, double t0,
                double direction) {
    const double span = direction > 0 ? 1.0 - t0 : t0 + 1.0;
    if (span <= 0.0) return;
    const GaussRule& rule = GaussLegendre(o_.self_points);
    const int p = o_.self_exponent;
    for (std::size_t q = 0; q < rule.nodes.size(); ++q) {
      const double u = 0.5 * (1.0 + rule.nodes[q]);
      const double t = t0 + direction * span * std::pow(u, p);
      const CurvePoint pt = el.Eval(t);
      const double weight = 0.5 * rule.weights[q] * span * p * std::pow(u, p - 1);
      sink_(t, Block(Policy::Eval(x0, pt.x) * (pt.dx.norm() * weight)));
    }
  }

  const QuadratureOptions& o_;
  Sink& sink_;
};

}  // namespace capfit

#endif  // CAPFIT_FORWARD_ELEMENT_QUADRATURE_H_
