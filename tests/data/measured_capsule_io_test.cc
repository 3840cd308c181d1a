#include "data/measured_capsule_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace capfit {
namespace {

const std::string kCircle = std::string(CAPFIT_TEST_DATA_DIR) + "/capsules/circle";

std::string Messages(const std::vector<ReadError>& errors) {
  std::string out;
  for (const ReadError& e : errors) out += e.ToString() + "\n";
  return out;
}

// The circle's points are vertices of polygons inscribed in a circle of radius 0.8 R with 5 degree
// steps: the recovered radius lies within the sagitta 0.8 (1 - cos 2.5 deg) = 7.6e-4 R of 0.8
// (the fold's spline resampling is closer still).
constexpr double kSagitta = 0.8 * (1.0 - 0.99904822158185780);  // cos(2.5 deg)

TEST(MeasuredCapsuleIo, CircleInPixelsYDownFlowTowardsMinusX) {
  MeasuredCapsule c;
  std::vector<ReadError> errors;
  ASSERT_TRUE(LoadMeasuredCapsule(kCircle, &c, &errors)) << Messages(errors);
  EXPECT_EQ(c.id, "circle");
  ASSERT_EQ(c.profiles.size(), 3u);
  EXPECT_NEAR(c.size, 0.8, kSagitta);
  EXPECT_LT(c.size_spread, kSagitta);  // one circle seen three times
  EXPECT_DOUBLE_EQ(c.sigma, 0.5 / 50);
  EXPECT_DOUBLE_EQ(c.Ks_over_Gs, 3.0);
  for (const MeasuredProfile& p : c.profiles) {
    SCOPED_TRACE(p.name);
    const Eigen::Index n = p.points.cols();
    // Flow towards -x in the file: x = -X/R, so the front (downstream) pole is the smallest file
    // X, 300 - 40 px, at x = -260/50, and the rear pole at x = -340/50.
    EXPECT_NEAR(p.points(0, 0), -260.0 / 50, 1e-9);
    EXPECT_NEAR(p.points(0, n - 1), -340.0 / 50, 1e-9);
    // The axis at r = 0: both poles on it, the equator 0.8 R from it.
    EXPECT_NEAR(p.points(1, 0), 0.0, 1e-9);
    EXPECT_NEAR(p.points(1, n - 1), 0.0, 1e-9);
    EXPECT_NEAR(p.points.row(1).maxCoeff(), 0.8, kSagitta);
    EXPECT_GE(p.points.row(1).minCoeff(), 0.0);
  }
  EXPECT_LT(c.profiles[0].fold_rms, 1e-4);  // symmetric up to the files' rounding to 1e-4 px
  EXPECT_DOUBLE_EQ(c.profiles[0].eps, 0.05);
  EXPECT_TRUE(std::isnan(c.profiles[0].mu_V));
  // Q = 1 uL/min, mu = 1 mPa s, R = 50 um: mu V = mu Q/(pi R^2).
  EXPECT_NEAR(c.profiles[1].mu_V, 1e-3 * (1e-9 / 60) / (M_PI * 50e-6 * 50e-6), 1e-15);
  EXPECT_TRUE(std::isnan(c.profiles[1].eps));
  EXPECT_DOUBLE_EQ(c.profiles[2].eps, 0.02 * 3.0);  // Ca = eps G_s/K_s
}

// A folder written by the test: the circle's full outline under a manifest given as text.
class TempFolder {
 public:
  explicit TempFolder(const std::string& manifest)
      : path_(std::filesystem::temp_directory_path() /
              ("capfit_mcio_" + std::to_string(std::hash<std::string>{}(manifest)))) {
    std::filesystem::create_directories(path_);
    std::filesystem::copy_file(kCircle + "/full.csv", path_ / "full.csv",
                               std::filesystem::copy_options::overwrite_existing);
    std::ofstream(path_ / "capsule.toml") << manifest;
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

const std::string kHead =
    "id = \"t\"\nunits = \"px\"\nflow_direction = \"+x\"\n[tube]\nR = 50\naxis = 100\n";

TEST(MeasuredCapsuleIo, KnownRadiusOverridesTheVolumeEstimate) {
  const TempFolder f("a = 41\n" + kHead +
                     "[[profile]]\nfile = \"full.csv\"\noutline = \"full\"\neps = 0.1\n");
  MeasuredCapsule c;
  std::vector<ReadError> errors;
  ASSERT_TRUE(LoadMeasuredCapsule(f.path(), &c, &errors)) << Messages(errors);
  EXPECT_DOUBLE_EQ(c.size, 41.0 / 50);
  EXPECT_EQ(c.size_spread, 0.0);  // one profile: no spread
  EXPECT_TRUE(std::isnan(c.sigma));
}

TEST(MeasuredCapsuleIo, OutlineThatContradictsTheManifestNamesTheFile) {
  const TempFolder f(kHead + "[[profile]]\nfile = \"full.csv\"\noutline = \"half\"\neps = 0.1\n");
  MeasuredCapsule c;
  std::vector<ReadError> errors;
  EXPECT_FALSE(LoadMeasuredCapsule(f.path(), &c, &errors));
  ASSERT_EQ(errors.size(), 1u) << Messages(errors);
  EXPECT_EQ(errors[0].file, f.path() + "/full.csv");
  EXPECT_FALSE(errors[0].io);
  EXPECT_NE(errors[0].what.find("profile[1]"), std::string::npos) << errors[0].ToString();
  EXPECT_NE(errors[0].what.find("outline = \"half\""), std::string::npos) << errors[0].ToString();
  EXPECT_NE(errors[0].what.find("capsule.toml:7"), std::string::npos) << errors[0].ToString();
}

TEST(MeasuredCapsuleIo, MissingFolderIsAnIoError) {
  MeasuredCapsule c;
  std::vector<ReadError> errors;
  EXPECT_FALSE(LoadMeasuredCapsule(kCircle + "/nowhere", &c, &errors));
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(errors[0].io) << Messages(errors);
}

}  // namespace
}  // namespace capfit
