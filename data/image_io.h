// Image and video files as GreyImage frames (needs OpenCV: built only with CAPFIT_WITH_OPENCV).
// ReadFrames reads PNG, TIFF and BMP files (8 or 16 bit, grey or colour; colour is averaged to
// grey with equal weights) and videos OpenCV's videoio opens (AVI, MP4: every frame, each as an
// 8-bit grey image). A failure is typed where it happens and its message names the file (and the
// frame) and what was expected; no input, however corrupt, throws or crashes (OpenCV's exceptions
// are caught). WriteImage writes PNG or TIFF at 8 or 16 bit, WriteVideo an MJPG AVI; both write
// to a temporary file in the destination's folder and rename it, so a reader never sees half a
// file.
#ifndef CAPFIT_DATA_IMAGE_IO_H_
#define CAPFIT_DATA_IMAGE_IO_H_

#include <string>
#include <vector>

#include "data/image.h"

namespace capfit {

enum class ImageReadFailure {
  kNone,
  kNoInput,     // no path given
  kNotFound,    // the file does not exist (or is not a regular file)
  kEmpty,       // the file has no bytes, or decodes to an image with no pixels
  kCorrupt,     // neither an image OpenCV decodes nor a video it opens (truncated, garbage)
  kBitDepth,    // an image that is not 8 or 16 bit unsigned (e.g. 32-bit float TIFF)
  kNoFrames,    // a video that opens but yields no frame
  kMixedSizes,  // the frames (over all files) are not all of one size
  kTooLarge,    // more than 2^28 pixels in all, or out of memory
};
const char* ToString(ImageReadFailure failure);  // "none", "no_input", "not_found", ...

struct FrameReadResult {
  std::vector<GreyImage> frames;   // in the order of the paths, a video's frames in order
  std::vector<std::string> names;  // per frame: the file's name ("a.png"), or "run.avi#12" for
                                   // a video's frame 12 (counted from 0)
  ImageReadFailure failure = ImageReadFailure::kNone;
  std::string message;  // empty when failure is kNone; else names the file (and frame)

  bool ok() const { return failure == ImageReadFailure::kNone; }
};

// Reads every path in order: a path whose extension is .png, .tif, .tiff, .bmp (any case) is one
// image; any other path is tried as an image first and then as a video. Stops at the first
// failure (frames read before it are kept, for the message's context only).
FrameReadResult ReadFrames(const std::vector<std::string>& paths);

enum class ImageWriteFailure { kNone, kInvalidImage, kUnsupportedFormat, kEncode, kIo };
const char* ToString(ImageWriteFailure failure);

struct ImageWriteOptions {
  int bits = 0;  // 8 or 16; 0: the image's own `bits`
};

// PNG (.png) or TIFF (.tif, .tiff), by the extension; values are clamped to [0, 1] and rounded
// to the nearest level (255 or 65535 full scale). Returns kNone on success, else sets *error.
ImageWriteFailure WriteImage(const std::string& path, const GreyImage& image,
                             const ImageWriteOptions& options, std::string* error);

struct VideoWriteOptions {
  double fps = 25.0;
  // MJPG in an AVI container: written by OpenCV's own encoder (no ffmpeg needed). Its JPEG
  // quality in [1, 100]; at 100 a decoded frame is within a few grey levels of the written one.
  int quality = 100;

  bool IsValid(std::string* error) const;
};

// Writes `frames` (all of one size, 8-bit levels) as an MJPG AVI to `path` (extension .avi).
ImageWriteFailure WriteVideo(const std::string& path, const std::vector<GreyImage>& frames,
                             const VideoWriteOptions& options, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_IMAGE_IO_H_
