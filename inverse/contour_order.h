// Contour order of digitised points given in arbitrary order (docs/profiles.md, "Ordering"):
// the points are chained by nearest neighbours and cleaned by 2-opt moves (reversals that
// shorten the path), i.e. the order is a locally shortest path (open, for a half-profile; a
// closed tour for a full outline); for dense noisy points, of a skeleton at the noise's scale, on
// which the other points are projected. It is the contour order when the spacing of neighbouring
// points is small against the distance between distinct branches of the contour (the two sides
// of a parachute rim, the front and rear poles). Unlike ordering by angle about the centroid it
// does not need a star-shaped outline, so parachutes are ordered correctly.
#ifndef CAPFIT_INVERSE_CONTOUR_ORDER_H_
#define CAPFIT_INVERSE_CONTOUR_ORDER_H_

#include <Eigen/Core>
#include <vector>

namespace capfit {

// Contour order of points given in arbitrary order (the header comment): indices into the
// columns of points. closed = false: an open path (a half-profile), starting at one of its ends;
// closed = true: a closed tour (a full outline). Expects finite points. scale > 0 orders dense,
// noisy points: a skeleton of points at least scale apart is ordered, and every point follows
// the arc length of its projection on the skeleton's path (within the noise, the points of a
// dense outline are a band in which a shortest path would zigzag and double back).
std::vector<int> ContourOrder(const Eigen::Matrix2Xd& points, bool closed, double scale = 0.0);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_CONTOUR_ORDER_H_
