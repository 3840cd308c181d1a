// Plane segment predicates shared by the profile kernels: orientation, closed-segment
// intersection (touching and collinear overlap count), the crossing point of two segments that
// cross properly, and the squared distance from a point to a segment. Exact-zero tests on the
// orientation determinants, so touching is detected where it is exact in floating point (points
// on the axis); its includers are compiled without floating-point contraction
// (inverse/CMakeLists.txt).
#ifndef CAPFIT_INVERSE_SEGMENTS_H_
#define CAPFIT_INVERSE_SEGMENTS_H_

#include <Eigen/Core>
#include <algorithm>

namespace capfit {
namespace segments {

// (b - a) x (c - a): > 0 when c is to the left of a->b.
inline double Orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                          const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// p collinear with a-b: is it within the segment's bounding box?
inline bool WithinBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

inline bool Intersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                      const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
  const double d1 = Orientation(q1, q2, p1), d2 = Orientation(q1, q2, p2);
  const double d3 = Orientation(p1, p2, q1), d4 = Orientation(p1, p2, q2);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && WithinBox(q1, q2, p1)) || (d2 == 0 && WithinBox(q1, q2, p2)) ||
         (d3 == 0 && WithinBox(p1, p2, q1)) || (d4 == 0 && WithinBox(p1, p2, q2));
}

// Proper crossing (each segment strictly separates the other's end points): writes the point.
inline bool Crossing(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                     const Eigen::Vector2d& q1, const Eigen::Vector2d& q2, Eigen::Vector2d* at) {
  const double d1 = Orientation(q1, q2, p1), d2 = Orientation(q1, q2, p2);
  const double d3 = Orientation(p1, p2, q1), d4 = Orientation(p1, p2, q2);
  if (!((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) || !((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return false;
  *at = p1 + d1 / (d1 - d2) * (p2 - p1);
  return true;
}

// The squared distance: its square root is the distance to the last bit (Eigen's norm() is the
// square root of squaredNorm()).
inline double PointSegmentSquaredDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                          const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

}  // namespace segments
}  // namespace capfit

#endif  // CAPFIT_INVERSE_SEGMENTS_H_
