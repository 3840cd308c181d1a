#include "inverse/profile_metrics.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "forward/gsl_errors.h"
#include "inverse/profile_geometry.h"
#include "inverse/segments.h"

namespace capfit {
namespace {

void SetMessage(std::string* message, const std::string& text) {
  if (message) *message = text;
}

// The distance of points to a polyline: the least over its segments, found among runs of kRun
// segments by their bounding boxes. A run is passed over only when its box lies farther than the
// nearest segment found by more than any round-off of that distance (1e-12 R), so the result is
// the brute-force minimum to the last bit. Along a meridian, a point's nearest segment is in its
// nearest box or one beside it: a query visits a few runs rather than every segment.
class PolylineDistance {
 public:
  explicit PolylineDistance(const Eigen::Matrix2Xd& c) : c_(c) {
    const Eigen::Index segments = std::max<Eigen::Index>(c.cols() - 1, 0);
    for (Eigen::Index j = 0; j < segments; j += kRun) {
      const Eigen::Index end = std::min(j + kRun, segments);  // last point of the run
      const auto points = c.middleCols(j, end - j + 1);
      runs_.push_back({j, end, points.rowwise().minCoeff(), points.rowwise().maxCoeff()});
    }
    bound_.resize(runs_.size());
  }
  double operator()(const Eigen::Vector2d& p) const {
    // Squared distances, one square root at the end: sqrt is monotone and correctly rounded, so
    // the square root of the least is the least of the square roots.
    double best = (p - c_.col(0)).squaredNorm();
    const auto visit = [&](const Run& r) {
      for (Eigen::Index j = r.first; j < r.end; ++j)
        best = std::min(best, segments::PointSegmentSquaredDistance(p, c_.col(j), c_.col(j + 1)));
    };
    std::vector<double>& bound = bound_;
    size_t nearest = 0;
    for (size_t k = 0; k < runs_.size(); ++k) {
      const Eigen::Vector2d out =
          (runs_[k].lo - p).cwiseMax(p - runs_[k].hi).cwiseMax(Eigen::Vector2d::Zero());
      bound[k] = out.norm();
      if (bound[k] < bound[nearest]) nearest = k;
    }
    if (runs_.empty()) return std::sqrt(best);
    visit(runs_[nearest]);
    for (size_t k = 0; k < runs_.size(); ++k)
      if (k != nearest && bound[k] <= std::sqrt(best) + 1e-12) visit(runs_[k]);
    return std::sqrt(best);
  }

 private:
  static constexpr Eigen::Index kRun = 16;
  struct Run {
    Eigen::Index first, end;  // segments first..end-1
    Eigen::Vector2d lo, hi;   // the box of their points
  };
  const Eigen::Matrix2Xd& c_;
  std::vector<Run> runs_;
  mutable std::vector<double> bound_;  // per query: each run's box distance
};

// (1/L) integral over `from` of d_to^2 ds by the trapezoid rule on from's points.
double MeanSquareDistance(const Eigen::Matrix2Xd& from, const Eigen::Matrix2Xd& to) {
  const Eigen::Index n = from.cols();
  const PolylineDistance distance(to);
  Eigen::VectorXd d2(n);
  for (Eigen::Index i = 0; i < n; ++i) d2[i] = std::pow(distance(from.col(i)), 2);
  double integral = 0.0, length = 0.0;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double ds = (from.col(i + 1) - from.col(i)).norm();
    integral += 0.5 * ds * (d2[i] + d2[i + 1]);
    length += ds;
  }
  return integral / length;
}

double LargestDistance(const Eigen::Matrix2Xd& from, const Eigen::Matrix2Xd& to) {
  const PolylineDistance distance(to);
  double d = 0.0;
  for (Eigen::Index i = 0; i < from.cols(); ++i) d = std::max(d, distance(from.col(i)));
  return d;
}

// One edge of the chain boundary(A) - boundary(B): its contribution to the winding-number
// difference of the points below it.
struct WindingEdge {
  Eigen::Vector2d p, q;
  int weight;
};

void AddPolygonEdges(const Eigen::Matrix2Xd& polygon, int sign, std::vector<WindingEdge>* edges) {
  const Eigen::Index m = polygon.cols();
  double twice_area = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Index j = (i + 1) % m;
    twice_area += polygon(0, i) * polygon(1, j) - polygon(0, j) * polygon(1, i);
  }
  // For a counter-clockwise boundary the edges above an interior point run towards -x.
  const int orientation = twice_area > 0 ? 1 : -1;
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Vector2d p = polygon.col(i), q = polygon.col((i + 1) % m);
    if (p.x() == q.x()) continue;  // vertical edges bound no slab
    edges->push_back({p, q, sign * orientation * (q.x() < p.x() ? 1 : -1)});
  }
}

// The abscissae where a polygon crosses itself (a noisy profile's loops; none for a simple one).
// They do not move with the model's offset but by it, so the offset search finds them once.
std::vector<double> OwnCrossings(const Eigen::Matrix2Xd& polygon) {
  std::vector<WindingEdge> edges;
  AddPolygonEdges(polygon, 1, &edges);
  std::vector<double> xs;
  for (size_t i = 0; i < edges.size(); ++i) {
    for (size_t j = i + 1; j < edges.size(); ++j) {
      Eigen::Vector2d at;
      if (segments::Crossing(edges[i].p, edges[i].q, edges[j].p, edges[j].q, &at))
        xs.push_back(at.x());
    }
  }
  return xs;
}

// |A sym. diff. B| = integral of |w_A - w_B| (header comment), exact for polygons. `own`: the
// polygons' own crossings (OwnCrossings, where they are allowed to cross themselves), which are
// abscissae too: within a slab no two edges may change places, or the gaps at mid-slab are not
// the slab's trapezoids.
double SymmetricDifferenceArea(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b,
                               std::vector<double> xs) {
  std::vector<WindingEdge> edges;
  AddPolygonEdges(a, 1, &edges);
  const size_t edges_of_a = edges.size();
  AddPolygonEdges(b, -1, &edges);
  for (Eigen::Index i = 0; i < a.cols(); ++i) xs.push_back(a(0, i));
  for (Eigen::Index i = 0; i < b.cols(); ++i) xs.push_back(b(0, i));
  for (size_t i = 0; i < edges_of_a; ++i) {
    for (size_t j = edges_of_a; j < edges.size(); ++j) {
      Eigen::Vector2d at;
      if (segments::Crossing(edges[i].p, edges[i].q, edges[j].p, edges[j].q, &at))
        xs.push_back(at.x());
    }
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  double area = 0.0;
  std::vector<std::pair<double, int>> stack;  // (r at mid-slab, weight)
  for (size_t k = 0; k + 1 < xs.size(); ++k) {
    const double xm = 0.5 * (xs[k] + xs[k + 1]);
    stack.clear();
    for (const WindingEdge& e : edges) {
      if (std::min(e.p.x(), e.q.x()) < xm && xm < std::max(e.p.x(), e.q.x()))
        stack.emplace_back(e.p.y() + (xm - e.p.x()) / (e.q.x() - e.p.x()) * (e.q.y() - e.p.y()),
                           e.weight);
    }
    std::sort(stack.begin(), stack.end(), [](const auto& u, const auto& v) { return u.first > v.first; });
    int w = 0;
    double column = 0.0;
    for (size_t j = 0; j + 1 < stack.size(); ++j) {
      w += stack[j].second;
      column += std::abs(w) * (stack[j].first - stack[j + 1].first);
    }
    area += (xs[k + 1] - xs[k]) * column;
  }
  return area;
}

double ExtentMidpoint(const Eigen::Matrix2Xd& p) {
  return 0.5 * (p.row(0).maxCoeff() + p.row(0).minCoeff());
}

Eigen::Matrix2Xd Shifted(Eigen::Matrix2Xd p, double dx) {
  p.row(0).array() += dx;
  return p;
}

double DescriptorDistance(const ProfileDescriptors& a, const ProfileDescriptors& b,
                          const DescriptorOptions& o) {
  return std::sqrt(o.weight_Lx * std::pow(a.Lx - b.Lx, 2) + o.weight_Lfr * std::pow(a.Lfr - b.Lfr, 2) +
                   o.weight_Ly * std::pow(a.Ly - b.Ly, 2) + o.weight_Cr * std::pow(a.Cr - b.Cr, 2));
}

struct Objective {
  std::function<double(double)> f;
  int evaluations = 0;
  double operator()(double dx) {
    ++evaluations;
    return f(dx);
  }
  static double Thunk(double dx, void* self) { return (*static_cast<Objective*>(self))(dx); }
};

// Coarse samples, then Brent from the best sample's bracket (header comment).
void MinimiseOverOffset(const ProfileDistanceOptions& o, double dx0, Objective* objective,
                        ProfileDistance* out) {
  const int k_max = o.coarse_samples - 1;
  std::vector<double> dx(o.coarse_samples), f(o.coarse_samples);
  for (int k = 0; k <= k_max; ++k) {
    dx[k] = dx0 - o.offset_range + 2.0 * o.offset_range * k / k_max;
    f[k] = (*objective)(dx[k]);
  }
  const int best = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
  out->offset = dx[best];
  out->value = f[best];
  out->status = ProfileStatus::kOk;
  if (best == 0 || best == k_max) {
    out->status = ProfileStatus::kNotConverged;
    out->message = "the best offset is at the edge of the search range dx0 +- " +
                   std::to_string(o.offset_range) + " R; widen offset_range";
    return;
  }
  if (!(f[best + 1] > f[best])) {
    out->message = "flat minimum: the offset is known to the coarse spacing only";
    return;
  }
  SilenceGslErrors();
  std::unique_ptr<gsl_min_fminimizer, decltype(&gsl_min_fminimizer_free)> brent(
      gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent), gsl_min_fminimizer_free);
  gsl_function F{&Objective::Thunk, objective};
  if (!brent || gsl_min_fminimizer_set_with_values(brent.get(), &F, dx[best], f[best],
                                                   dx[best - 1], f[best - 1], dx[best + 1],
                                                   f[best + 1]) != GSL_SUCCESS) {
    out->message = "GSL could not start Brent's minimiser; the coarse optimum is kept";
    return;
  }
  bool converged = false;
  for (int it = 0; it < o.max_iterations && !converged; ++it) {
    if (gsl_min_fminimizer_iterate(brent.get()) != GSL_SUCCESS) break;
    converged = gsl_min_test_interval(gsl_min_fminimizer_x_lower(brent.get()),
                                      gsl_min_fminimizer_x_upper(brent.get()),
                                      o.offset_tolerance, 0.0) == GSL_SUCCESS;
  }
  out->offset = gsl_min_fminimizer_x_minimum(brent.get());
  out->value = gsl_min_fminimizer_f_minimum(brent.get());
  if (!converged) {
    out->status = ProfileStatus::kNotConverged;
    out->message = "Brent's minimiser did not reach offset_tolerance in max_iterations";
  }
}

}  // namespace

const char* ToString(ProfileMetric m) {
  switch (m) {
    case ProfileMetric::kRmsClosestPoint: return "rms_closest_point";
    case ProfileMetric::kSymmetricRms: return "symmetric_rms";
    case ProfileMetric::kHausdorff: return "hausdorff";
    case ProfileMetric::kSymmetricDifferenceArea: return "symmetric_difference_area";
    case ProfileMetric::kDescriptors: return "descriptors";
  }
  return "rms_closest_point";
}

bool ParseProfileMetric(const std::string& name, ProfileMetric* metric) {
  for (ProfileMetric m : kProfileMetrics)
    if (name == ToString(m)) {
      *metric = m;
      return true;
    }
  return false;
}

bool DescriptorOptions::IsValid(std::string* error) const {
  if (!(pole_fit_fraction > 0 && pole_fit_fraction <= 1)) {
    SetMessage(error, "DescriptorOptions: pole_fit_fraction must be in (0, 1]");
    return false;
  }
  for (double w : {weight_Lx, weight_Lfr, weight_Ly, weight_Cr}) {
    if (!(w >= 0) || !std::isfinite(w)) {
      SetMessage(error, "DescriptorOptions: weights must be non-negative and finite");
      return false;
    }
  }
  if (weight_Lx + weight_Lfr + weight_Ly + weight_Cr == 0) {
    SetMessage(error, "DescriptorOptions: at least one weight must be positive");
    return false;
  }
  return true;
}

ProfileDescriptors ComputeDescriptors(const Eigen::Matrix2Xd& half_profile,
                                      const DescriptorOptions& options) {
  ProfileDescriptors out;
  if (!options.IsValid(&out.message)) {
    out.status = ProfileStatus::kInvalidOptions;
    return out;
  }
  out.status = CheckProfilePoints(half_profile, &out.message);
  if (out.status != ProfileStatus::kOk) return out;
  const Eigen::Matrix2Xd p = OrientFrontFirst(half_profile);
  const Eigen::Index n = p.cols();
  const double r_max = p.row(1).maxCoeff();
  // The rear end's points within the window, fitted in r/window (conditioning).
  const double window = options.pole_fit_fraction * r_max;
  Eigen::Index first = n - 1;
  while (first > 0 && std::abs(p(1, first - 1)) <= window) --first;
  const Eigen::Index m = n - first;
  if (m < 3) {
    out.status = ProfileStatus::kTooFewPoints;
    out.message = "the rear-pole curvature fit needs 3 points with r <= " +
                  std::to_string(window) + ", got " + std::to_string(m) +
                  " (raise pole_fit_fraction or resample)";
    return out;
  }
  Eigen::MatrixXd design(m, 3);
  Eigen::VectorXd x(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double rho2 = std::pow(p(1, first + i) / window, 2);
    design.row(i) << 1.0, rho2, rho2 * rho2;
    x[i] = p(0, first + i);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < 3) {
    out.status = ProfileStatus::kTooFewPoints;
    out.message = "the rear-pole points do not determine the curvature (repeated r values)";
    return out;
  }
  out.Cr = 2.0 * qr.solve(x)[1] / (window * window);
  out.Lx = p.row(0).maxCoeff() - p.row(0).minCoeff();
  out.Ly = 2.0 * r_max;
  out.Lfr = p(0, 0) - p(0, n - 1);
  return out;
}

bool ProfileDistanceOptions::IsValid(std::string* error) const {
  if (!std::isfinite(offset)) {
    SetMessage(error, "ProfileDistanceOptions: offset must be finite");
    return false;
  }
  if (!(offset_range > 0) || !std::isfinite(offset_range)) {
    SetMessage(error, "ProfileDistanceOptions: offset_range must be positive and finite");
    return false;
  }
  if (!(crossing_scale >= 0) || !std::isfinite(crossing_scale)) {
    SetMessage(error, "ProfileDistanceOptions: crossing_scale must be finite and >= 0");
    return false;
  }
  if (coarse_samples < 3 || coarse_samples % 2 == 0) {
    SetMessage(error, "ProfileDistanceOptions: coarse_samples must be odd and at least 3");
    return false;
  }
  if (!(offset_tolerance > 0) || max_iterations < 1) {
    SetMessage(error, "ProfileDistanceOptions: offset_tolerance and max_iterations must be positive");
    return false;
  }
  return descriptors.IsValid(error);
}

ProfileDistance ComputeProfileDistance(const Eigen::Matrix2Xd& measured,
                                       const Eigen::Matrix2Xd& model,
                                       const ProfileDistanceOptions& options) {
  ProfileDistance out;
  if (!options.IsValid(&out.message)) {
    out.status = ProfileStatus::kInvalidOptions;
    return out;
  }
  for (const Eigen::Matrix2Xd* p : {&measured, &model}) {
    out.status = CheckProfilePoints(*p, &out.message);
    if (out.status != ProfileStatus::kOk) {
      out.message = (p == &measured ? "measured profile: " : "model profile: ") + out.message;
      return out;
    }
  }
  const double dx0 = ExtentMidpoint(measured) - ExtentMidpoint(model);
  if (options.metric == ProfileMetric::kDescriptors) {
    const ProfileDescriptors dm = ComputeDescriptors(measured, options.descriptors);
    const ProfileDescriptors ds = ComputeDescriptors(model, options.descriptors);
    for (const ProfileDescriptors* d : {&dm, &ds}) {
      if (d->status != ProfileStatus::kOk) {
        out.status = d->status;
        out.message = (d == &dm ? "measured profile: " : "model profile: ") + d->message;
        return out;
      }
    }
    out.value = DescriptorDistance(dm, ds, options.descriptors);
    out.offset = options.optimise_offset ? dx0 : options.offset;
    out.evaluations = 1;
    return out;
  }
  Objective objective;
  switch (options.metric) {
    case ProfileMetric::kRmsClosestPoint:
      objective.f = [&](double dx) { return std::sqrt(MeanSquareDistance(measured, Shifted(model, dx))); };
      break;
    case ProfileMetric::kSymmetricRms:
      objective.f = [&](double dx) {
        const Eigen::Matrix2Xd s = Shifted(model, dx);
        return std::sqrt(0.5 * (MeanSquareDistance(measured, s) + MeanSquareDistance(s, measured)));
      };
      break;
    case ProfileMetric::kHausdorff:
      objective.f = [&](double dx) {
        const Eigen::Matrix2Xd s = Shifted(model, dx);
        return std::max(LargestDistance(measured, s), LargestDistance(s, measured));
      };
      break;
    case ProfileMetric::kSymmetricDifferenceArea: {
      for (const Eigen::Matrix2Xd* p : {&measured, &model}) {
        if (!IsSimpleMeridian(*p, options.crossing_scale)) {
          out.status = ProfileStatus::kNotSimple;
          out.message = std::string(p == &measured ? "measured" : "model") +
                        " profile: the meridian polygon intersects itself beyond the crossing "
                        "scale, so its region and the symmetric difference are undefined";
          return out;
        }
      }
      const Eigen::Matrix2Xd a = MeridianPolygon(measured), b = MeridianPolygon(model);
      const bool loops = options.crossing_scale > 0;
      objective.f = [a, b, own_a = loops ? OwnCrossings(a) : std::vector<double>{},
                     own_b = loops ? OwnCrossings(b) : std::vector<double>{}](double dx) {
        std::vector<double> own = own_a;
        for (double x : own_b) own.push_back(x + dx);
        return SymmetricDifferenceArea(a, Shifted(b, dx), std::move(own));
      };
      break;
    }
    case ProfileMetric::kDescriptors: break;  // handled above
  }
  if (options.optimise_offset) {
    MinimiseOverOffset(options, dx0, &objective, &out);
  } else {
    out.offset = options.offset;
    out.value = objective(options.offset);
    out.status = ProfileStatus::kOk;
  }
  out.evaluations = objective.evaluations;
  return out;
}

Eigen::VectorXd PointDistances(const Eigen::Matrix2Xd& measured, const Eigen::Matrix2Xd& model,
                               double dx) {
  const Eigen::Matrix2Xd shifted = Shifted(model, dx);
  Eigen::VectorXd d(measured.cols());
  const PolylineDistance distance(shifted);
  for (Eigen::Index i = 0; i < measured.cols(); ++i) d[i] = distance(measured.col(i));
  return d;
}

}  // namespace capfit
