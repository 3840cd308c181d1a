// What every reader promises for any bytes, checked by the fuzz targets beyond what the
// sanitizers watch (memory errors, leaks, undefined behaviour): no exception escapes, and the
// result is either an error that names the file, a line inside it (or none) and what was
// expected, or contours of finite points, at least min_points each, with one source line per
// point. A broken promise aborts, which libFuzzer reports as a crash with the input saved.
#ifndef CAPFIT_TESTS_FUZZ_FUZZ_CHECK_H_
#define CAPFIT_TESTS_FUZZ_FUZZ_CHECK_H_

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "data/profile_reader.h"

#define CAPFIT_FUZZ_REQUIRE(condition)                                                     \
  do {                                                                                     \
    if (!(condition)) {                                                                    \
      std::fprintf(stderr, "%s:%d: broken promise: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (false)

namespace capfit::fuzz {

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The largest line number the text can have (every LF and every CR may end a line).
inline int LineCount(std::string_view text) {
  return 1 + static_cast<int>(std::count_if(text.begin(), text.end(),
                                            [](char c) { return c == '\n' || c == '\r'; }));
}

// A parse of bytes in memory has no I/O error, except where the text names a file that does not
// exist (a manifest's profile file: an I/O error by design, docs/formats.md).
inline void CheckError(const ReadError& error, const std::string& file, std::string_view text,
                       bool may_name_missing_files = false) {
  CAPFIT_FUZZ_REQUIRE(error.file == file);
  CAPFIT_FUZZ_REQUIRE(!error.what.empty());
  CAPFIT_FUZZ_REQUIRE(error.line >= 0 && error.line <= LineCount(text));
  CAPFIT_FUZZ_REQUIRE(!error.io || may_name_missing_files);
}

// Parses the bytes as a profile file in `format` and checks the result.
inline void CheckProfile(const std::uint8_t* data, std::size_t size, ProfileFormat format) {
  const std::string_view text = AsText(data, size);
  const std::string file = "fuzz.csv";
  ProfileReadOptions options;
  options.format = format;
  const ProfileReadResult r = ParseProfile(text, file, options);
  if (!r.ok) {
    CheckError(r.error, file, text);
    CAPFIT_FUZZ_REQUIRE(r.contours.empty());
    return;
  }
  CAPFIT_FUZZ_REQUIRE(format == ProfileFormat::kAuto ? r.format != ProfileFormat::kAuto
                                                     : r.format == format);
  CAPFIT_FUZZ_REQUIRE(!r.layout.empty());
  CAPFIT_FUZZ_REQUIRE(!r.contours.empty());
  for (const RawContour& c : r.contours) {
    CAPFIT_FUZZ_REQUIRE(c.points.cols() >= options.min_points);
    CAPFIT_FUZZ_REQUIRE(static_cast<Eigen::Index>(c.lines.size()) == c.points.cols());
    CAPFIT_FUZZ_REQUIRE(c.points.allFinite());
    for (int line : c.lines) CAPFIT_FUZZ_REQUIRE(line >= 0 && line <= LineCount(text));
  }
}

}  // namespace capfit::fuzz

#endif  // CAPFIT_TESTS_FUZZ_FUZZ_CHECK_H_
