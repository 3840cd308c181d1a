#include "inverse/shape_predictor.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

namespace capfit {
namespace {

// The same representation of the shape: the nodes' N and material angles, the wall and the law
// kind, so that node i of one is node i of the other.
bool SameNodes(const CapsuleSolution& a, const CapsuleSolution& b) {
  return a.nodes.cols() == b.nodes.cols() && a.map.strength == b.map.strength &&
         a.map.center == b.map.center && a.map.width == b.map.width && a.wall_h == b.wall_h &&
         a.parameters.law.index() == b.parameters.law.index() &&
         a.parameters.size == b.parameters.size && a.parameters.bending == b.parameters.bending;
}

// Z: the nodes, then U.
Eigen::VectorXd Stacked(const CapsuleSolution& s) {
  Eigen::VectorXd z(s.nodes.size() + 1);
  z.head(s.nodes.size()) = Eigen::Map<const Eigen::VectorXd>(s.nodes.data(), s.nodes.size());
  z[s.nodes.size()] = s.U;
  return z;
}

}  // namespace

Eigen::Vector3d ShapePredictor::ScaledDifference(const CapsuleParameters& q,
                                                 const CapsuleParameters& b) {
  const double pb = LawParameter(b.law);
  return {(q.alpha - b.alpha) / std::max(std::abs(b.alpha), 0.01),
          (LawParameter(q.law) - pb) / std::max(std::abs(pb), 0.1),
          (q.eps - b.eps) / std::max(b.eps, 1e-3)};
}

void ShapePredictor::Add(const CapsuleSolution& s) {
  if (s.status != SolveStatus::kSteady || s.nodes.cols() < 2) return;
  if (kept_.size() == kKept) kept_.pop_front();
  kept_.push_back(s);
}

ShapeStart ShapePredictor::StartFor(const CapsuleParameters& p) const {
  ShapeStart out;
  if (kept_.empty()) return out;
  // The nearest, the newest among equals.
  const CapsuleSolution* base = nullptr;
  double nearest = 0.0;
  for (auto s = kept_.rbegin(); s != kept_.rend(); ++s) {
    const double d = ScaledDifference(p, s->parameters).norm();
    if (!base || d < nearest) {
      base = &*s;
      nearest = d;
    }
  }
  out.nearest = *base;
  out.predicted = *base;
  const Eigen::Vector3d target = ScaledDifference(p, base->parameters);
  if (target.isZero(0.0)) return out;
  std::vector<const CapsuleSolution*> near;
  for (const CapsuleSolution& s : kept_) {
    const double d = ScaledDifference(s.parameters, base->parameters).norm();
    if (&s != base && d > 0.0 && d <= kNeighbourhood && SameNodes(s, *base)) near.push_back(&s);
  }
  if (near.empty()) return out;
  const Eigen::VectorXd z_b = Stacked(*base);
  Eigen::MatrixXd A(near.size(), 3), B(near.size(), z_b.size());
  for (size_t k = 0; k < near.size(); ++k) {
    A.row(k) = ScaledDifference(near[k]->parameters, base->parameters).transpose();
    B.row(k) = (Stacked(*near[k]) - z_b).transpose();
  }
  // The minimum-norm least-squares D: directions no neighbour spans are not moved along.
  const Eigen::MatrixXd D = A.completeOrthogonalDecomposition().solve(B);
  const Eigen::VectorXd dz = D.transpose() * target;
  if (!dz.allFinite()) return out;
  const Eigen::Index n = base->nodes.size();
  out.predicted.nodes += Eigen::Map<const Eigen::Matrix2Xd>(dz.data(), 2, base->nodes.cols());
  out.predicted.U += dz[n];
  out.predicted.eps = p.eps;
  out.moved = true;
  return out;
}

}  // namespace capfit
