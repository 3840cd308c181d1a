// capfit extract's kernels (data/background.h, data/tube_walls.h, data/outline_extract.h,
// data/steady_check.h, data/extract.h, data/extract_folder.h) on images made here with a known
// truth: two straight walls and an elliptic capsule outline, each a dark line 2 px wide blurred by
// a Gaussian of 1.5 px, the tube radius R = 100 px and a small tilt, with Gaussian noise at 2% of
// the lines' contrast (std::mt19937_64, seeded). The ellipse is the analytic truth.
#include "data/extract.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "data/extract_folder.h"
#include "data/extract_sidecar.h"
#include "data/manifest.h"
#include "data/measured_capsule_io.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

struct Ellipse {
  double cx = 320, a = 90, b = 75;  // centre on the axis, semi-axes along and across it, px
};

struct Scene {
  int rows = 300, cols = 640;
  double axis = 150, R = 100, tilt = 0.01;  // tilt in radians about (cols/2, axis)
  double line_width = 2, blur = 1.5;
  double bright = 0.8, depth = 0.4;  // background level; a line's darkness at its centre
  double noise_fraction = 0.02;      // of depth
  double gradient = 0;               // illumination: relative change across the width
  bool walls = true;
  std::vector<Ellipse> capsules;
};

// Distance from (x, y) to the ellipse x^2/a^2 + y^2/b^2 = 1, negative inside: Newton on the
// parameter of the closest point, in the first quadrant by symmetry.
double EllipseDistance(double x, double y, double a, double b) {
  const double px = std::abs(x), py = std::abs(y);
  double t = std::atan2(a * py, b * px);
  for (int k = 0; k < 30; ++k) {
    const double c = std::cos(t), s = std::sin(t);
    const double f = (a * a - b * b) * c * s - px * a * s + py * b * c;
    const double df = (a * a - b * b) * (c * c - s * s) - px * a * c - py * b * s;
    t = std::clamp(t - f / df, 0.0, M_PI / 2);
  }
  const double d = std::hypot(px - a * std::cos(t), py - b * std::sin(t));
  return (px * px / (a * a) + py * py / (b * b) < 1) ? -d : d;
}

Eigen::Vector2d ToTube(const Scene& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d origin(s.cols / 2.0, s.axis);
  return origin + Eigen::Rotation2Dd(-s.tilt) * (p - origin);
}

// The darkness profile of a line of width w blurred by sigma, at distance d from its centre.
double LineDarkness(const Scene& s, double d) {
  auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double h = s.line_width / 2;
  const double peak = phi(h / s.blur) - phi(-h / s.blur);
  return s.depth / peak * (phi((d + h) / s.blur) - phi((d - h) / s.blur));
}

GreyImage Render(const Scene& s, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, s.noise_fraction * s.depth);
  GreyImage image;
  image.value.resize(s.rows, s.cols);
  for (int j = 0; j < s.cols; ++j) {
    for (int i = 0; i < s.rows; ++i) {
      const Eigen::Vector2d q = ToTube(s, {j + 0.5, i + 0.5});
      double dark = 0;
      if (s.walls)
        dark += LineDarkness(s, q.y() - (s.axis - s.R)) + LineDarkness(s, q.y() - (s.axis + s.R));
      for (const Ellipse& e : s.capsules) {
        const double x = q.x() - e.cx, y = q.y() - s.axis;
        const double f = x * x / (e.a * e.a) + y * y / (e.b * e.b) - 1;
        const double gradient = 2 * std::hypot(x / (e.a * e.a), y / (e.b * e.b));
        if (std::abs(f) / gradient < 12) dark += LineDarkness(s, EllipseDistance(x, y, e.a, e.b));
      }
      const double light = 1 + s.gradient * ((j + 0.5) / s.cols - 0.5);
      image.value(i, j) =
          static_cast<float>(std::clamp((s.bright - dark) * light + noise(random), 0.0, 1.0));
    }
  }
  return image;
}

// RMS distance of image points to the scene's ellipse e.
double RmsToTruth(const Scene& s, const Ellipse& e, const Eigen::Matrix2Xd& points) {
  double sum = 0;
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const Eigen::Vector2d q = ToTube(s, points.col(k));
    sum += std::pow(EllipseDistance(q.x() - e.cx, q.y() - s.axis, e.a, e.b), 2);
  }
  return std::sqrt(sum / points.cols());
}

// V = pi/2 |closed integral of r |r| dx| over a full outline in the tube frame (r = y - axis):
// both halves' volumes of revolution, averaged.
double VolumeRadius(const Eigen::Matrix2Xd& p, double axis) {
  double integral = 0;
  for (Eigen::Index k = 0; k < p.cols(); ++k) {
    const Eigen::Vector2d a = p.col(k), b = p.col((k + 1) % p.cols());
    const double ra = a.y() - axis, rb = b.y() - axis;
    integral += 0.5 * (ra * std::abs(ra) + rb * std::abs(rb)) * (b.x() - a.x());
  }
  const double volume = M_PI / 2 * std::abs(integral);
  return std::cbrt(3 * volume / (4 * M_PI));
}

std::vector<std::string> Names(std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < n; ++k) names.push_back("f" + std::to_string(k) + ".png");
  return names;
}

// A capsule crossing the field of view: frames with the capsule at cx = 140, 230, ..., 500.
std::vector<GreyImage> MovingCapsule(Scene s, const std::vector<Ellipse>& shapes) {
  std::vector<GreyImage> frames;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    s.capsules = {shapes[k]};
    s.capsules[0].cx = 140 + 90.0 * k;
    frames.push_back(Render(s, 100 + k));
  }
  return frames;
}

// The acceptance case of issue 24: R = 100 px, blur 1.5 px, noise 2% of the contrast.
TEST(Extract, OutlineTubeAndSizeFromBlurredNoisyFrames) {
  const Scene scene;
  const std::vector<GreyImage> frames = MovingCapsule(scene, std::vector<Ellipse>(5));
  const ExtractResult r = ExtractCapsule(frames, Names(frames.size()), {});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.accepted, 5) << r.frames[0].outline.message;
  // Tube: the walls' centre lines are at R = 100 px, tilted by 0.01 rad. 0.1% of R is 0.1 px;
  // the fits over 640 columns average the edge noise (about 0.05 px per column) to ~0.003 px.
  EXPECT_NEAR(r.tube.radius_px, scene.R, 1e-3 * scene.R) << r.tube.BriefReport();
  EXPECT_NEAR(r.tube.axis_px, scene.axis, 0.05);
  EXPECT_NEAR(r.tube.tilt, scene.tilt, 1e-4);
  EXPECT_GT(r.tube.radius_error_px, 0);
  EXPECT_LT(std::abs(r.tube.radius_px - scene.R), 10 * r.tube.radius_error_px + 0.02);
  // a/R of the ellipse: (a b^2)^(1/3)/R, the radius of the sphere of its volume.
  const double true_size = std::cbrt(90.0 * 75 * 75) / scene.R;
  double worst_rms = 0, worst_size = 0;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    Ellipse truth;
    truth.cx = 140 + 90.0 * k;
    // The outline's RMS distance to the analytic ellipse (the centre of the drawn line): the
    // issue's 0.2 px, against edge noise of ~0.05 px and the line centre's sub-pixel bias.
    const double rms = RmsToTruth(scene, truth, r.frames[k].outline.points);
    const double size = VolumeRadius(r.frames[k].tube_points, r.tube.axis_px) / r.tube.radius_px;
    worst_rms = std::max(worst_rms, rms);
    worst_size = std::max(worst_size, std::abs(size / true_size - 1));
    EXPECT_LT(rms, 0.2) << r.frames[k].name;
    // a/R from the volume within 0.3% (issue 24): a 0.2 px bias all round would give 0.25%.
    EXPECT_NEAR(size, true_size, 3e-3 * true_size) << r.frames[k].name;
    // The noise estimate is of the edge noise's size (the outline's scatter about the truth).
    EXPECT_GT(r.frames[k].outline.sigma_px, 0.2 * rms);
    EXPECT_LT(r.frames[k].outline.sigma_px, 0.2);
  }
  std::printf(
      "outline RMS to the ellipse <= %.4f px; R %.5f px (error %.2e); a/R error <= %.2e; "
      "sigma %.4f px\n",
      worst_rms, r.tube.radius_px, r.tube.radius_px / scene.R - 1, worst_size, r.sigma_px);
  EXPECT_TRUE(r.steady.steady()) << r.steady.message;
  EXPECT_EQ(r.flow_direction, +1);
}

// A capsule that grows from frame to frame (still entering) is flagged, with its spread.
TEST(Extract, SteadyCheckFlagsAChangingShape) {
  std::vector<Ellipse> shapes(5);
  for (std::size_t k = 0; k < shapes.size(); ++k) shapes[k].a = 80 + 3.0 * k;
  const std::vector<GreyImage> frames = MovingCapsule(Scene{}, shapes);
  const ExtractResult r = ExtractCapsule(frames, Names(frames.size()), {});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.steady.status, SteadyStatus::kNotSteady) << r.steady.message;
  // The ends move by up to 6 px against the middle frame; over the outline, an RMS of a few px.
  EXPECT_GT(r.steady.spread_px, 1.0);
  EXPECT_NE(r.steady.message.find("not one steady shape"), std::string::npos);
}

Eigen::ArrayXXf DarknessOf(const Scene& with_capsules) {
  Scene background = with_capsules;
  background.capsules.clear();
  background.noise_fraction = 0;
  return RemoveBackground(Render(with_capsules, 7).value, Render(background, 7).value,
                          BackgroundCorrection::kSubtract);
}

TEST(Extract, SkipsAFrameWithoutTheWholeCapsule) {
  Scene s;
  s.capsules = {Ellipse{}};
  s.capsules[0].cx = 60;  // x from -30 px: cut off by the image's left edge
  OutlineResult o = ExtractOutline(DarknessOf(s));
  EXPECT_EQ(o.status, OutlineStatus::kTouchesBorder) << o.message;
  EXPECT_NE(o.message.find("touches the image's edge"), std::string::npos);

  s.capsules = {{200, 40, 40}, {450, 40, 40}};
  o = ExtractOutline(DarknessOf(s));
  EXPECT_EQ(o.status, OutlineStatus::kSeveralObjects) << o.message;
  EXPECT_EQ(o.objects, 2);

  s.capsules.clear();
  o = ExtractOutline(DarknessOf(s));
  EXPECT_EQ(o.status, OutlineStatus::kNoObject) << o.message;

  // A filled dark disc has an edge but no dark line along its normals.
  Eigen::ArrayXXf disc = Eigen::ArrayXXf::Zero(s.rows, s.cols);
  for (int j = 0; j < s.cols; ++j)
    for (int i = 0; i < s.rows; ++i)
      if (std::hypot(j + 0.5 - 320, i + 0.5 - 150) < 60) disc(i, j) = 0.4f;
  o = ExtractOutline(disc);
  EXPECT_EQ(o.status, OutlineStatus::kRefinementFailed) << o.message;
}

TEST(Extract, TubeWallsAndTheirFailures) {
  Scene s;
  s.tilt = -0.02;
  TubeWalls t = FindTubeWalls(Render(s, 3).value);
  ASSERT_TRUE(t.ok()) << t.message;
  EXPECT_NEAR(t.tilt, -0.02, 1e-4);
  EXPECT_NEAR(t.radius_px, 100, 0.1);

  s.walls = false;
  t = FindTubeWalls(Render(s, 3).value);
  EXPECT_EQ(t.status, TubeWallStatus::kNoTube) << t.message;

  // The lower half from a tube tilted otherwise: its wall at 0.025 more slope is not parallel
  // to the upper; at 0.1 more it leaves the search band about its first row in most columns.
  s.walls = true;
  for (const double turn : {0.025, 0.1}) {
    GreyImage image = Render(s, 3);
    Scene turned = s;
    turned.tilt += turn;
    const GreyImage other = Render(turned, 4);
    for (int i = s.rows / 2; i < s.rows; ++i) image.value.row(i) = other.value.row(i);
    t = FindTubeWalls(image.value);
    EXPECT_EQ(t.status, turn < 0.05 ? TubeWallStatus::kNotParallel : TubeWallStatus::kTooFewColumns)
        << t.message;
  }

  EXPECT_EQ(FindTubeWalls(Eigen::ArrayXXf::Zero(4, 100)).status, TubeWallStatus::kEmptyImage);
}

TEST(Extract, BackgroundNeedsFramesOfOneSize) {
  std::vector<GreyImage> frames(2);
  for (GreyImage& f : frames) f.value = Eigen::ArrayXXf::Constant(20, 30, 0.5f);
  EXPECT_EQ(MedianBackground(frames, {}).status, BackgroundStatus::kTooFewFrames);
  frames.push_back(frames[0]);
  frames[2].value.resize(20, 31);
  EXPECT_EQ(MedianBackground(frames, {}).status, BackgroundStatus::kSizeMismatch);
  EXPECT_EQ(MedianBackground({}, {}).status, BackgroundStatus::kNoFrames);
  // The median drops what darkens one pixel in a minority of the frames.
  frames[2].value = frames[0].value;
  frames[1].value(3, 4) = 0.1f;
  const BackgroundResult b = MedianBackground(frames, {});
  ASSERT_TRUE(b.ok());
  EXPECT_FLOAT_EQ(b.background(3, 4), 0.5f);
}

// An illumination falling by 40% across the image: divided out; the tube given by flags.
TEST(Extract, DividedBackgroundAndGivenTube) {
  Scene scene;
  scene.tilt = 0;
  scene.gradient = -0.4;
  const std::vector<GreyImage> frames = MovingCapsule(scene, std::vector<Ellipse>(5));
  ExtractOptions options;
  options.background.correction = BackgroundCorrection::kDivide;
  options.tube_radius_px = 100;
  options.axis_px = 150;
  const ExtractResult r = ExtractCapsule(frames, Names(frames.size()), options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.tube.measured);
  ASSERT_EQ(r.accepted, 5);
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    Ellipse truth;
    truth.cx = 140 + 90.0 * k;
    EXPECT_LT(RmsToTruth(scene, truth, r.frames[k].outline.points), 0.2) << r.frames[k].name;
  }
}

// The folder written is one capfit import and fit read: its a/R is the truth's.
TEST(Extract, WritesACapsuleFolderTheLoaderReads) {
  const Scene scene;
  const std::vector<GreyImage> frames = MovingCapsule(scene, std::vector<Ellipse>(4));
  const ExtractResult r = ExtractCapsule(frames, Names(frames.size()), {});
  ASSERT_TRUE(r.ok()) << r.message;
  ScopedTempDir dir("extract_test");
  ExtractFolderOptions o;
  o.out = dir / "caps";
  o.pixel_size = {0.5, "um"};
  o.flow_rate = {2, "uL/min"};
  o.viscosity = {1, "mPa s"};
  const ExtractWriteResult w = WriteExtractedCapsule(r, o);
  ASSERT_TRUE(w.ok()) << w.message;
  EXPECT_EQ(w.files.size(), 5u);
  MeasuredCapsule capsule;
  std::vector<ReadError> errors;
  ASSERT_TRUE(LoadMeasuredCapsule(o.out, &capsule, &errors))
      << (errors.empty() ? "" : errors[0].ToString());
  EXPECT_NEAR(capsule.size, std::cbrt(90.0 * 75 * 75) / 100, 3e-3);

  // A misspelt unit is refused by the manifest's rules before anything is written.
  o.viscosity.unit = "mPa x";
  const ExtractWriteResult bad = CheckExtractFolderOptions(o);
  EXPECT_EQ(bad.status, ExtractWriteStatus::kInvalidOptions);
  EXPECT_NE(bad.message.find("profile[1].mu.unit"), std::string::npos) << bad.message;
  o.viscosity = {};
  o.flow_rate = {};
  EXPECT_EQ(CheckExtractFolderOptions(o).status, ExtractWriteStatus::kInvalidOptions);
}

// Two runs of one capsule at two flow conditions: the second appended to the first's folder
// gives one folder of both runs' profiles, each with its eps, sigma the RMS over them all; a run
// of another tube is refused, and the folder is left as it was.
TEST(Extract, AppendsARunAtAnotherFlowCondition) {
  const Scene scene;
  const std::vector<GreyImage> frames = MovingCapsule(scene, std::vector<Ellipse>(4));
  const ExtractResult first = ExtractCapsule(frames, Names(frames.size()), {});
  ASSERT_TRUE(first.ok()) << first.message;
  std::vector<Ellipse> other_shape(4);  // shorter: the capsule moves by more than its length
  for (Ellipse& e : other_shape) e.a = 85;
  const ExtractResult second = ExtractCapsule(MovingCapsule(scene, other_shape), Names(4), {});
  ASSERT_TRUE(second.ok()) << second.message;
  ASSERT_EQ(first.accepted + second.accepted, 8);

  ScopedTempDir dir("extract_test");
  ExtractFolderOptions o;
  o.out = dir / "caps";
  o.pixel_size = {0.5, "um"};
  o.eps = 0.02;
  o.append = true;  // no capsule.toml yet: written as new
  const ExtractWriteResult w1 = WriteExtractedCapsule(first, o);
  ASSERT_TRUE(w1.ok()) << w1.message;
  EXPECT_FALSE(w1.appended);
  o.eps = 0.05;
  o.pixel_size = {};  // taken from the folder
  const ExtractWriteResult w2 = WriteExtractedCapsule(second, o);
  ASSERT_TRUE(w2.ok()) << w2.message;
  EXPECT_TRUE(w2.appended);
  ASSERT_EQ(w2.files.size(), 5u);
  EXPECT_NE(w2.files[0].find("run2-frame001.csv"), std::string::npos) << w2.files[0];

  const CapsuleFolder folder = LoadCapsuleFolder(o.out);
  ASSERT_TRUE(folder.ok) << (folder.errors.empty() ? "" : folder.errors[0].ToString());
  ASSERT_EQ(folder.manifest.profiles.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_DOUBLE_EQ(folder.manifest.profiles[k].eps, k < 4 ? 0.02 : 0.05) << k;
    EXPECT_TRUE(folder.profiles[k].ok) << k;
  }
  EXPECT_EQ(folder.manifest.profiles[4].file, "run2-frame001.csv");
  EXPECT_DOUBLE_EQ(folder.manifest.pixel_size.si, 5e-7);
  EXPECT_NEAR(folder.manifest.R, first.tube.radius_px, 1e-6);
  double squares = 0;
  for (const ExtractResult* r : {&first, &second})
    for (const FrameOutline& f : r->frames) squares += f.outline.sigma_px * f.outline.sigma_px;
  EXPECT_NEAR(folder.manifest.sigma, std::sqrt(squares / 8), 1e-8);

  // A third run, of a tube 0.5 px wider and tilted by 0.001 rad more: refused, nothing written.
  std::string before;
  {
    std::ifstream in(o.out + "/capsule.toml");
    before.assign(std::istreambuf_iterator<char>(in), {});
  }
  ExtractResult other = first;
  other.tube.radius_px += 0.5;
  other.tube.tilt += 1e-3;
  o.eps = 0.08;
  const ExtractWriteResult bad = WriteExtractedCapsule(other, o);
  EXPECT_EQ(bad.status, ExtractWriteStatus::kMismatch);
  EXPECT_NE(bad.message.find("tube R: the folder's"), std::string::npos) << bad.message;
  EXPECT_NE(bad.message.find("tube tilt: the folder's"), std::string::npos) << bad.message;
  EXPECT_EQ(bad.message.find("tube axis"), std::string::npos) << bad.message;
  std::string after;
  {
    std::ifstream in(o.out + "/capsule.toml");
    after.assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_EQ(after, before);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(o.out)) files += e.is_regular_file();
  EXPECT_EQ(files, 9);  // 8 profiles and capsule.toml

  // Another pixel size is refused too.
  o.pixel_size = {0.6, "um"};
  const ExtractWriteResult size = WriteExtractedCapsule(second, o);
  EXPECT_EQ(size.status, ExtractWriteStatus::kMismatch);
  EXPECT_NE(size.message.find("pixel_size: the folder's 0.5 um, this run's 0.6 um"),
            std::string::npos)
      << size.message;
}

TEST(Extract, SidecarGivesPixelSizeAndFlow) {
  ScopedTempDir dir("extract_test");
  const std::string path = dir / "flow.toml";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(
      "id = \"caps-3\"\npixel_size = { value = 0.5, unit = \"um\" }\nQ = 3.3e-11\n"
      "mu = { value = 1, unit = \"mPa s\" }\nflow_direction = \"-x\"\n",
      f);
  std::fclose(f);
  ExtractFolderOptions o;
  const SidecarResult r = ReadExtractSidecar(path, &o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(o.id, "caps-3");
  EXPECT_EQ(o.pixel_size.unit, "um");
  EXPECT_DOUBLE_EQ(o.flow_rate.value, 3.3e-11);
  EXPECT_EQ(o.flow_rate.unit, "m3/s");
  EXPECT_EQ(o.flow_direction, -1);

  f = std::fopen(path.c_str(), "w");
  std::fputs("pixel_size = \"big\"\nsigme = 1\n", f);
  std::fclose(f);
  const SidecarResult bad = ReadExtractSidecar(path, &o);
  EXPECT_EQ(bad.status, SidecarStatus::kInvalid);
  EXPECT_NE(bad.message.find("flow.toml:2: sigme: unknown key"), std::string::npos) << bad.message;
  EXPECT_NE(bad.message.find("flow.toml:1: pixel_size: expected"), std::string::npos);
  EXPECT_EQ(ReadExtractSidecar(dir / "none.toml", &o).status, SidecarStatus::kIoError);
}

}  // namespace
}  // namespace capfit
