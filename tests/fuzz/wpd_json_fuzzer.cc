// libFuzzer target: the WebPlotDigitizer project JSON reader with the format forced
// (datasetColl, or wpd.dataSeries of version 3).
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  capfit::fuzz::CheckProfile(data, size, capfit::ProfileFormat::kWpdJson);
  return 0;
}
