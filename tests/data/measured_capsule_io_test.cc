#include "data/measured_capsule_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/temp_dir.h"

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
// Or, given profile, that text as full.csv.
class TempFolder {
 public:
  explicit TempFolder(const std::string& manifest, const std::string& profile = "") {
    const std::filesystem::path path = dir_.path();
    if (profile.empty())
      std::filesystem::copy_file(kCircle + "/full.csv", path / "full.csv");
    else
      std::ofstream(path / "full.csv") << profile;
    std::ofstream(path / "capsule.toml") << manifest;
  }
  const std::string& path() const { return dir_.path(); }

 private:
  ScopedTempDir dir_{"capfit_mcio"};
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

const std::string kFullEntry = "[[profile]]\nfile = \"full.csv\"\noutline = \"full\"\neps = 0.1\n";
const std::string kHalfEntry = "[[profile]]\nfile = \"full.csv\"\noutline = \"half\"\neps = 0.1\n";

// The circle of radius 40 px about (300, 100) from angle a0 to a1 (degrees), 10 degree steps, as
// a CSV with a header: point k on line k + 2.
std::string Arc(int a0, int a1, double ry = 40) {
  std::string csv = "x,y\n";
  for (int a = a0; a <= a1; a += 10) {
    const double t = a * M_PI / 180;
    csv += std::to_string(300 + 40 * std::cos(t)) + "," + std::to_string(100 - ry * std::sin(t)) +
           "\n";
  }
  return csv;
}

MeasuredCapsule Load(const TempFolder& f, std::vector<ReadError>* errors,
                     std::vector<ReadError>* warnings = nullptr) {
  MeasuredCapsule c;
  LoadMeasuredCapsule(f.path(), &c, errors, warnings);
  return c;
}

// Exact repeats (a polygon's closing point, a point given twice) are dropped with one warning
// that names the first repeat's line: the profile is the one without them.
TEST(MeasuredCapsuleIo, DropsRepeatedPointsWithAWarning) {
  std::vector<ReadError> errors, warnings;
  const MeasuredCapsule clean =
      Load(TempFolder(kHead + kFullEntry, Arc(0, 350)), &errors, &warnings);
  ASSERT_TRUE(errors.empty()) << Messages(errors);
  EXPECT_TRUE(warnings.empty()) << Messages(warnings);
  const std::string arc = Arc(0, 350);
  const std::string second = arc.substr(4, arc.find('\n', 4) - 3);  // line 2, the first point
  const MeasuredCapsule c =
      Load(TempFolder(kHead + kFullEntry, arc + second + second), &errors, &warnings);
  ASSERT_TRUE(errors.empty()) << Messages(errors);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].what.find("2 repeated points dropped (the first, (340, 100) on line 38, "
                                  "repeats line 2)"),
            std::string::npos)
      << warnings[0].ToString();
  ASSERT_EQ(c.profiles.size(), 1u);
  EXPECT_EQ(c.profiles[0].points, clean.profiles[0].points);
}

// Each refusal names the profile file, the offending point's line and the manifest entry.
TEST(MeasuredCapsuleIo, RefusesPointsBeyondTheWall) {
  std::vector<ReadError> errors;
  // Half-height 60 px in a tube of R = 50 px: the top point (angle 90, line 11) is 1.2 R out.
  Load(TempFolder(kHead + kFullEntry, Arc(0, 350, 60)), &errors);
  ASSERT_EQ(errors.size(), 1u) << Messages(errors);
  EXPECT_EQ(errors[0].line, 11);
  EXPECT_NE(errors[0].what.find("profile[1]"), std::string::npos);
  EXPECT_NE(errors[0].what.find("point (300, 40) lies 1.2 R from the tube axis, beyond the wall"),
            std::string::npos)
      << errors[0].ToString();
  // 52 px is 1.04 R: within 3 sigma (sigma = 1 px = 0.02 R) of the wall's 1.01 R, accepted.
  Load(TempFolder("sigma = 1\n" + kHead + kFullEntry, Arc(0, 350, 52)), &errors);
  EXPECT_TRUE(errors.empty()) << Messages(errors);
}

TEST(MeasuredCapsuleIo, RefusesPartialContours) {
  std::vector<ReadError> errors;
  // The front quarter as a half outline: its rear end (300, 60), line 11, is 0.8 R off the axis.
  Load(TempFolder(kHead + kHalfEntry, Arc(0, 90)), &errors);
  ASSERT_EQ(errors.size(), 1u) << Messages(errors);
  EXPECT_EQ(errors[0].line, 11);
  EXPECT_NE(
      errors[0].what.find("the half outline's rear end (300, 60) lies 0.8 R from the tube axis"),
      std::string::npos)
      << errors[0].ToString();
  // The front half as a full outline: the closing edge from -100 to 100 degrees is the gap.
  Load(TempFolder(kHead + kFullEntry, Arc(-100, 100)), &errors);
  ASSERT_EQ(errors.size(), 1u) << Messages(errors);
  EXPECT_NE(errors[0].what.find("the contour has a gap of 1.58 R"), std::string::npos)
      << errors[0].ToString();
  EXPECT_NE(errors[0].what.find("on line 22"), std::string::npos) << errors[0].ToString();
  // The upper half as a half outline is complete.
  Load(TempFolder(kHead + kHalfEntry, Arc(0, 180)), &errors);
  EXPECT_TRUE(errors.empty()) << Messages(errors);
}

TEST(MeasuredCapsuleIo, RefusesACapsuleWiderThanTheTube) {
  std::vector<ReadError> errors;
  Load(TempFolder("a = 60\n" + kHead + kFullEntry), &errors);
  ASSERT_EQ(errors.size(), 1u) << Messages(errors);
  EXPECT_NE(errors[0].what.find("a: 60 px is larger than the tube radius R = 50 px"),
            std::string::npos)
      << errors[0].ToString();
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
