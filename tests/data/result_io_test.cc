#include "data/result_io.h"

#include <gtest/gtest.h>

#include <cmath>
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

// The evidence of a failed solve: the growth rate only where it was measured, the bending length
// only for a compressed meridian.
TEST(ResultIo, CapsuleJsonCarriesTheEvidenceMeasured) {
  CapsuleSolution s;
  s.parameters.bending = 1e-5;
  s.last_shape.eps = 0.3;
  s.last_shape.min_T1 = -0.1;
  s.last_shape.intervals = 160;
  nlohmann::json j = ToJson(s);
  ASSERT_TRUE(j.contains("last_shape"));
  EXPECT_FALSE(j["last_shape"].contains("growth_rate"));
  EXPECT_DOUBLE_EQ(j["last_shape"]["bending_length"].get<double>(), std::sqrt(1e-4));
  s.last_shape.growth_rate = -0.004;
  s.last_shape.min_T1 = 0.2;
  j = ToJson(s);
  EXPECT_DOUBLE_EQ(j["last_shape"]["growth_rate"].get<double>(), -0.004);
  EXPECT_FALSE(j["last_shape"].contains("bending_length"));
  EXPECT_EQ(j["last_shape"]["membrane_intervals"], 160);
}

}  // namespace
}  // namespace capfit
