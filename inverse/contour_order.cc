#include "inverse/contour_order.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace capfit {
namespace {

// Squared distances are compared in the nearest-neighbour chain; 2-opt needs true lengths.
double Distance(const Eigen::Matrix2Xd& p, int i, int j) { return (p.col(i) - p.col(j)).norm(); }

std::vector<int> NearestNeighbourChain(const Eigen::Matrix2Xd& p, int start) {
  const int n = static_cast<int>(p.cols());
  std::vector<int> chain{start};
  std::vector<bool> used(n, false);
  used[start] = true;
  for (int k = 1; k < n; ++k) {
    const int last = chain.back();
    int best = -1;
    double best_d2 = 0.0;
    for (int j = 0; j < n; ++j) {
      if (used[j]) continue;
      const double d2 = (p.col(j) - p.col(last)).squaredNorm();
      if (best < 0 || d2 < best_d2) best = j, best_d2 = d2;
    }
    used[best] = true;
    chain.push_back(best);
  }
  return chain;
}

// 2-opt on a closed tour of tour.size() nodes; node `free_node` (if >= 0) is a dummy at zero
// distance from every point, which turns the open-path problem into a tour.
void TwoOpt(const Eigen::Matrix2Xd& p, int free_node, std::vector<int>* tour) {
  std::vector<int>& t = *tour;
  const int m = static_cast<int>(t.size());
  const auto d = [&](int a, int b) {
    return (a == free_node || b == free_node) ? 0.0 : Distance(p, a, b);
  };
  // Each improving move shortens the tour, so the loop ends; the pass cap only bounds the cost
  // on pathological input.
  for (int pass = 0; pass < m; ++pass) {
    bool improved = false;
    for (int i = 0; i + 2 < m; ++i) {
      for (int j = i + 2; j < m; ++j) {
        const int a = t[i], b = t[i + 1], c = t[j], e = t[(j + 1) % m];
        if (e == a) continue;  // the two edges are adjacent through a
        const double old_length = d(a, b) + d(c, e);
        if (d(a, c) + d(b, e) < old_length * (1.0 - 1e-12)) {
          std::reverse(t.begin() + i + 1, t.begin() + j + 1);
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
}

int IndexOfLargestX(const Eigen::Matrix2Xd& p) {
  Eigen::Index i = 0;
  p.row(0).maxCoeff(&i);
  return static_cast<int>(i);
}

}  // namespace

std::vector<int> ContourOrder(const Eigen::Matrix2Xd& points, bool closed, double scale) {
  const int n = static_cast<int>(points.cols());
  if (n < 3) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    return order;
  }
  // The skeleton: every point when scale is 0, else points at least scale apart (greedy, from
  // the front pole), whose spacing is then large against the noise.
  std::vector<int> skeleton{IndexOfLargestX(points)};
  for (int i = 0; i < n; ++i) {
    bool far = true;
    for (int k : skeleton)
      if ((points.col(i) - points.col(k)).squaredNorm() < scale * scale ||
          points.col(i) == points.col(k)) {
        far = false;
        break;
      }
    if (far) skeleton.push_back(i);
  }
  const Eigen::Matrix2Xd nodes = points(Eigen::all, skeleton);
  const int m = static_cast<int>(skeleton.size());
  std::vector<int> tour = NearestNeighbourChain(nodes, 0);
  if (closed) {
    TwoOpt(nodes, -1, &tour);
  } else {
    tour.push_back(m);  // the dummy node closes the path into a tour
    TwoOpt(nodes, m, &tour);
    const auto dummy = std::find(tour.begin(), tour.end(), m);
    std::rotate(tour.begin(), dummy + 1, tour.end());
    tour.pop_back();
  }
  if (m == n) {
    for (int& k : tour) k = skeleton[k];
    return tour;
  }
  // Every point at the arc length of its projection on the nearest edge of the skeleton's path
  // (an open path's end edges extended beyond its ends), in the order of that arc length.
  const int edges = closed ? m : m - 1;
  std::vector<double> start(edges + 1, 0.0);
  for (int e = 0; e < edges; ++e)
    start[e + 1] = start[e] + (nodes.col(tour[(e + 1) % m]) - nodes.col(tour[e])).norm();
  std::vector<std::pair<double, int>> along(n);
  for (int i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity(), at = 0.0;
    for (int e = 0; e < edges; ++e) {
      const Eigen::Vector2d a = nodes.col(tour[e]), d = nodes.col(tour[(e + 1) % m]) - a;
      const double length2 = d.squaredNorm();
      double t = length2 > 0 ? (points.col(i) - a).dot(d) / length2 : 0.0;
      if (closed || e > 0) t = std::max(t, 0.0);
      if (closed || e + 1 < edges) t = std::min(t, 1.0);
      const double d2 = (a + t * d - points.col(i)).squaredNorm();
      if (d2 < best) best = d2, at = start[e] + t * std::sqrt(length2);
    }
    along[i] = {at, i};
  }
  std::stable_sort(along.begin(), along.end());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = along[i].second;
  return order;
}

}  // namespace capfit
