// The atlas (inverse/atlas.h, data/atlas_io.h): its interpolation against exact forward solves
// between grid nodes, its refusals outside the grid and in cells with a non-steady corner, and
// the file round trip through the sweep writer (chunked, compressed datasets; the metadata).
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "data/atlas_io.h"
#include "data/sweep_io.h"
#include "forward/presets.h"
#include "inverse/atlas.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

constexpr int kPoints = 200;

// Steady Skalak capsules (C 1, alpha 0.03, a/R 0.8, fast preset) along eps, with continuation.
std::vector<CapsuleSolution> Branch(const std::vector<double>& eps) {
  CapsuleSolverOptions o;
  EXPECT_TRUE(ApplyPreset("fast", &o, nullptr));
  CapsuleSolver solver(o);
  std::vector<CapsuleSolution> out;
  CapsuleSolution previous;
  for (double e : eps) {
    CapsuleParameters p;
    p.law = SkalakLaw{1.0};
    p.alpha = 0.03;
    p.size = 0.8;
    p.eps = e;
    out.push_back(solver.Solve(p, previous));
    EXPECT_EQ(out.back().status, SolveStatus::kSteady) << "eps " << e;
    previous = out.back();
  }
  return out;
}

Atlas EpsAtlas(const std::vector<CapsuleSolution>& rows) {
  Atlas a;
  a.source = "test";
  a.law = "sk";
  a.axes = {{{1.0}, {0.03}, {0.8}, {}}};
  a.points = kPoints;
  for (const CapsuleSolution& s : rows) {
    a.axes[kAtlasEps].push_back(s.parameters.eps);
    a.curves.push_back(SampleModelProfile(s, kPoints));
  }
  return a;
}

// The largest distance between corresponding points, both curves centred as Interpolate does.
double MaxError(const Eigen::Matrix2Xd& interpolated, const CapsuleSolution& exact) {
  Eigen::Matrix2Xd e = SampleModelProfile(exact, kPoints);
  e.row(0).array() -= 0.5 * (e(0, 0) + e(0, kPoints - 1));
  return (interpolated - e).colwise().norm().maxCoeff();
}

// Linear interpolation of a smooth shape errs by h^2/8 max|f''| at mid-cell: halving the eps
// spacing around the same point (eps 0.02, cells [0.01, 0.03] and [0.015, 0.025]) must divide
// the error by about 4 (measured: 1.8e-3 -> 4.5e-4 R, order 2.02; the same with the standard
// preset, so the solver's own error, smooth in eps, does not spoil it). The observed order is
// asserted within half an order of 2, as the convergence tests leave margin. Near the
// slug-to-parachute transition (eps_c ~ 0.05 here) the shape bends fast in eps and spacings of
// 0.02 are not yet asymptotic (order 1.3 measured over [0.03, 0.07]), hence the window below it.
// The fine error must also stay below 1e-3 R: the global stage has to land in the local stage's
// basin, and digitisation errors are ~5e-3 R.
TEST(Atlas, InterpolationErrorIsSecondOrderInTheSpacing) {
  const std::vector<CapsuleSolution> s = Branch({0.01, 0.015, 0.02, 0.025, 0.03});
  ASSERT_EQ(s.size(), 5u);
  const AtlasShape coarse = Interpolate(EpsAtlas({s[0], s[4]}), {1.0, 0.03, 0.8, 0.02});
  const AtlasShape fine = Interpolate(EpsAtlas({s[1], s[3]}), {1.0, 0.03, 0.8, 0.02});
  ASSERT_EQ(coarse.status, AtlasStatus::kOk) << coarse.message;
  ASSERT_EQ(fine.status, AtlasStatus::kOk) << fine.message;
  const double e_coarse = MaxError(coarse.curve, s[2]), e_fine = MaxError(fine.curve, s[2]);
  const double order = std::log2(e_coarse / e_fine);
  EXPECT_GT(order, 1.5) << e_coarse << " -> " << e_fine;
  EXPECT_LT(order, 2.5) << e_coarse << " -> " << e_fine;
  EXPECT_LT(e_fine, 1e-3);
  // At a node the interpolant is the stored shape itself.
  const AtlasShape node = Interpolate(EpsAtlas(s), {1.0, 0.03, 0.8, 0.015});
  ASSERT_EQ(node.status, AtlasStatus::kOk);
  EXPECT_LT(MaxError(node.curve, s[1]), 1e-12);
}

Atlas Synthetic() {
  Atlas a;
  a.source = "synthetic";
  a.law = "sk";
  a.axes = {{{1.0}, {0.02, 0.04}, {0.8, 0.85}, {0.02, 0.04, 0.06}}};
  a.points = 3;
  for (int i = 0; i < 12; ++i) a.curves.push_back(Eigen::Matrix2Xd::Constant(2, 3, i));
  return a;
}

TEST(Atlas, RefusesOutsideTheGridAndUncoveredCells) {
  Atlas a = Synthetic();
  ASSERT_TRUE(a.IsValid(nullptr));
  EXPECT_EQ(Interpolate(a, {1.0, 0.03, 0.82, 0.05}).status, AtlasStatus::kOk);
  const AtlasShape size = Interpolate(a, {1.0, 0.03, 0.9, 0.05});
  EXPECT_EQ(size.status, AtlasStatus::kOutside);
  EXPECT_NE(size.message.find("a/R 0.9 is outside the atlas's range [0.8, 0.85]"),
            std::string::npos) << size.message;
  EXPECT_EQ(Interpolate(a, {1.0, 0.03, 0.82, 0.07}).status, AtlasStatus::kOutside);
  EXPECT_EQ(Interpolate(a, {1.0, 0.01, 0.82, 0.05}).status, AtlasStatus::kOutside);
  const AtlasShape param = Interpolate(a, {1.5, 0.03, 0.82, 0.05});
  EXPECT_EQ(param.status, AtlasStatus::kOutside);
  EXPECT_NE(param.message.find("value 1"), std::string::npos) << param.message;
  // Node (alpha 0.04, a/R 0.85, eps 0.06) not steady: its cells are not covered, the others are.
  a.curves[a.Index({0, 1, 1, 2})].resize(2, 0);
  const AtlasShape hole = Interpolate(a, {1.0, 0.03, 0.82, 0.05});
  EXPECT_EQ(hole.status, AtlasStatus::kNotCovered);
  EXPECT_NE(hole.message.find("no steady shape"), std::string::npos) << hole.message;
  EXPECT_EQ(Interpolate(a, {1.0, 0.03, 0.82, 0.03}).status, AtlasStatus::kOk);
  // Multilinear: the mean of the corners' (constant) curves at the cell's centre.
  const AtlasShape centre = Interpolate(Synthetic(), {1.0, 0.03, 0.825, 0.03});
  ASSERT_EQ(centre.status, AtlasStatus::kOk);
  EXPECT_NEAR(centre.curve(1, 0), (0 + 1 + 3 + 4 + 6 + 7 + 9 + 10) / 8.0, 1e-12);
}

TEST(Atlas, FileRoundTrip) {
  const ScopedTempDir temp("capfit_atlas");
  const std::string& d = temp.path();
  const std::vector<CapsuleSolution> rows = Branch({0.02, 0.04});
  SweepTable t = MakeSweepTable(rows, {0, 0}, 50);
  t.branches = 1;
  t.atlas.law = "sk";
  t.atlas.preset = "fast";
  t.atlas.tool_version = "test";
  t.atlas.command = "capfit atlas build ...";
  t.atlas.grid[0] = {1.0};
  t.atlas.grid[1] = {0.03};
  t.atlas.grid[2] = {0.8};
  t.atlas.grid[3] = {0.02, 0.04};
  std::string error;
  ASSERT_TRUE(WriteSweepHdf5(d + "/sweep.h5", t, &error)) << error;
  Atlas a;
  ASSERT_TRUE(ReadAtlas(d, &a, &error)) << error;
  EXPECT_EQ(a.law, "sk");
  EXPECT_EQ(a.points, 50);
  ASSERT_EQ(a.curves.size(), 2u);
  EXPECT_EQ((a.curves[1] - SampleModelProfile(rows[1], 50)).cwiseAbs().maxCoeff(), 0.0);
  {
    H5::H5File f(d + "/sweep.h5", H5F_ACC_RDONLY);
    for (const char* name : {"curves", "profiles", "descriptors"}) {
      const H5::DSetCreatPropList p = f.openDataSet(name).getCreatePlist();
      EXPECT_EQ(p.getLayout(), H5D_CHUNKED) << name;
      EXPECT_GT(p.getNfilters(), 0) << name;
    }
  }
  // Read back and written again: the same atlas (merge keeps the atlas's part).
  SweepTable back;
  ASSERT_TRUE(ReadSweepHdf5(d + "/sweep.h5", &back, &error)) << error;
  EXPECT_EQ(back.atlas.command, t.atlas.command);
  EXPECT_EQ(back.atlas.grid[3], t.atlas.grid[3]);
  EXPECT_EQ(back.curves, t.curves);
  // A plain sweep, and one shard of an atlas, are refused with the reason.
  SweepTable plain = MakeSweepTable(rows, {0, 0});
  ASSERT_TRUE(WriteSweepHdf5(d + "/plain.h5", plain, &error)) << error;
  EXPECT_FALSE(ReadAtlas(d + "/plain.h5", &a, &error));
  EXPECT_NE(error.find("capfit atlas build"), std::string::npos) << error;
  t.shard = {1, 2};
  ASSERT_TRUE(WriteSweepHdf5(d + "/shard.h5", t, &error)) << error;
  EXPECT_FALSE(ReadAtlas(d + "/shard.h5", &a, &error));
  EXPECT_NE(error.find("capfit merge"), std::string::npos) << error;
}

}  // namespace
}  // namespace capfit
