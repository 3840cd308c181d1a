#include "data/sweep_io.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "data/units.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

std::vector<CapsuleSolution> Rows() {
  CapsuleSolution a;
  a.status = SolveStatus::kSteady;
  a.parameters.law = SkalakLaw{1.0};
  a.parameters.alpha = 0.025;
  a.parameters.eps = 0.05;
  a.Lx = 1.5;
  a.Cr = -0.25;
  a.nodes = Eigen::Matrix2Xd::Zero(2, 3);
  a.nodes << 0.8, 0.0, -0.8, 0.0, 0.8, 0.0;
  CapsuleSolution b = a;
  b.status = SolveStatus::kNoSteadyState;
  b.parameters.law = MooneyRivlinLaw{1.0};
  b.nodes.resize(2, 0);
  return {a, b};
}


std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A sweep of `branches` branches with two eps each, as its shard K of N would write it: the rows
// of the branches it owns, in order. Branch b's profiles have 3 nodes, 4 for branch 2 (so a
// shard without branch 2 has narrower profiles than the whole sweep).
SweepTable ShardOf(int branches, Shard shard) {
  std::vector<CapsuleSolution> rows;
  std::vector<int> branch;
  for (std::size_t b : ShardTasks(shard, branches))
    for (double eps : {0.01, 0.02}) {
      CapsuleSolution s = Rows()[0];
      s.parameters.alpha = 0.01 * b;
      s.parameters.eps = eps;
      s.Lx = 1.0 + b + eps;
      if (b == 2) s.nodes = Eigen::Matrix2Xd::Constant(2, 4, 0.5);
      rows.push_back(s);
      branch.push_back(static_cast<int>(b));
    }
  SweepTable t = MakeSweepTable(rows, branch);
  t.created_by = "test";
  t.fingerprint = "key";
  t.branches = branches;
  t.shard = shard;
  return t;
}

// The HDF5 file reads back with the documented layout: units attribute, parameter and descriptor
// tables, UTF-8 law and status strings, profiles with NaN where not steady.
TEST(SweepIo, Hdf5RoundTrip) {
  const ScopedTempDir dir("capfit_sweep");
  const std::string path = dir / "sweep.h5";
  std::string error;
  SweepTable table = MakeSweepTable(Rows(), {0, 0});
  table.created_by = "test";
  ASSERT_TRUE(WriteSweepHdf5(path, table, &error)) << error;
  H5::H5File f(path, H5F_ACC_RDONLY);
  std::string units;
  H5::Attribute ua = f.openAttribute("units");
  ua.read(ua.getStrType(), units);
  EXPECT_EQ(units, kUnitsNote);
  H5::DataSet d = f.openDataSet("descriptors");
  hsize_t dims[2];
  d.getSpace().getSimpleExtentDims(dims);
  ASSERT_EQ(dims[0], 2u);
  ASSERT_EQ(dims[1], DescriptorNames().size());
  std::vector<double> desc(dims[0] * dims[1]);
  d.read(desc.data(), H5::PredType::NATIVE_DOUBLE);
  EXPECT_DOUBLE_EQ(desc[0], 1.5);                // Lx of the steady row
  EXPECT_DOUBLE_EQ(desc[5], -0.25);              // Cr
  EXPECT_TRUE(std::isnan(desc[dims[1]]));         // nothing for the non-steady row
  H5::DataSet p = f.openDataSet("profiles");
  hsize_t pdims[3];
  p.getSpace().getSimpleExtentDims(pdims);
  EXPECT_EQ(pdims[1], 3u);
  std::vector<double> prof(pdims[0] * pdims[1] * pdims[2]);
  p.read(prof.data(), H5::PredType::NATIVE_DOUBLE);
  EXPECT_DOUBLE_EQ(prof[0], 0.8);
  EXPECT_TRUE(std::isnan(prof[6]));
  H5::DataSet s = f.openDataSet("status");
  std::vector<char*> status(2);
  s.read(status.data(), s.getStrType());
  EXPECT_STREQ(status[1], "no_steady_state");
  H5::DataSet::vlenReclaim(status.data(), s.getStrType(), s.getSpace());
}

TEST(SweepIo, CsvHasUnitsAndEmptyDescriptorsWhenNotSteady) {
  const ScopedTempDir dir("capfit_sweep");
  const std::string path = dir / "sweep.csv";
  std::string error;
  ASSERT_TRUE(WriteSweepCsv(path, MakeSweepTable(Rows(), {0, 0}), &error)) << error;
  std::ifstream in(path);
  std::string line, all;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_NE(lines[1].find(kUnitsNote), std::string::npos);
  EXPECT_EQ(lines[3].rfind("Sk(C=1),", 0), 0u);
  EXPECT_NE(lines[4].find("no_steady_state,,,"), std::string::npos);
}

// A branch's state reads back exactly (the fields the sweep files use, and the fingerprint), so
// that a resumed sweep writes the same bytes; a truncated file or another format is an error
// naming the path.
TEST(SweepIo, BranchStateRoundTripsAndRejectsTruncation) {
  const ScopedTempDir temp("capfit_sweep");
  const std::string dir = temp.path(), path = dir + "/0.json";
  std::vector<CapsuleSolution> rows = Rows();
  rows[0].Lx = 1.0 / 3.0;  // not exact in decimal to 15 digits
  rows[0].dp = std::numeric_limits<double>::quiet_NaN();
  std::string error;
  ASSERT_TRUE(WriteSweepBranch(path, rows, "key 1", &error)) << error;
  std::vector<CapsuleSolution> back;
  std::string fingerprint;
  ASSERT_TRUE(ReadSweepBranch(path, &back, &fingerprint, &error)) << error;
  EXPECT_EQ(fingerprint, "key 1");
  ASSERT_EQ(back.size(), rows.size());
  std::string csv_a, csv_b;
  ASSERT_TRUE(WriteSweepCsv(dir + "/a.csv", MakeSweepTable(rows, {0, 0}), &error) &&
              WriteSweepCsv(dir + "/b.csv", MakeSweepTable(back, {0, 0}), &error))
      << error;
  for (auto [name, text] : {std::pair{"/a.csv", &csv_a}, std::pair{"/b.csv", &csv_b}}) {
    std::ifstream in(dir + name);
    std::stringstream ss;
    ss << in.rdbuf();
    *text = ss.str();
  }
  EXPECT_EQ(csv_a, csv_b);
  EXPECT_EQ(back[0].Lx, rows[0].Lx);
  EXPECT_TRUE(std::isnan(back[0].dp));
  EXPECT_EQ(back[0].nodes, rows[0].nodes);
  EXPECT_EQ(back[1].status, SolveStatus::kNoSteadyState);
  EXPECT_EQ(back[1].nodes.cols(), 0);

  std::string text;
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  std::ofstream(path, std::ios::trunc) << text.substr(0, text.size() / 2);
  EXPECT_FALSE(ReadSweepBranch(path, &back, &fingerprint, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  std::ofstream(path, std::ios::trunc) << "{\"format\": \"capfit fit state\"}";
  EXPECT_FALSE(ReadSweepBranch(path, &back, &fingerprint, &error));
}

// A file read back and written again has the same bytes (what capfit merge relies on), with its
// shard metadata.
TEST(SweepIo, Hdf5ReadsBackToTheSameBytes) {
  const ScopedTempDir temp("capfit_sweep");
  const std::string dir = temp.path();
  const SweepTable t = ShardOf(5, {1, 2});
  std::string error;
  ASSERT_TRUE(WriteSweepHdf5(dir + "/a.h5", t, &error)) << error;
  SweepTable back;
  ASSERT_TRUE(ReadSweepHdf5(dir + "/a.h5", &back, &error)) << error;
  EXPECT_EQ(back.fingerprint, "key");
  EXPECT_EQ(back.branches, 5);
  EXPECT_EQ(back.shard.index, 1);
  EXPECT_EQ(back.shard.count, 2);
  EXPECT_EQ(back.branch, (std::vector<int>{1, 1, 3, 3}));
  ASSERT_TRUE(WriteSweepHdf5(dir + "/b.h5", back, &error)) << error;
  EXPECT_EQ(Slurp(dir + "/a.h5"), Slurp(dir + "/b.h5"));
  std::ofstream(dir + "/c.h5") << "not hdf5";
  EXPECT_FALSE(ReadSweepHdf5(dir + "/c.h5", &back, &error));
  EXPECT_NE(error.find(dir + "/c.h5"), std::string::npos) << error;
}

// Shards 0..2 of 3 merge into exactly the whole sweep's table (compared through the CSV and HDF5
// bytes, which hold every field), including the profiles of shards narrower than the whole: a
// whole run keeps only the profiles with the most nodes of any row.
TEST(SweepIo, MergedShardsEqualTheWholeSweep) {
  const ScopedTempDir temp("capfit_sweep");
  const std::string dir = temp.path();
  SweepTable whole = ShardOf(5, {0, 1}), merged;
  std::vector<SweepTable> shards{ShardOf(5, {2, 3}), ShardOf(5, {0, 3}), ShardOf(5, {1, 3})};
  std::string error;
  ASSERT_TRUE(MergeSweepShards(shards, {"s2", "s0", "s1"}, &merged, &error)) << error;
  ASSERT_EQ(whole.nodes, 4u);
  ASSERT_EQ(shards[0].nodes, 4u);  // shard 2 holds branch 2
  ASSERT_EQ(shards[1].nodes, 3u);
  for (const auto& [name, t] : {std::pair{"whole", &whole}, std::pair{"merged", &merged}})
    ASSERT_TRUE(WriteSweepHdf5(dir + "/" + name + ".h5", *t, &error) &&
                WriteSweepCsv(dir + "/" + name + ".csv", *t, &error))
        << error;
  EXPECT_EQ(Slurp(dir + "/whole.h5"), Slurp(dir + "/merged.h5"));
  EXPECT_EQ(Slurp(dir + "/whole.csv"), Slurp(dir + "/merged.csv"));
}

// Every way a set of shard files can fail to be one whole sweep is refused, naming the file.
TEST(SweepIo, MergeRefusesMissingDuplicatedForeignAndIncompleteShards) {
  const std::vector<SweepTable> good{ShardOf(5, {0, 2}), ShardOf(5, {1, 2})};
  SweepTable merged;
  std::string error;
  ASSERT_TRUE(MergeSweepShards(good, {"a", "b"}, &merged, &error)) << error;
  EXPECT_FALSE(MergeSweepShards({good[0]}, {"a"}, &merged, &error));
  EXPECT_NE(error.find("shard 1 of 2 missing"), std::string::npos) << error;
  EXPECT_FALSE(MergeSweepShards({good[0], good[1], good[0]}, {"a", "b", "c"}, &merged, &error));
  EXPECT_NE(error.find("a and c are both shard 0 of 2"), std::string::npos) << error;
  SweepTable foreign = good[1];
  foreign.fingerprint = "other key";
  EXPECT_FALSE(MergeSweepShards({good[0], foreign}, {"a", "b"}, &merged, &error));
  EXPECT_NE(error.find("b: from another sweep"), std::string::npos) << error;
  EXPECT_FALSE(MergeSweepShards({good[0], good[1], ShardOf(5, {2, 3})}, {"a", "b", "c"}, &merged,
                                &error));
  EXPECT_NE(error.find("c is shard 2 of 3 but a is shard 0 of 2"), std::string::npos) << error;
  // An interrupted shard: its last branch (3) missing.
  SweepTable cut = MakeSweepTable({Rows()[0], Rows()[0]}, {1, 1});
  cut.created_by = "test";
  cut.fingerprint = "key";
  cut.branches = 5;
  cut.shard = {1, 2};
  EXPECT_FALSE(MergeSweepShards({good[0], cut}, {"a", "b"}, &merged, &error));
  EXPECT_NE(error.find("b: shard 1 of 2 is incomplete: branch 3 is missing"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace capfit
