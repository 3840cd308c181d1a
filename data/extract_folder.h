// The capsule folder capfit extract writes (docs/images.md, docs/formats.md): per accepted frame
// a profile file frameNNN.csv (NNN the frame's place among the inputs, from 1) with the outline
// in pixels of the tube frame (data/tube_walls.h: the image rotated by minus the tube's tilt
// about the axis point at the image's centre column, so the axis is horizontal), and a
// capsule.toml with units px, the pixel size, the tube's R and axis in px, image y down, the
// flow direction, the pooled edge noise as sigma, and every profile's flow condition (eps, or
// the flow rate Q with the viscosity mu). Quantities keep the unit they were given in; the
// manifest's own parser (data/manifest.h) checks the text before anything is written, so a
// folder is written only when capfit import will read it. Every file is written atomically.
#ifndef CAPFIT_DATA_EXTRACT_FOLDER_H_
#define CAPFIT_DATA_EXTRACT_FOLDER_H_

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "data/extract.h"

namespace capfit {

// A dimensional value as the user gave it: NaN when not given.
struct ExtractQuantity {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;
  bool Given() const { return !std::isnan(value); }
};

struct ExtractFolderOptions {
  std::string out;             // the capsule folder, created if missing
  std::string id;              // default: the folder's name
  std::string source;          // default: the frames' names
  ExtractQuantity pixel_size;  // length of a pixel (nm, um, mm, m)
  ExtractQuantity flow_rate;   // Q (m3/s, uL/min, ...; docs/formats.md)
  ExtractQuantity viscosity;   // mu (Pa s, mPa s, cP)
  double eps = std::numeric_limits<double>::quiet_NaN();
  int flow_direction = 0;  // +1 (+x) or -1 (-x); 0: the capsule's motion, else +x
};

enum class ExtractWriteStatus { kOk, kInvalidOptions, kIoError };
const char* ToString(ExtractWriteStatus status);  // "ok", "invalid_options", "io_error"

struct ExtractWriteResult {
  ExtractWriteStatus status = ExtractWriteStatus::kOk;
  std::string message;             // every problem, one per line; empty when ok
  std::vector<std::string> files;  // written, the manifest last
  bool ok() const { return status == ExtractWriteStatus::kOk; }
};

// The manifest for `result` whose accepted frames are written as `files` (one per frame).
std::string ExtractManifestText(const ExtractResult& result, const ExtractFolderOptions& options,
                                const std::vector<std::string>& files);

// The options checked by the manifest's rules on a placeholder extraction, before any frame is
// read (a unit misspelt, no flow condition, Q without the pixel size).
ExtractWriteResult CheckExtractFolderOptions(const ExtractFolderOptions& options);

// Writes the folder of an extraction that succeeded.
ExtractWriteResult WriteExtractedCapsule(const ExtractResult& result,
                                         const ExtractFolderOptions& options);

}  // namespace capfit

#endif  // CAPFIT_DATA_EXTRACT_FOLDER_H_
