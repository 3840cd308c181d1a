#include "forward/boundary.h"

#include <gsl/gsl_integration.h>

#include <cmath>
#include <stdexcept>

#include "forward/gsl_errors.h"

namespace capfit {

const GaussRule& GaussLegendre(int n) {
  static const std::vector<GaussRule> rules = [] {
    SilenceGslErrors();
    std::vector<GaussRule> r(kMaxGaussPoints + 1);
    for (int k = 1; k <= kMaxGaussPoints; ++k) {
      gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(k);
      r[k].nodes.resize(k);
      r[k].weights.resize(k);
      for (int i = 0; i < k; ++i)
        gsl_integration_glfixed_point(-1.0, 1.0, i, &r[k].nodes[i], &r[k].weights[i], table);
      gsl_integration_glfixed_table_free(table);
    }
    return r;
  }();
  if (n < 1 || n > kMaxGaussPoints) throw std::invalid_argument("Gauss rule size out of range");
  return rules[n];
}

CurvePoint SegmentElement::Eval(double t) const {
  return {0.5 * (1.0 - t) * a_ + 0.5 * (1.0 + t) * b_, 0.5 * (b_ - a_)};
}

CurvePoint ArcElement::Eval(double t) const {
  const double half = 0.5 * (theta_b_ - theta_a_);
  const double theta = theta_a_ + half * (1.0 + t);
  const Eigen::Vector2d radial(std::cos(theta), std::sin(theta));
  return {center_ + radius_ * radial,
          radius_ * half * Eigen::Vector2d(-std::sin(theta), std::cos(theta))};
}

Boundary::Boundary(std::vector<std::shared_ptr<const MeridianElement>> elements,
                   int nodes_per_element)
    : elements_(std::move(elements)), nodes_per_element_(nodes_per_element) {
  if (nodes_per_element < 1 || nodes_per_element > 8)
    throw std::invalid_argument("nodes per element must be in [1, 8]");
  const GaussRule& rule = GaussLegendre(nodes_per_element);
  collocation_t_ = rule.nodes;
  barycentric_w_.assign(nodes_per_element, 1.0);
  for (int j = 0; j < nodes_per_element; ++j)
    for (int k = 0; k < nodes_per_element; ++k)
      if (k != j) barycentric_w_[j] /= (collocation_t_[j] - collocation_t_[k]);
  for (int e = 0; e < num_elements(); ++e) {
    for (int k = 0; k < nodes_per_element; ++k) {
      const double t = collocation_t_[k];
      const CurvePoint p = elements_[e]->Eval(t);
      const double speed = p.dx.norm();
      const Eigen::Vector2d tau = p.dx / speed;
      nodes_.push_back({p.x, Eigen::Vector2d(tau.y(), -tau.x()),
                        2.0 * M_PI * p.x.y() * speed * rule.weights[k], e, t});
    }
  }
}

void Boundary::Basis(double t, double* phi) const {
  const int p = nodes_per_element_;
  double sum = 0.0;
  for (int j = 0; j < p; ++j) {
    const double diff = t - collocation_t_[j];
    if (diff == 0.0) {
      for (int k = 0; k < p; ++k) phi[k] = (k == j) ? 1.0 : 0.0;
      return;
    }
    phi[j] = barycentric_w_[j] / diff;
    sum += phi[j];
  }
  for (int j = 0; j < p; ++j) phi[j] /= sum;
}

double Boundary::Integrate(const Eigen::VectorXd& nodal) const {
  double sum = 0.0;
  for (int i = 0; i < num_nodes(); ++i) sum += nodes_[i].weight * nodal[i];
  return sum;
}

namespace {
Boundary MakeArc(double radius, double xc, double theta_from, double theta_to, int elements,
                 int nodes_per_element) {
  std::vector<std::shared_ptr<const MeridianElement>> els;
  const double step = (theta_to - theta_from) / elements;
  for (int e = 0; e < elements; ++e)
    els.push_back(std::make_shared<ArcElement>(Eigen::Vector2d(xc, 0.0), radius,
                                               theta_from + e * step, theta_from + (e + 1) * step));
  return Boundary(std::move(els), nodes_per_element);
}
}  // namespace

Boundary MakeSphere(double a, double xc, int elements, int nodes_per_element) {
  return MakeArc(a, xc, 0.0, M_PI, elements, nodes_per_element);
}

Boundary MakeSphericalContainer(double radius, int elements, int nodes_per_element) {
  return MakeArc(radius, 0.0, M_PI, 0.0, elements, nodes_per_element);
}

}  // namespace capfit
