// The sweep of a grid (inverse/sweep_batch.h): its branches, a rerun that reads them back, a
// shard's share and folder, and an interrupt. A 2 x 1 x 1 Skalak grid (C 1 and 2, alpha 3%,
// a/R 0.8) at eps 0.02 and 0.04, fast preset: a fraction of a second a branch.
#include "inverse/sweep_batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "forward/presets.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

namespace fs = std::filesystem;

SweepBatchOptions Options(const std::string& out) {
  SweepBatchOptions o;
  o.law = LawFamily::kSkalak;
  o.law_parameters = {1.0, 2.0};
  o.alphas = {0.03};
  o.sizes = {0.8};
  o.eps = {0.02, 0.04};
  o.preset = "fast";
  o.method = "newton";
  EXPECT_TRUE(ApplyPreset(o.preset, &o.solver, nullptr));
  o.out = out;
  o.jobs = 2;
  return o;
}

TEST(SweepBatch, SolvesEveryBranchAndReadsThemBack) {
  ScopedTempDir dir("capfit_sweep_batch");
  SweepBatchResult r = RunSweepBatch(Options(dir / "out"));
  ASSERT_EQ(r.status, SweepBatchStatus::kDone) << r.BriefReport();
  EXPECT_EQ(r.branches, 2);
  EXPECT_EQ(r.finished, 2);
  EXPECT_EQ(r.points, 4);
  EXPECT_EQ(r.steady, 4);
  EXPECT_EQ(r.reused, 0);
  for (const char* file : {"sweep.csv", "sweep.h5", "branches/0.json", "branches/1.json"})
    EXPECT_TRUE(fs::exists(dir / ("out/" + std::string(file)))) << file;
  r = RunSweepBatch(Options(dir / "out"));
  EXPECT_EQ(r.status, SweepBatchStatus::kDone) << r.BriefReport();
  EXPECT_EQ(r.reused, 2);
  // Another list decides other rows: nothing is reused.
  SweepBatchOptions other = Options(dir / "out");
  other.eps = {0.02, 0.03};
  r = RunSweepBatch(other);
  EXPECT_EQ(r.reused, 0) << r.BriefReport();
}

TEST(SweepBatch, AShardSolvesItsShareIntoItsFolder) {
  ScopedTempDir dir("capfit_sweep_batch");
  SweepBatchOptions o = Options(dir / "out");
  o.shard = Shard{1, 2};
  const SweepBatchResult r = RunSweepBatch(o);
  ASSERT_EQ(r.status, SweepBatchStatus::kDone) << r.BriefReport();
  EXPECT_EQ(r.branches, 1);
  EXPECT_EQ(r.out, dir / ("out/" + ShardName(*o.shard)));
  EXPECT_TRUE(fs::exists(r.out + "/branches/1.json"));
  EXPECT_FALSE(fs::exists(r.out + "/branches/0.json"));
}

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Two shards merged give the whole sweep's sweep.csv byte for byte; one shard alone is refused
// and nothing is written.
TEST(SweepBatch, MergedShardsEqualTheWholeSweep) {
  ScopedTempDir dir("capfit_sweep_batch");
  ASSERT_EQ(RunSweepBatch(Options(dir / "whole")).status, SweepBatchStatus::kDone);
  for (int k = 0; k < 2; ++k) {
    SweepBatchOptions o = Options(dir / "sharded");
    o.shard = Shard{k, 2};
    ASSERT_EQ(RunSweepBatch(o).status, SweepBatchStatus::kDone);
  }
  const SweepMergeResult m = MergeSweepFolders(dir / "sharded", {dir / "sharded"});
  ASSERT_EQ(m.status, SweepMergeResult::Status::kMerged) << m.message;
  EXPECT_EQ(m.shards, 2);
  EXPECT_EQ(m.branches, 2);
  EXPECT_EQ(m.rows, 4u);
  EXPECT_EQ(FileText(dir / "sharded/sweep.csv"), FileText(dir / "whole/sweep.csv"));
  const SweepMergeResult one =
      MergeSweepFolders(dir / "one", {dir / ("sharded/" + ShardName(Shard{0, 2}) + "/sweep.h5")});
  EXPECT_EQ(one.status, SweepMergeResult::Status::kInvalidData);
  EXPECT_NE(one.message.find("nothing written"), std::string::npos) << one.message;
  EXPECT_FALSE(fs::exists(dir / "one/sweep.csv"));
  EXPECT_EQ(MergeSweepFolders(dir / "x", {dir / "whole/branches"}).status,
            SweepMergeResult::Status::kIoError);
}

TEST(SweepBatch, AnInterruptKeepsNoBranchCutShort) {
  ScopedTempDir dir("capfit_sweep_batch");
  SweepBatchOptions o = Options(dir / "out");
  o.solver.stop = [] { return true; };
  const SweepBatchResult r = RunSweepBatch(o);
  EXPECT_EQ(r.status, SweepBatchStatus::kInterrupted) << r.BriefReport();
  EXPECT_EQ(r.finished, 0);
  EXPECT_FALSE(fs::exists(dir / "out/branches/0.json"));
}

TEST(SweepBatch, InvalidGridsAreRefused) {
  ScopedTempDir dir("capfit_sweep_batch");
  SweepBatchOptions o = Options(dir / "out");
  o.sizes = {1.2};  // wider than the tube
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(RunSweepBatch(o).status, SweepBatchStatus::kInvalidOptions);
  o = Options(dir / "out");
  o.eps = {0.04, 0.02};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("ascending"), std::string::npos) << error;
}

}  // namespace
}  // namespace capfit
