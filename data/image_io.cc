#include "data/image_io.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "data/atomic_file.h"

namespace capfit {
namespace {

namespace fs = std::filesystem;

// Frames beyond 2^28 pixels in all (1 GiB of floats) are refused rather than risk the memory.
constexpr double kMaxTotalPixels = 268435456.0;

std::string Extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

bool IsImageExtension(const std::string& e) {
  for (const char* known : {".png", ".tif", ".tiff", ".bmp", ".jpg", ".jpeg", ".pgm", ".ppm"})
    if (e == known) return true;
  return false;
}

const char* DepthName(int depth) {
  switch (depth) {
    case CV_8S:
      return "8-bit signed";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
  }
  return "unsupported";
}

// A decoded 8- or 16-bit matrix (1, 3 or 4 channels; alpha ignored) as grey in [0, 1].
bool ToGrey(const cv::Mat& m, GreyImage* out, ImageReadFailure* failure, std::string* why) {
  if (m.depth() != CV_8U && m.depth() != CV_16U) {
    *failure = ImageReadFailure::kBitDepth;
    *why = std::string(DepthName(m.depth())) + " samples; expected 8 or 16 bit unsigned";
    return false;
  }
  const int channels = m.channels();
  if (channels != 1 && channels != 3 && channels != 4) {
    *failure = ImageReadFailure::kCorrupt;
    *why = std::to_string(channels) + " channels; expected grey (1) or colour (3 or 4)";
    return false;
  }
  if (m.rows < 1 || m.cols < 1) {
    *failure = ImageReadFailure::kEmpty;
    *why = "an image with no pixels";
    return false;
  }
  const bool wide = m.depth() == CV_16U;
  const double scale = 1.0 / ((wide ? 65535.0 : 255.0) * std::min(channels, 3));
  out->bits = wide ? 16 : 8;
  out->value.resize(m.rows, m.cols);
  for (int i = 0; i < m.rows; ++i) {
    const unsigned char* row8 = m.ptr<unsigned char>(i);
    const unsigned short* row16 = m.ptr<unsigned short>(i);
    for (int j = 0; j < m.cols; ++j) {
      double sum = 0;  // colour: the mean of B, G and R, equal weights
      for (int c = 0; c < std::min(channels, 3); ++c)
        sum += wide ? row16[j * channels + c] : row8[j * channels + c];
      out->value(i, j) = static_cast<float>(sum * scale);
    }
  }
  return true;
}

class Reader {
 public:
  explicit Reader(FrameReadResult* result) : r_(result) {}

  bool Fail(ImageReadFailure failure, const std::string& message) {
    r_->failure = failure;
    r_->message = message;
    return false;
  }

  bool Add(GreyImage image, const std::string& name, const std::string& path) {
    if (!r_->frames.empty() &&
        (image.rows() != r_->frames[0].rows() || image.cols() != r_->frames[0].cols()))
      return Fail(ImageReadFailure::kMixedSizes, name + " (" + path + "): " + Size(image) +
                                                     "; expected " + Size(r_->frames[0]) + " as " +
                                                     r_->names[0]);
    pixels_ += static_cast<double>(image.rows()) * image.cols();
    if (pixels_ > kMaxTotalPixels)
      return Fail(ImageReadFailure::kTooLarge,
                  name + " (" + path + "): the frames exceed 2^28 pixels in all");
    r_->frames.push_back(std::move(image));
    r_->names.push_back(name);
    return true;
  }

  bool ReadImage(const std::string& path, const std::string& name, bool video_next) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Fail(ImageReadFailure::kNotFound, path + ": cannot be opened for reading");
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                           std::istreambuf_iterator<char>());
    cv::Mat m;
    try {
      m = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
      m.release();  // a decoder's error: corrupt, unless a video reader opens it below
    }
    if (m.empty()) {
      if (video_next) return ReadVideo(path, name);
      return Fail(ImageReadFailure::kCorrupt,
                  path +
                      ": not a decodable image (truncated or corrupt); expected PNG, TIFF or "
                      "BMP, 8 or 16 bit");
    }
    GreyImage image;
    ImageReadFailure failure = ImageReadFailure::kNone;
    std::string why;
    if (!ToGrey(m, &image, &failure, &why)) return Fail(failure, path + ": " + why);
    return Add(std::move(image), name, path);
  }

  bool ReadVideo(const std::string& path, const std::string& name) {
    // FFmpeg (the container formats Debian's OpenCV reads files with), then OpenCV's own MJPEG
    // AVI reader; not CAP_ANY, whose GStreamer and image-sequence backends print errors on any
    // file they cannot take and, scanning GStreamer's plugins, leak (LeakSanitizer).
    cv::VideoCapture capture;
    if ((!capture.open(path, cv::CAP_FFMPEG) || !capture.isOpened()) &&
        (!capture.open(path, cv::CAP_OPENCV_MJPEG) || !capture.isOpened()))
      return Fail(ImageReadFailure::kCorrupt,
                  path +
                      ": neither an image nor a video OpenCV opens; expected PNG, TIFF, BMP "
                      "or a video (AVI, MP4)");
    cv::Mat frame;
    int index = 0;
    while (capture.read(frame) && !frame.empty()) {
      const std::string frame_name = name + "#" + std::to_string(index);
      GreyImage image;
      ImageReadFailure failure = ImageReadFailure::kNone;
      std::string why;
      if (!ToGrey(frame, &image, &failure, &why))
        return Fail(failure, path + " frame " + std::to_string(index) + ": " + why);
      if (!Add(std::move(image), frame_name, path)) return false;
      ++index;
    }
    if (index == 0)
      return Fail(ImageReadFailure::kNoFrames,
                  path + ": a video with no frames; expected at least one");
    return true;
  }

 private:
  static std::string Size(const GreyImage& g) {
    return std::to_string(g.cols()) + " x " + std::to_string(g.rows()) + " px";
  }

  FrameReadResult* r_;
  double pixels_ = 0;
};

// 8- or 16-bit levels of a GreyImage, clamped and rounded to the nearest.
cv::Mat ToMat(const GreyImage& image, int bits) {
  const double full = bits == 16 ? 65535.0 : 255.0;
  cv::Mat m(image.rows(), image.cols(), bits == 16 ? CV_16UC1 : CV_8UC1);
  for (int i = 0; i < image.rows(); ++i)
    for (int j = 0; j < image.cols(); ++j) {
      const double v =
          std::round(std::clamp(static_cast<double>(image.value(i, j)), 0.0, 1.0) * full);
      if (bits == 16)
        m.at<unsigned short>(i, j) = static_cast<unsigned short>(v);
      else
        m.at<unsigned char>(i, j) = static_cast<unsigned char>(v);
    }
  return m;
}

ImageWriteFailure WriteFail(ImageWriteFailure failure, std::string* error, const std::string& t) {
  if (error) *error = t;
  return failure;
}

bool ValidImage(const GreyImage& image) {
  return image.rows() > 0 && image.cols() > 0 && image.value.allFinite();
}

}  // namespace

const char* ToString(ImageReadFailure failure) {
  switch (failure) {
    case ImageReadFailure::kNone:
      return "none";
    case ImageReadFailure::kNoInput:
      return "no_input";
    case ImageReadFailure::kNotFound:
      return "not_found";
    case ImageReadFailure::kEmpty:
      return "empty";
    case ImageReadFailure::kCorrupt:
      return "corrupt";
    case ImageReadFailure::kBitDepth:
      return "bit_depth";
    case ImageReadFailure::kNoFrames:
      return "no_frames";
    case ImageReadFailure::kMixedSizes:
      return "mixed_sizes";
    case ImageReadFailure::kTooLarge:
      return "too_large";
  }
  return "corrupt";
}

const char* ToString(ImageWriteFailure failure) {
  switch (failure) {
    case ImageWriteFailure::kNone:
      return "none";
    case ImageWriteFailure::kInvalidImage:
      return "invalid_image";
    case ImageWriteFailure::kUnsupportedFormat:
      return "unsupported_format";
    case ImageWriteFailure::kEncode:
      return "encode";
    case ImageWriteFailure::kIo:
      return "io";
  }
  return "io";
}

FrameReadResult ReadFrames(const std::vector<std::string>& paths) {
  FrameReadResult result;
  Reader reader(&result);
  if (paths.empty()) {
    reader.Fail(ImageReadFailure::kNoInput, "no image or video file given");
    return result;
  }
  try {
    for (const std::string& path : paths) {
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        reader.Fail(ImageReadFailure::kNotFound,
                    path + ": no such file; expected an image (PNG, TIFF, BMP) or a video");
        return result;
      }
      if (fs::file_size(path, ec) == 0 || ec) {
        reader.Fail(ImageReadFailure::kEmpty, path + ": an empty file (0 bytes)");
        return result;
      }
      const std::string name = fs::path(path).filename().string();
      const bool ok = IsImageExtension(Extension(path)) ? reader.ReadImage(path, name, false)
                                                        : reader.ReadImage(path, name, true);
      if (!ok) return result;
    }
  } catch (const cv::Exception& e) {
    reader.Fail(ImageReadFailure::kCorrupt, std::string("OpenCV: ") + e.what());
  } catch (const std::bad_alloc&) {
    reader.Fail(ImageReadFailure::kTooLarge, "out of memory reading the frames");
  }
  return result;
}

ImageWriteFailure WriteImage(const std::string& path, const GreyImage& image,
                             const ImageWriteOptions& options, std::string* error) {
  const int bits = options.bits == 0 ? image.bits : options.bits;
  if (bits != 8 && bits != 16)
    return WriteFail(ImageWriteFailure::kInvalidImage, error,
                     path + ": bits " + std::to_string(bits) + "; expected 8 or 16");
  if (!ValidImage(image))
    return WriteFail(ImageWriteFailure::kInvalidImage, error,
                     path + ": an image with no pixels or non-finite values");
  const std::string e = Extension(path);
  if (e != ".png" && e != ".tif" && e != ".tiff")
    return WriteFail(ImageWriteFailure::kUnsupportedFormat, error,
                     path + ": expected the extension .png, .tif or .tiff");
  std::vector<unsigned char> bytes;
  try {
    if (!cv::imencode(e, ToMat(image, bits), bytes) || bytes.empty())
      return WriteFail(ImageWriteFailure::kEncode, error, path + ": OpenCV could not encode it");
  } catch (const cv::Exception& x) {
    return WriteFail(ImageWriteFailure::kEncode, error, path + ": OpenCV: " + x.what());
  }
  std::string io_error;
  if (!WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()), &io_error))
    return WriteFail(ImageWriteFailure::kIo, error, io_error);
  return ImageWriteFailure::kNone;
}

bool VideoWriteOptions::IsValid(std::string* error) const {
  if (!(fps > 0) || fps > 1000) {
    if (error) *error = "VideoWriteOptions: fps: expected (0, 1000] frames per second";
    return false;
  }
  if (quality < 1 || quality > 100) {
    if (error) *error = "VideoWriteOptions: quality: expected 1 to 100";
    return false;
  }
  return true;
}

ImageWriteFailure WriteVideo(const std::string& path, const std::vector<GreyImage>& frames,
                             const VideoWriteOptions& options, std::string* error) {
  std::string why;
  if (!options.IsValid(&why)) return WriteFail(ImageWriteFailure::kInvalidImage, error, why);
  if (Extension(path) != ".avi")
    return WriteFail(ImageWriteFailure::kUnsupportedFormat, error,
                     path + ": expected the extension .avi (MJPG)");
  if (frames.empty())
    return WriteFail(ImageWriteFailure::kInvalidImage, error, path + ": no frames to write");
  for (const GreyImage& f : frames)
    if (!ValidImage(f) || f.rows() != frames[0].rows() || f.cols() != frames[0].cols())
      return WriteFail(ImageWriteFailure::kInvalidImage, error,
                       path + ": expected frames of one size, with finite values");
  // A temporary next to the destination, renamed over it once complete (the .avi suffix is kept
  // for OpenCV, which picks the container by the name).
  std::string temporary = path + ".tmp.XXXXXX.avi";
  const int fd = mkstemps(temporary.data(), 4);
  if (fd < 0)
    return WriteFail(ImageWriteFailure::kIo, error, path + ": cannot create a temporary file");
  close(fd);
  const auto fail = [&](ImageWriteFailure failure, const std::string& text) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return WriteFail(failure, error, text);
  };
  try {
    // Colour frames of three equal channels: OpenCV 4.6's MJPG encoder writes grey frames
    // (isColor false) that no decoder reads back, and can fail an assertion on them.
    cv::VideoWriter writer(temporary, cv::CAP_OPENCV_MJPEG,
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), options.fps,
                           cv::Size(frames[0].cols(), frames[0].rows()), true);
    if (!writer.isOpened())
      return fail(ImageWriteFailure::kEncode, path + ": OpenCV's MJPG writer did not open");
    writer.set(cv::VIDEOWRITER_PROP_QUALITY, options.quality);
    for (const GreyImage& f : frames) {
      const cv::Mat grey = ToMat(f, 8);
      cv::Mat colour;
      cv::merge(std::vector<cv::Mat>{grey, grey, grey}, colour);
      writer.write(colour);
    }
    writer.release();
  } catch (const cv::Exception& x) {
    return fail(ImageWriteFailure::kEncode, path + ": OpenCV: " + x.what());
  }
  std::error_code ec;
  ::chmod(temporary.c_str(), 0644);  // mkstemps made it private; as WriteFileAtomically's files
  fs::rename(temporary, path, ec);
  if (ec) return fail(ImageWriteFailure::kIo, path + ": cannot be written: " + ec.message());
  return ImageWriteFailure::kNone;
}

}  // namespace capfit
