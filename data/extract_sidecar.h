// The sidecar file of capfit extract (docs/images.md): a small TOML file recorded with a video,
// giving what the images cannot say: the pixel size, the flow and, optionally, the capsule's id,
// a source note and the flow direction. Its keys are the manifest's (docs/formats.md), at the
// top level: id, source, pixel_size, flow_direction, and the flow condition of every frame, eps
// or Q with mu. A quantity is { value = <number>, unit = "<unit>" } as in the manifest, or a bare
// number in SI units (m, m3/s, Pa s). Unknown keys are errors, as in the manifest; units are
// checked when the manifest is (data/extract_folder.h).
#ifndef CAPFIT_DATA_EXTRACT_SIDECAR_H_
#define CAPFIT_DATA_EXTRACT_SIDECAR_H_

#include <string>

#include "data/extract_folder.h"

namespace capfit {

enum class SidecarStatus { kOk, kIoError, kInvalid };

struct SidecarResult {
  SidecarStatus status = SidecarStatus::kOk;
  std::string message;  // "file:line: key: what was expected", one per line; empty when ok
  bool ok() const { return status == SidecarStatus::kOk; }
};

// Sets the fields of *options that `path` gives; the others are left as they are.
SidecarResult ReadExtractSidecar(const std::string& path, ExtractFolderOptions* options);

}  // namespace capfit

#endif  // CAPFIT_DATA_EXTRACT_SIDECAR_H_
