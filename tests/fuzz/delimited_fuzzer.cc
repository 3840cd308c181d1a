// libFuzzer target: the delimited-text reader with the format forced (a manifest's
// format = "delimited"): separators, decimal comma, header rows naming X and Y, index columns.
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  capfit::fuzz::CheckProfile(data, size, capfit::ProfileFormat::kDelimited);
  return 0;
}
