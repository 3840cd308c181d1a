#ifndef CAPFIT_INVERSE_SHAPE_PREDICTOR_H_
#define CAPFIT_INVERSE_SHAPE_PREDICTOR_H_

// The start of a profile's warm solve in a fit: the steady shape at the new parameters predicted
// to first order from the steady shapes solved nearby. With q = (alpha, law parameter, eps) of
// one profile and Z its steady shape (material nodes and U),
//   Z(q) ~ Z(q_b) + D (q - q_b),
// q_b the nearest solved point and D = dZ/dq by least squares over the points solved within
// kNeighbourhood of q_b: the points of a forward-difference Jacobian around q_b, which make D
// the forward-difference sensitivity (to O(h)). A Newton iteration started there converges in
// the few iterations of a step of the size of the prediction's error, O(|q - q_b|^2), where the
// shape at q_b alone is O(|q - q_b|) away. Shapes on other nodes (another N, node map or wall)
// or of another law kind do not enter D. The predictor is a value: it holds the solutions it was
// given, nothing else (no solver, no hidden state).
#include <deque>

#include "forward/capsule.h"

namespace capfit {

struct ShapeStart {
  CapsuleSolution nearest;    // the nearest steady solution (empty: none kept)
  CapsuleSolution predicted;  // nearest, its nodes and U moved along D to p, at p.eps
  bool moved = false;         // predicted differs from nearest (D known and q != q_b)
};

class ShapePredictor {
 public:
  static constexpr size_t kKept = 12;             // the newest steady solutions kept
  static constexpr double kNeighbourhood = 1e-2;  // in the scaled distance below

  // Keeps a steady solution (anything else is ignored); the oldest beyond kKept is dropped.
  void Add(const CapsuleSolution& s);
  void Clear() { kept_.clear(); }
  bool empty() const { return kept_.empty(); }

  ShapeStart StartFor(const CapsuleParameters& p) const;

  // (q - q_b) in the units D is estimated in: alpha in max(|alpha_b|, 0.01), the law parameter in
  // max(|param_b|, 0.1), eps relative to max(eps_b, 1e-3).
  static Eigen::Vector3d ScaledDifference(const CapsuleParameters& q, const CapsuleParameters& b);

 private:
  std::deque<CapsuleSolution> kept_;  // newest last
};

}  // namespace capfit

#endif  // CAPFIT_INVERSE_SHAPE_PREDICTOR_H_
