#include "data/fit_shard.h"

#include <gtest/gtest.h>

#include <fstream>
#include <memory>

#include "tests/temp_dir.h"

namespace capfit {
namespace {

FitShardRecord Record() {
  FitShardRecord r;
  r.shard = {2, 3};
  r.folders = {"caps/a", "caps/b", "caps/c", "caps/d", "caps/e, \"quoted\""};
  r.options_fingerprint = "sk,es,-ceres-differences-rms_closest_point-fast-0-4-0x1.2p+3";
  r.options.laws = {FitLaw::kSkalak, FitLaw::kEvansSkalak};
  r.options.backend = FitBackend::kNlopt;
  r.options.metric = ProfileMetric::kHausdorff;
  r.options.preset = "fast";
  r.options.free_eps = true;
  r.options.max_wall_seconds = 0.1 / 3.0;  // a long binary expansion: any lost digit shows
  auto atlas = std::make_shared<Atlas>();
  atlas->source = "atlases/sk/sweep.h5";
  r.options.atlases.push_back(atlas);
  r.entries = {{2, "capsules/c.json", "0123abcd-" + r.options_fingerprint, ""}};
  r.complete = true;
  return r;
}

TEST(FitShard, RoundTripsThroughAFile) {
  ScopedTempDir dir;
  const FitShardRecord r = Record();
  std::string error;
  ASSERT_TRUE(WriteFitShard(dir.path(), r, &error)) << error;
  FitShardRecord back;
  ASSERT_TRUE(ReadFitShard(dir.path() + "/shard.json", &back, &error)) << error;
  EXPECT_EQ(back.shard.index, 2);
  EXPECT_EQ(back.shard.count, 3);
  EXPECT_EQ(back.folders, r.folders);
  EXPECT_EQ(back.options_fingerprint, r.options_fingerprint);
  EXPECT_TRUE(back.complete);
  ASSERT_EQ(back.entries.size(), 1u);
  EXPECT_EQ(back.entries[0].folder, 2);
  EXPECT_EQ(back.entries[0].state, "capsules/c.json");
  EXPECT_EQ(back.entries[0].fingerprint, r.entries[0].fingerprint);
  // What the result files record of the options comes back as it went.
  EXPECT_EQ(FitOptionsJson(back.options), FitOptionsJson(r.options));
  EXPECT_EQ(back.options.max_wall_seconds, r.options.max_wall_seconds);
  EXPECT_EQ(back.options.backend, FitBackend::kNlopt);
  EXPECT_EQ(back.options.metric, ProfileMetric::kHausdorff);
}

TEST(FitShard, MalformedRecordsAreErrorsNamingTheFileAndField) {
  ScopedTempDir dir;
  const std::string path = dir.path() + "/shard.json";
  const auto read = [&](const nlohmann::json& j) {
    std::ofstream(path) << j.dump();
    FitShardRecord r;
    std::string error;
    EXPECT_FALSE(ReadFitShard(path, &r, &error));
    EXPECT_NE(error.find(path), std::string::npos) << error;
    return error;
  };
  const nlohmann::json good = FitShardJson(Record());
  nlohmann::json j = good;
  j["version"] = kFitShardVersion + 1;
  EXPECT_NE(read(j).find("version"), std::string::npos);
  j = good;
  j.erase("complete");
  EXPECT_NE(read(j).find("'complete' missing"), std::string::npos);
  j = good;
  j["shard"] = 3;  // of 3
  EXPECT_NE(read(j).find("0 <= K < N"), std::string::npos);
  j = good;
  j["entries"][0]["folder"] = 5;
  EXPECT_NE(read(j).find("folder 5 is not one of the 5 folders"), std::string::npos);
  j = good;
  j["options"]["laws"] = {"sk", "xx"};
  EXPECT_NE(read(j).find("options: laws"), std::string::npos);
  j = good;
  j["options"]["metric"] = "closest";
  EXPECT_NE(read(j).find("metric 'closest'"), std::string::npos);
  for (const char* state : {"/etc/passwd", "capsules/../../x.json", "capsules/a/b.json"}) {
    j = good;
    j["entries"][0]["state"] = state;
    EXPECT_NE(read(j).find("is not a file in the shard's capsules/"), std::string::npos) << state;
  }
  j = good;
  j["folders"] = "caps/a";
  EXPECT_NE(read(j).find("'folders' is not of the expected type"), std::string::npos);
  std::ofstream(path) << good.dump().substr(0, 40);
  FitShardRecord r;
  std::string error;
  EXPECT_FALSE(ReadFitShard(path, &r, &error));
  EXPECT_NE(error.find("not valid JSON"), std::string::npos) << error;
  EXPECT_FALSE(ReadFitShard(dir.path() + "/none.json", &r, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

}  // namespace
}  // namespace capfit
