// The capsule-folder manifest (capsule.toml): what the digitised profiles of one capsule are in
// file units — the length unit and pixel size, the tube (radius and axis, or the two walls), the
// image orientation and flow direction — and, per profile file, its format, whether it is a full
// or half outline, and its flow condition (eps; or Ca with K_s/G_s; or flow rate and viscosity).
// The readers stay unit-free; this is where file units meet the model's tube radii. Every error
// names the manifest, the key (profile[2].eps, counted from 1) and its line. The schema is in
// docs/formats.md.
#ifndef CAPFIT_DATA_MANIFEST_H_
#define CAPFIT_DATA_MANIFEST_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "data/profile_reader.h"

namespace capfit {

inline constexpr const char* kManifestName = "capsule.toml";
inline constexpr std::uintmax_t kMaxManifestBytes = 1 << 20;  // larger ones are refused unread

enum class LengthUnit { kPixel, kMicrometre, kMillimetre, kTubeRadius };
const char* ToString(LengthUnit unit);  // "px", "um", "mm", "R"

enum class Outline { kFull, kHalf };    // the whole contour, or one side of the axis
const char* ToString(Outline outline);  // "full", "half"

enum class FlowCondition { kEps, kCa, kFlowRate };
const char* ToString(FlowCondition condition);  // "eps", "Ca", "Q"

// A dimensional input as written, and its value in SI units; NaN when not given.
struct Quantity {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;
  double si = std::numeric_limits<double>::quiet_NaN();
  bool Given() const { return !std::isnan(value); }
};

struct ProfileEntry {
  std::string file;  // as written in the manifest, relative to its folder
  std::string path;  // the folder joined with `file`
  ProfileFormat format = ProfileFormat::kAuto;
  Outline outline = Outline::kFull;
  double eps = std::numeric_limits<double>::quiet_NaN();  // mu V / G_s
  double Ca = std::numeric_limits<double>::quiet_NaN();   // needs the capsule's Ks_over_Gs
  Quantity Q;    // flow rate, si in m^3/s (with mu: G_s becomes a fit parameter)
  Quantity mu;   // suspending-fluid viscosity, si in Pa s
  int line = 0;  // of the [[profile]] header in the manifest
  // The conditions given; a valid entry has exactly one (Q and mu count as one, kFlowRate).
  std::vector<FlowCondition> FlowConditions() const;
};

struct CapsuleManifest {
  std::string file;  // the manifest's path
  std::string id, source;
  LengthUnit units = LengthUnit::kPixel;
  Quantity pixel_size;       // length per pixel, si in m; only with units = px, optional
  bool image_y_down = true;  // y grows downwards (image rows); default true for px only
  double R = std::numeric_limits<double>::quiet_NaN();     // tube radius, file units
  double axis = std::numeric_limits<double>::quiet_NaN();  // y of the tube axis, file units
  std::array<double, 2> wall_y{std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::quiet_NaN()};  // when given
  int flow_direction = +1;                                       // +1: the flow goes towards +x
  double Ks_over_Gs = std::numeric_limits<double>::quiet_NaN();  // optional
  double a = std::numeric_limits<double>::quiet_NaN();           // known capsule radius, file units
  double sigma = std::numeric_limits<double>::quiet_NaN();       // digitisation error, file units
  std::vector<ProfileEntry> profiles;

  // The tube radius in metres; NaN when the file units are not physical (R, or px without size).
  double RadiusInMetres() const;
  // The cross-field rules (one flow condition per profile, Ca needs Ks_over_Gs, ...); profile
  // files are not looked at.
  bool IsValid(std::string* error) const;
};

struct ManifestResult {
  bool ok = false;
  std::vector<ReadError> errors;  // every problem found, in manifest order
  CapsuleManifest manifest;       // as far as it could be read
};

// `file` names the manifest in errors; profile files are looked for next to it.
ManifestResult ParseManifest(std::string_view text, const std::string& file);
ManifestResult LoadManifest(const std::string& file);

// A capsule folder: its manifest and every profile it lists, read with the format it names.
struct CapsuleFolder {
  bool ok = false;
  std::vector<ReadError> errors;  // the manifest's, then one per profile file that failed
  CapsuleManifest manifest;
  std::vector<ProfileReadResult> profiles;  // parallel to manifest.profiles; !ok when not read
};

CapsuleFolder LoadCapsuleFolder(const std::string& folder);

}  // namespace capfit

#endif  // CAPFIT_DATA_MANIFEST_H_
