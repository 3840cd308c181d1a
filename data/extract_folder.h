// The capsule folder capfit extract writes (docs/images.md, docs/formats.md): per accepted frame
// a profile file frameNNN.csv (NNN the frame's place among the inputs, from 1) with the outline
// in pixels of the tube frame (data/tube_walls.h: the image rotated by minus the tube's tilt
// about the axis point at the image's centre column, so the axis is horizontal), and a
// capsule.toml with units px, the pixel size, the tube's R and axis in px, image y down, the
// flow direction, the pooled edge noise as sigma, and every profile's flow condition (eps, or
// the flow rate Q with the viscosity mu). Quantities keep the unit they were given in; the
// manifest's own parser (data/manifest.h) checks the text before anything is written, so a
// folder is written only when capfit import will read it. Every file is written atomically.
//
// Without `append`, an existing folder is written over: capsule.toml and the frameNNN.csv files
// of this run are replaced, any other file (a previous run's frame007.csv) is left as it is and
// unlisted. With `append`, the run's frames become more profiles of the capsule folder already
// there (AppendExtractedCapsule below).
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
  // Add the frames to the capsule folder `out` as more profiles (a folder without capsule.toml
  // is written as new). The folder keeps its id and source.
  bool append = false;
  // How far the run's tube may be from the folder's: R and axis (px, tube frame), tilt (rad;
  // 1e-4 rad moves a point 340 px from the centre column by 0.034 px).
  double append_tube_tolerance_px = 0.05;
  double append_tilt_tolerance_rad = 1e-4;
  bool IsValid(std::string* error) const;
};

// kNotAppendable: the folder's capsule.toml is invalid, or not one capfit extract wrote;
// kMismatch: the run is not of the folder's camera and tube (units, pixel size, tube, flow
// direction); the folder is left unchanged in both.
enum class ExtractWriteStatus { kOk, kInvalidOptions, kIoError, kNotAppendable, kMismatch };
// "ok", "invalid_options", "io_error", "not_appendable", "mismatch"
const char* ToString(ExtractWriteStatus status);

struct ExtractWriteResult {
  ExtractWriteStatus status = ExtractWriteStatus::kOk;
  std::string message;             // every problem, one per line; empty when ok
  std::vector<std::string> files;  // written, the manifest last
  bool appended = false;           // to a folder there (else a folder written as new)
  bool ok() const { return status == ExtractWriteStatus::kOk; }
};

// The manifest for `result` whose accepted frames are written as `files` (one per frame).
std::string ExtractManifestText(const ExtractResult& result, const ExtractFolderOptions& options,
                                const std::vector<std::string>& files);

// The options checked by the manifest's rules on a placeholder extraction, before any frame is
// read (a unit misspelt, no flow condition, Q without the pixel size).
ExtractWriteResult CheckExtractFolderOptions(const ExtractFolderOptions& options);

// Writes the folder of an extraction that succeeded; with options.append, AppendExtractedCapsule.
ExtractWriteResult WriteExtractedCapsule(const ExtractResult& result,
                                         const ExtractFolderOptions& options);

// Adds the run's accepted frames to the capsule folder options.out as more [[profile]] entries,
// each with this run's flow condition. The folder's capsule.toml must be valid, in px, with the
// pixel size of the run (a run without one takes the folder's), its flow direction (a run whose
// capsule did not move takes the folder's), and its tube: R and axis within
// append_tube_tolerance_px of the run's, the tilt (from the header of the folder's first profile
// file, as capfit extract writes it) within append_tilt_tolerance_rad. The new files are
// runK-frameNNN.csv, K the first run number (from 2) no file of the folder starts with; sigma
// becomes the root mean square of the profiles' sigmas, the folder's counted once per profile it
// had. Every check is made before anything is written; the profile files are written atomically
// first and capsule.toml last (atomically), so an interrupted append leaves the manifest as it
// was (the new files it wrote unlisted, removed when the failure is an error seen here).
ExtractWriteResult AppendExtractedCapsule(const ExtractResult& result,
                                          const ExtractFolderOptions& options);

}  // namespace capfit

#endif  // CAPFIT_DATA_EXTRACT_FOLDER_H_
