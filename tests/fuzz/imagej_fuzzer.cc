// libFuzzer target: the reader as a manifest calls it by default (format auto), the route of
// ImageJ/Fiji exports: detection, then XY coordinates and measurement tables whose X and Y columns
// are found by name among Label, Area, Mean, ... (the dictionary imagej.dict holds those names).
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  capfit::fuzz::CheckProfile(data, size, capfit::ProfileFormat::kAuto);
  return 0;
}
