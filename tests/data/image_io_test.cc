#include "data/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "data/capsule_image.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

GreyImage Ramp(int rows, int cols, int bits) {
  GreyImage g;
  g.bits = bits;
  g.value.resize(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) g.value(i, j) = static_cast<float>((i * cols + j) % 997 / 996.0);
  return g;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Lossless formats give back every value to half a level (the rounding of writing).
TEST(ImageIo, LosslessRoundTrips) {
  ScopedTempDir dir;
  for (const char* name : {"a.png", "a.tif", "a.tiff"})
    for (int bits : {8, 16}) {
      const GreyImage g = Ramp(37, 53, bits);
      const std::string path = dir / name;
      std::string error;
      ASSERT_EQ(WriteImage(path, g, {}, &error), ImageWriteFailure::kNone) << error;
      const FrameReadResult r = ReadFrames({path});
      ASSERT_TRUE(r.ok()) << r.message;
      ASSERT_EQ(r.frames.size(), 1u);
      EXPECT_EQ(r.names[0], name);
      EXPECT_EQ(r.frames[0].bits, bits);
      ASSERT_EQ(r.frames[0].rows(), 37);
      ASSERT_EQ(r.frames[0].cols(), 53);
      const double level = bits == 8 ? 255.0 : 65535.0;
      EXPECT_LE((r.frames[0].value - g.value).abs().maxCoeff(), 0.5 / level + 1e-6)
          << name << " " << bits;
    }
}

// Colour is the mean of its channels, 8 or 16 bit; BMP is read too.
TEST(ImageIo, ColourIsAveragedToGrey) {
  ScopedTempDir dir;
  cv::Mat colour(4, 5, CV_8UC3, cv::Scalar(30, 60, 90));
  ASSERT_TRUE(cv::imwrite(dir / "c.png", colour));
  ASSERT_TRUE(cv::imwrite(dir / "c.bmp", colour));
  cv::Mat wide(4, 5, CV_16UC3, cv::Scalar(1000, 2000, 6000));
  ASSERT_TRUE(cv::imwrite(dir / "w.tif", wide));
  const FrameReadResult r = ReadFrames({dir / "c.png", dir / "c.bmp"});
  ASSERT_TRUE(r.ok()) << r.message;
  for (const GreyImage& g : r.frames) EXPECT_NEAR(g.value(2, 3), 60 / 255.0, 1e-6);
  const FrameReadResult w = ReadFrames({dir / "w.tif"});
  ASSERT_TRUE(w.ok()) << w.message;
  EXPECT_EQ(w.frames[0].bits, 16);
  EXPECT_NEAR(w.frames[0].value(0, 0), 3000 / 65535.0, 1e-6);
}

// An MJPG AVI at quality 100: every frame back, in order and size; JPEG's loss on a rendered
// capsule (blur 1.5 px, no noise) measured 0.08 grey levels mean and 2.5 at most, so 0.5 and 6.
TEST(ImageIo, VideoRoundTrips) {
  ScopedTempDir dir;
  std::vector<GreyImage> frames;
  CapsuleImageOptions o;
  o.width = 320;
  o.height = 160;
  o.axis_y = 80;
  o.tube_radius = 60;
  for (int f = 0; f < 4; ++f) {
    Eigen::Matrix2Xd circle(2, 600);
    for (int k = 0; k < 600; ++k)
      circle.col(k) << 100 + 30 * f + 40 * std::cos(2 * M_PI * k / 600),
          80 + 40 * std::sin(2 * M_PI * k / 600);
    frames.push_back(RenderCapsuleImage({circle}, o));
  }
  std::string error;
  ASSERT_EQ(WriteVideo(dir / "run.avi", frames, {}, &error), ImageWriteFailure::kNone) << error;
  const FrameReadResult r = ReadFrames({dir / "run.avi"});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.frames.size(), 4u);
  for (int f = 0; f < 4; ++f) {
    EXPECT_EQ(r.names[f], "run.avi#" + std::to_string(f));
    ASSERT_EQ(r.frames[f].rows(), 160);
    ASSERT_EQ(r.frames[f].cols(), 320);
    const Eigen::ArrayXXf diff = (r.frames[f].value - frames[f].value).abs() * 255;
    std::printf("frame %d: MJPG error mean %.2f, max %.1f levels\n", f, diff.mean(),
                diff.maxCoeff());
    EXPECT_LT(diff.mean(), 0.5);
    EXPECT_LT(diff.maxCoeff(), 6.0);
  }
  // Nothing but the video is left in the folder (the temporary was renamed).
  const std::filesystem::directory_iterator files(dir.path());
  EXPECT_EQ(std::distance(begin(files), end(files)), 1);
}

TEST(ImageIo, TypedReadFailures) {
  ScopedTempDir dir;
  std::string error;
  ASSERT_EQ(WriteImage(dir / "good.png", Ramp(20, 30, 8), {}, &error), ImageWriteFailure::kNone);
  ASSERT_EQ(WriteImage(dir / "small.png", Ramp(10, 30, 8), {}, &error), ImageWriteFailure::kNone);
  const std::string png = ReadBytes(dir / "good.png");
  WriteBytes(dir / "truncated.png", png.substr(0, png.size() / 2));
  WriteBytes(dir / "empty.png", "");
  WriteBytes(dir / "garbage.avi", std::string(5000, 'x'));
  cv::Mat floats(8, 8, CV_32FC1, cv::Scalar(0.5));
  ASSERT_TRUE(cv::imwrite(dir / "float.tif", floats));
  {  // an AVI with its headers and no frame
    cv::VideoWriter w(dir / "none.avi", cv::CAP_OPENCV_MJPEG,
                      cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(32, 16), false);
    ASSERT_TRUE(w.isOpened());
  }
  const auto failure = [](const std::vector<std::string>& paths, ImageReadFailure expected,
                          const std::string& named) {
    const FrameReadResult r = ReadFrames(paths);
    EXPECT_EQ(r.failure, expected) << ToString(r.failure) << ": " << r.message;
    EXPECT_NE(r.message.find(named), std::string::npos) << r.message;
  };
  failure({}, ImageReadFailure::kNoInput, "no image");
  failure({dir / "missing.png"}, ImageReadFailure::kNotFound, "missing.png");
  failure({dir / "good.png", dir / "empty.png"}, ImageReadFailure::kEmpty, "empty.png");
  failure({dir / "truncated.png"}, ImageReadFailure::kCorrupt, "truncated.png");
  failure({dir / "garbage.avi"}, ImageReadFailure::kCorrupt, "garbage.avi");
  failure({dir / "float.tif"}, ImageReadFailure::kBitDepth, "32-bit float");
  failure({dir / "none.avi"}, ImageReadFailure::kNoFrames, "none.avi");
  failure({dir / "good.png", dir / "small.png"}, ImageReadFailure::kMixedSizes, "small.png");
  failure({dir.path()}, ImageReadFailure::kNotFound, dir.path());
}

TEST(ImageIo, TypedWriteFailures) {
  ScopedTempDir dir;
  std::string error;
  EXPECT_EQ(WriteImage(dir / "a.jpg", Ramp(4, 4, 8), {}, &error),
            ImageWriteFailure::kUnsupportedFormat);
  EXPECT_EQ(WriteImage(dir / "a.png", GreyImage{}, {}, &error), ImageWriteFailure::kInvalidImage);
  ImageWriteOptions twelve;
  twelve.bits = 12;
  EXPECT_EQ(WriteImage(dir / "a.png", Ramp(4, 4, 8), twelve, &error),
            ImageWriteFailure::kInvalidImage);
  EXPECT_EQ(WriteImage("/nonexistent-capfit-dir/a.png", Ramp(4, 4, 8), {}, &error),
            ImageWriteFailure::kIo);
  EXPECT_NE(error.find("/nonexistent-capfit-dir"), std::string::npos) << error;
  EXPECT_EQ(WriteVideo(dir / "v.avi", {Ramp(4, 4, 8), Ramp(4, 6, 8)}, {}, &error),
            ImageWriteFailure::kInvalidImage);
  EXPECT_EQ(WriteVideo(dir / "v.mp4", {Ramp(4, 4, 8)}, {}, &error),
            ImageWriteFailure::kUnsupportedFormat);
  EXPECT_EQ(WriteVideo("/nonexistent-capfit-dir/v.avi", {Ramp(4, 4, 8)}, {}, &error),
            ImageWriteFailure::kIo);
}

}  // namespace
}  // namespace capfit
