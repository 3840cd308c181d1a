// The batch fit of capsule folders (inverse/fit_batch.h): which folders it finds, that it goes on
// past a folder it cannot read, that a rerun reads the finished capsules back instead of fitting
// them (and refits them when the options change), and that an interrupt writes what is finished.
// Two synthetic Skalak capsules (C 1, alpha 3%, a/R 0.8, eps 0.02 and 0.06, noise 0.004 R),
// fitted with the Skalak law at the fast preset: about a second each.
#include "inverse/fit_batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "inverse/synth.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

namespace fs = std::filesystem;

class FitBatch : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* id : {"b_capsule", "a_capsule"}) {
      SynthOptions o;
      o.capsule.law = SkalakLaw{1.0};
      o.capsule.alpha = 0.03;
      o.capsule.size = 0.8;
      o.eps = {0.02, 0.06};
      o.preset = "fast";
      o.sigma = 0.004;
      o.out = dir_ / ("capsules/" + std::string(id));
      const SynthResult r = Synthesize(o);
      ASSERT_EQ(r.status, SynthStatus::kOk) << r.message;
    }
    fs::create_directories(dir_ / "capsules/not_a_capsule");  // no manifest: not in the batch
  }

  FitBatchOptions Options() const {
    FitBatchOptions o;
    o.fit.laws = {FitLaw::kSkalak};
    o.fit.preset = "fast";
    o.fit.critical_route = false;
    o.out = dir_ / "out";
    o.jobs = 2;
    return o;
  }

  std::vector<std::string> Folders() const {
    std::string error;
    const std::vector<std::string> folders = CapsuleFolders(dir_ / "capsules", &error);
    EXPECT_EQ(folders.size(), 2u) << error;
    return folders;
  }

  ScopedTempDir dir_{"capfit_fit_batch"};
};

TEST_F(FitBatch, FindsTheCapsuleFoldersInOrder) {
  const std::vector<std::string> folders = Folders();
  ASSERT_EQ(folders.size(), 2u);
  EXPECT_EQ(fs::path(folders[0]).filename(), "a_capsule");
  EXPECT_EQ(fs::path(folders[1]).filename(), "b_capsule");
  std::string error;
  EXPECT_EQ(CapsuleFolders(folders[0], &error), std::vector<std::string>{folders[0]});
  EXPECT_TRUE(CapsuleFolders(dir_ / "capsules/not_a_capsule", &error).empty());
  EXPECT_NE(error.find("no capsule folder"), std::string::npos) << error;
  EXPECT_TRUE(CapsuleFolders(dir_ / "missing", &error).empty());
  EXPECT_NE(error.find("nor a directory"), std::string::npos) << error;
}

TEST_F(FitBatch, ResumesAndRefitsWhenTheOptionsChange) {
  std::vector<int> progress;
  FitBatchOptions o = Options();
  o.progress = [&progress](const FitBatchProgress& p) { progress.push_back(p.done); };
  FitBatchResult r = RunFitBatch(Folders(), o);
  ASSERT_EQ(r.status, FitBatchStatus::kConverged) << r.BriefReport();
  ASSERT_EQ(r.capsules.size(), 2u);
  EXPECT_EQ(r.capsules[0].fit.id, "a_capsule");  // folder order, whichever finished first
  EXPECT_EQ(r.resumed, 0);
  for (const char* file : {"results.json", "results.csv", "results-best.csv", "results.h5",
                           "report.html", "capsules/a_capsule.json", "capsules/b_capsule.json"})
    EXPECT_TRUE(fs::exists(dir_ / ("out/" + std::string(file)))) << file;
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back(), 2);  // two law fits in all

  // The same batch again: nothing is fitted, the stored results come back exactly.
  const double alpha = r.capsules[1].fit.laws[0].alpha;
  r = RunFitBatch(Folders(), Options());
  ASSERT_EQ(r.status, FitBatchStatus::kConverged) << r.BriefReport();
  EXPECT_EQ(r.resumed, 2);
  EXPECT_EQ(r.capsules[1].fit.laws[0].alpha, alpha);

  // Another option that decides the fit: both are refitted.
  o = Options();
  o.fit.starts = 2;
  EXPECT_NE(FitFingerprint(Folders()[0], o.fit), FitFingerprint(Folders()[0], Options().fit));
  r = RunFitBatch(Folders(), o);
  EXPECT_EQ(r.status, FitBatchStatus::kConverged) << r.BriefReport();
  EXPECT_EQ(r.resumed, 0);
}

TEST_F(FitBatch, GoesOnPastAFolderItCannotRead) {
  const std::string bad = dir_ / "capsules/c_broken";
  fs::copy(Folders()[0], bad);
  std::ofstream(bad + "/frame01.csv") << "x,y\n1,2\n";  // one point: not an outline
  std::string error;
  const std::vector<std::string> folders = CapsuleFolders(dir_ / "capsules", &error);
  ASSERT_EQ(folders.size(), 3u);
  const FitBatchResult r = RunFitBatch(folders, Options());
  EXPECT_EQ(r.status, FitBatchStatus::kInvalidData) << r.BriefReport();
  EXPECT_EQ(r.capsules.size(), 2u);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_NE(r.skipped[0].find("c_broken"), std::string::npos) << r.skipped[0];
  EXPECT_NE(r.skipped[0].find("frame01.csv"), std::string::npos) << r.skipped[0];
}

// A folder whose capsule id gives the file name of an earlier folder's results ("a capsule" and
// "a_capsule" are both a_capsule.json) is skipped, naming both, rather than overwriting them; a
// shard skips it too, although the earlier folder is another shard's.
TEST_F(FitBatch, SkipsAFolderWhoseIdNamesAnotherFoldersResults) {
  const std::string twin = dir_ / "capsules/c_twin";
  fs::copy(Folders()[0], twin);
  std::ifstream in(twin + "/capsule.toml");
  std::string manifest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = manifest.find("\"a_capsule\"");
  ASSERT_NE(at, std::string::npos) << manifest;
  manifest.replace(at, 11, "\"a capsule\"");
  std::ofstream(twin + "/capsule.toml") << manifest;
  std::string error;
  const std::vector<std::string> folders = CapsuleFolders(dir_ / "capsules", &error);
  ASSERT_EQ(folders.size(), 3u);
  FitBatchOptions o = Options();
  for (const std::optional<Shard>& shard : {std::optional<Shard>{}, std::optional<Shard>{{0, 2}}}) {
    o.shard = shard;
    const FitBatchResult r = RunFitBatch(folders, o);
    EXPECT_EQ(r.status, FitBatchStatus::kInvalidData) << r.BriefReport();
    EXPECT_EQ(r.capsules.size(), shard ? 1u : 2u);
    ASSERT_EQ(r.skipped.size(), 1u);
    EXPECT_NE(r.skipped[0].find("c_twin"), std::string::npos) << r.skipped[0];
    EXPECT_NE(r.skipped[0].find("capsule id 'a capsule' names the results of " + folders[0]),
              std::string::npos)
        << r.skipped[0];
  }
}

TEST_F(FitBatch, AnInterruptWritesWhatIsFinished) {
  FitBatchOptions o = Options();
  o.fit.stop = [] { return true; };
  const FitBatchResult r = RunFitBatch(Folders(), o);
  EXPECT_EQ(r.status, FitBatchStatus::kInterrupted) << r.BriefReport();
  EXPECT_TRUE(r.capsules.empty());
  EXPECT_TRUE(fs::exists(dir_ / "out/results.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out/capsules/a_capsule.json"));
}

TEST_F(FitBatch, InvalidOptionsAreRefused) {
  FitBatchOptions o = Options();
  o.jobs = 0;
  EXPECT_EQ(RunFitBatch(Folders(), o).status, FitBatchStatus::kInvalidOptions);
  EXPECT_EQ(RunFitBatch({}, Options()).status, FitBatchStatus::kIoError);
}

}  // namespace
}  // namespace capfit
