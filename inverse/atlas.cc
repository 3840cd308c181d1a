#include "inverse/atlas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "inverse/profile_geometry.h"

namespace capfit {

Eigen::Matrix2Xd SampleModelProfile(const CapsuleSolution& solution, int points) {
  constexpr int kDenseSamples = 2001;
  return ResampleByArcLength(CapsuleSolver::ProfileCurve(solution, kDenseSamples), points).points;
}
namespace {

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Eigen::Matrix2Xd Centred(const Eigen::Matrix2Xd& c) {
  Eigen::Matrix2Xd out = c;
  out.row(0).array() -= 0.5 * (c(0, 0) + c(0, c.cols() - 1));
  return out;
}

}  // namespace

const char* AtlasAxisName(int axis) {
  switch (axis) {
    case kAtlasLawParameter: return "law parameter";
    case kAtlasAlpha: return "alpha";
    case kAtlasSize: return "a/R";
    default: return "eps";
  }
}

bool Atlas::IsValid(std::string* error) const {
  std::string what;
  std::size_t nodes = 1;
  for (int a = 0; a < kAtlasAxes && what.empty(); ++a) {
    if (axes[a].empty()) what = std::string("no ") + AtlasAxisName(a) + " value";
    for (std::size_t i = 1; i < axes[a].size() && what.empty(); ++i)
      if (!(axes[a][i] > axes[a][i - 1]))
        what = std::string("the ") + AtlasAxisName(a) + " values are not increasing";
    nodes *= axes[a].size();
  }
  if (what.empty() && points < 2) what = "fewer than 2 points per curve";
  if (what.empty() && curves.size() != nodes)
    what = std::to_string(curves.size()) + " curves for " + std::to_string(nodes) + " grid nodes";
  for (std::size_t i = 0; i < curves.size() && what.empty(); ++i)
    if (curves[i].size() != 0 && (curves[i].cols() != points || !curves[i].allFinite()))
      what = "curve " + std::to_string(i) + " is not " + std::to_string(points) + " finite points";
  if (!what.empty() && error) *error = source + ": " + what;
  return what.empty();
}

std::size_t Atlas::Index(const std::array<std::size_t, kAtlasAxes>& node) const {
  std::size_t k = 0;
  for (int a = 0; a < kAtlasAxes; ++a) k = k * axes[a].size() + node[a];
  return k;
}

AtlasShape Interpolate(const Atlas& atlas, const std::array<double, kAtlasAxes>& at) {
  AtlasShape out;
  std::array<std::size_t, kAtlasAxes> lo{};
  std::array<double, kAtlasAxes> t{};  // weight of the upper node
  for (int a = 0; a < kAtlasAxes; ++a) {
    const std::vector<double>& g = atlas.axes[a];
    const double v = at[a], tol = 1e-9 * std::max(1.0, std::abs(g.back()));
    if (!(v >= g.front() - tol && v <= g.back() + tol)) {
      out.message = std::string(AtlasAxisName(a)) + " " + Number(v) + " is outside the atlas's " +
                    (g.size() == 1 ? "value " + Number(g.front())
                                   : "range [" + Number(g.front()) + ", " + Number(g.back()) + "]");
      return out;
    }
    std::size_t i = 0;
    while (i + 2 < g.size() && v > g[i + 1]) ++i;
    lo[a] = i;
    t[a] = g.size() == 1 ? 0.0 : std::clamp((v - g[i]) / (g[i + 1] - g[i]), 0.0, 1.0);
  }
  out.curve = Eigen::Matrix2Xd::Zero(2, atlas.points);
  for (int corner = 0; corner < (1 << kAtlasAxes); ++corner) {
    std::array<std::size_t, kAtlasAxes> node = lo;
    double w = 1.0;
    for (int a = 0; a < kAtlasAxes; ++a) {
      const bool up = corner >> a & 1;
      w *= up ? t[a] : 1.0 - t[a];
      node[a] += up;
    }
    if (w == 0.0) continue;  // also every upper corner of a one-node axis
    const Eigen::Matrix2Xd& c = atlas.curves[atlas.Index(node)];
    if (c.size() == 0) {
      out.status = AtlasStatus::kNotCovered;
      out.message = "no steady shape at the grid node (" + Number(atlas.axes[0][node[0]]) + ", " +
                    Number(atlas.axes[1][node[1]]) + ", " + Number(atlas.axes[2][node[2]]) + ", " +
                    Number(atlas.axes[3][node[3]]) + ") of the cell";
      out.curve.resize(2, 0);
      return out;
    }
    out.curve += w * Centred(c);
  }
  out.status = AtlasStatus::kOk;
  return out;
}

}  // namespace capfit
