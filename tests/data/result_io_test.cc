#include "data/result_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "data/atomic_file.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

TEST(AtomicFile, WritesWholeContentAndReplaces) {
  const ScopedTempDir dir("capfit_atomic");
  const std::string path = dir / "out.txt";
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, "first", &error)) << error;
  ASSERT_TRUE(WriteFileAtomically(path, "second\n", &error)) << error;
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "second\n");
}

TEST(AtomicFile, ReportsPathOnFailure) {
  std::string error;
  EXPECT_FALSE(WriteFileAtomically("/nonexistent-dir/x.json", "{}", &error));
  EXPECT_NE(error.find("/nonexistent-dir/x.json"), std::string::npos);
}

TEST(ResultIo, JsonCarriesStatusUnitsAndHidesNumbersUnlessSteady) {
  RigidSphereResult r;
  r.status = SolveStatus::kNotConverged;
  r.message = "bad";
  nlohmann::json j = ToJson(r);
  EXPECT_EQ(j["status"], "not_converged");
  EXPECT_FALSE(j.contains("U"));
  EXPECT_TRUE(j.contains("units"));
  r.status = SolveStatus::kSteady;
  r.U = 1.25;
  j = ToJson(r);
  EXPECT_EQ(j["status"], "steady");
  EXPECT_DOUBLE_EQ(j["U"].get<double>(), 1.25);
}

}  // namespace
}  // namespace capfit
