// libFuzzer target: the WebPlotDigitizer "export all datasets" CSV reader with the format
// forced: the dataset-name and X,Y rows, column pairs, the padding of shorter datasets.
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  capfit::fuzz::CheckProfile(data, size, capfit::ProfileFormat::kWpdCsv);
  return 0;
}
