#include "forward/membrane_boundary.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "forward/element_quadrature.h"
#include "forward/ring_kernel.h"

namespace capfit {
namespace {

// x(theta) and r(theta) with their theta-derivatives from the series, with cos k theta and
// sin k theta by the angle-addition recurrence (O(N), no trigonometric call per mode).
CurvePoint SeriesPoint(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double theta) {
  const double c1 = std::cos(theta), s1 = std::sin(theta);
  double c = 1.0, s = 0.0, x = 0.0, xt = 0.0, r = 0.0, rt = 0.0;
  for (int k = 0; k < a.size(); ++k) {
    x += a[k] * c;
    xt -= k * a[k] * s;
    r += b[k] * s;
    rt += k * b[k] * c;
    const double cn = c * c1 - s * s1;
    s = s * c1 + c * s1;
    c = cn;
  }
  return {Eigen::Vector2d(x, r), Eigen::Vector2d(xt, rt)};
}

class SpectralElement final : public MeridianElement {
 public:
  SpectralElement(std::shared_ptr<const Eigen::VectorXd> a, std::shared_ptr<const Eigen::VectorXd> b,
                  double theta_a, double theta_b)
      : a_(std::move(a)), b_(std::move(b)), theta_a_(theta_a), half_(0.5 * (theta_b - theta_a)) {}
  CurvePoint Eval(double t) const override {
    CurvePoint p = SeriesPoint(*a_, *b_, theta_a_ + half_ * (1.0 + t));
    p.dx *= half_;
    return p;
  }
  double theta(double t) const { return theta_a_ + half_ * (1.0 + t); }

 private:
  std::shared_ptr<const Eigen::VectorXd> a_, b_;
  double theta_a_, half_;
};

// Barycentric weights 1/prod_(k != j)(z_j - z_k) of the points z, scaled to max 1 (products
// summed as logarithms: for N = 512 they would underflow).
Eigen::VectorXd BarycentricWeights(const Eigen::VectorXd& z) {
  const int n = static_cast<int>(z.size());
  Eigen::VectorXd log_abs(n), sign(n);
  for (int j = 0; j < n; ++j) {
    log_abs[j] = 0.0;
    sign[j] = 1.0;
    for (int k = 0; k < n; ++k) {
      if (k == j) continue;
      const double d = z[j] - z[k];
      log_abs[j] -= std::log(std::abs(d));
      if (d < 0) sign[j] = -sign[j];
    }
  }
  const double top = log_abs.maxCoeff();
  Eigen::VectorXd w(n);
  for (int j = 0; j < n; ++j) w[j] = sign[j] * std::exp(log_abs[j] - top);
  return w;
}

}  // namespace

MembraneBoundary::MembraneBoundary(const Eigen::Matrix2Xd& X, const MeridianSpectral& sp)
    : n_(sp.intervals()), nodes_(X), theta_(sp.theta()) {
  if (X.cols() != n_ + 1) throw std::invalid_argument("MembraneBoundary: wrong number of nodes");
  ax_ = std::make_shared<Eigen::VectorXd>(sp.Coefficients(X.row(0).transpose(), Parity::kEven));
  br_ = std::make_shared<Eigen::VectorXd>(sp.Coefficients(X.row(1).transpose(), Parity::kOdd));
  for (int e = 0; e < n_; ++e)
    elements_.push_back(std::make_shared<SpectralElement>(ax_, br_, theta_[e], theta_[e + 1]));
  z_.resize(n_ + 1);
  sin_theta_.resize(n_ + 1);
  for (int j = 0; j <= n_; ++j) {
    z_[j] = std::cos(theta_[j]);
    sin_theta_[j] = std::sin(theta_[j]);
  }
  // Chebyshev-Lobatto points: w_j = (-1)^j, halved at the ends. The interior points (for
  // sin(theta) times a polynomial) get theirs computed.
  w_even_.resize(n_ + 1);
  for (int j = 0; j <= n_; ++j) w_even_[j] = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == n_) ? 0.5 : 1.0);
  w_odd_ = Eigen::VectorXd::Zero(n_ + 1);
  if (n_ >= 2) w_odd_.segment(1, n_ - 1) = BarycentricWeights(z_.segment(1, n_ - 1));
}

CurvePoint MembraneBoundary::At(double theta) const { return SeriesPoint(*ax_, *br_, theta); }

void MembraneBoundary::Cardinal(double theta, double* even, double* odd) const {
  const double z = std::cos(theta), s = std::sin(theta);
  // Even: polynomial in z through all nodes.
  double sum = 0.0;
  int hit = -1;
  for (int j = 0; j <= n_; ++j) {
    const double d = z - z_[j];
    if (d == 0.0) { hit = j; break; }
    even[j] = w_even_[j] / d;
    sum += even[j];
  }
  if (hit >= 0) {
    for (int j = 0; j <= n_; ++j) even[j] = (j == hit) ? 1.0 : 0.0;
  } else {
    for (int j = 0; j <= n_; ++j) even[j] /= sum;
  }
  // Odd: sin(theta) times the polynomial through the interior nodes of field/sin(theta_j).
  odd[0] = odd[n_] = 0.0;
  hit = -1;
  sum = 0.0;
  for (int j = 1; j < n_; ++j) {
    const double d = z - z_[j];
    if (d == 0.0) { hit = j; break; }
    odd[j] = w_odd_[j] / d;
    sum += odd[j];
  }
  for (int j = 1; j < n_; ++j)
    odd[j] = (hit >= 0 ? (j == hit ? 1.0 : 0.0) : odd[j] / sum) * s / sin_theta_[j];
}

double MembraneBoundary::Volume() const {
  double v = 0.0;
  ForEachQuadraturePoint([&](double, const CurvePoint& p, double w) {
    v -= M_PI * p.x.y() * p.x.y() * p.dx.x() * w;
  });
  return v;
}

Eigen::VectorXd MembraneBoundary::VolumeGradient() const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2 * (n_ + 1));
  std::vector<double> even(n_ + 1), odd(n_ + 1);
  ForEachQuadraturePoint([&](double theta, const CurvePoint& p, double weight) {
    Cardinal(theta, even.data(), odd.data());
    // dV = 2 pi int r (dx r_theta - dr x_theta) dtheta.
    const double w = 2.0 * M_PI * p.x.y() * weight;
    for (int j = 0; j <= n_; ++j) {
      g[2 * j] += w * p.dx.y() * even[j];
      g[2 * j + 1] -= w * p.dx.x() * odd[j];
    }
  });
  return g;
}

Eigen::MatrixXd AssembleMembraneSingleLayer(const std::vector<Eigen::Vector2d>& targets,
                                            const std::vector<int>& target_node,
                                            const MembraneBoundary& m,
                                            const QuadratureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("QuadratureOptions: " + error);
  const int n = m.intervals(), T = static_cast<int>(targets.size());
  // Far elements use the same far_points samples for every target: their positions, weights and
  // cardinal rows are computed once, the kernel samples are collected per target, and the
  // spreading onto the nodes becomes two matrix products (the O(N) cost per sample otherwise).
  const GaussRule& rule = GaussLegendre(options.far_points);
  const FarRuleSamples far(m, n, rule);
  const int qe = far.points, Q = n * qe;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor card_even(Q, n + 1), card_odd(Q, n + 1);  // rows written by Cardinal
  for (int e = 0; e < n; ++e) {
    const auto& el = static_cast<const SpectralElement&>(m.element(e));
    for (int k = 0; k < qe; ++k)
      m.Cardinal(el.theta(rule.nodes[k]), card_even.row(e * qe + k).data(),
                 card_odd.row(e * qe + k).data());
  }
  RowMajor samples_x(2 * T, Q);  // kernel column for f_x (rows zeroed where not all are far)
  RowMajor samples_r(2 * T, Q);  // kernel column for f_r
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * T, 2 * (n + 1));
  std::vector<double> even(n + 1), odd(n + 1);
  int row = 0;
  const SpectralElement* element = nullptr;
  auto sink = [&](double t, const StokesletPolicy::Block& k) {
    m.Cardinal(element->theta(t), even.data(), odd.data());
    for (int j = 0; j <= n; ++j) {
      A.block<2, 1>(row, 2 * j) += k.col(0) * even[j];
      A.block<2, 1>(row, 2 * j + 1) += k.col(1) * odd[j];
    }
  };
  ElementQuadrature<StokesletPolicy, decltype(sink)> quadrature(options, sink);
  // A target's far samples are gathered and evaluated together (EvaluateRingStokeslets).
  std::vector<int> far_elements;
  RingSources sources;
  RingStokeslets kernel;
  for (int i = 0; i < T; ++i) {
    row = 2 * i;
    const int node = target_node.empty() ? -1 : target_node[i];
    far_elements.clear();
    for (int e = 0; e < n; ++e) {
      element = static_cast<const SpectralElement*>(&m.element(e));
      const double t_self = node == e ? -1.0 : node == e + 1 ? 1.0 : std::nan("");
      const bool is_far = std::isnan(t_self) && IsFar(options, targets[i], far.mid[e], far.len[e]);
      if (is_far)
        far_elements.push_back(e);
      else
        quadrature.Integrate(*element, targets[i], t_self);
    }
    const int count = static_cast<int>(far_elements.size()) * qe;
    if (count < Q) {
      samples_x.middleRows<2>(row).setZero();
      samples_r.middleRows<2>(row).setZero();
    }
    far.Gather(far_elements, &sources);
    EvaluateRingStokeslets(targets[i], sources, &kernel);
    for (int f = 0; f < static_cast<int>(far_elements.size()); ++f)
      for (int k = 0; k < qe; ++k) {
        const int q = far_elements[f] * qe + k, l = f * qe + k;
        samples_x(row, q) = kernel.xx[l];
        samples_x(row + 1, q) = kernel.sx[l];
        samples_r(row, q) = kernel.xs[l];
        samples_r(row + 1, q) = kernel.ss[l];
      }
  }
  const Eigen::MatrixXd far_x = samples_x * card_even, far_r = samples_r * card_odd;
  for (int j = 0; j <= n; ++j) {
    A.col(2 * j) += far_x.col(j);
    A.col(2 * j + 1) += far_r.col(j);
  }
  return A / (8.0 * M_PI);
}

}  // namespace capfit
