// What the extraction kernels' .cc files (tube_walls, outline_extract, steady_check) share: the
// median of a sample, their robust noise level's centre (1.4826 MAD), and printf-style numbers
// in their messages.
#ifndef CAPFIT_DATA_EXTRACT_UTIL_H_
#define CAPFIT_DATA_EXTRACT_UTIL_H_

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace capfit {
namespace extract_internal {

// The upper median of a non-empty sample (taken by value: it is partially sorted).
inline double Median(std::vector<double> v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

// `format` with up to four numbers (%f, %g, %.0f for counts).
inline std::string Format(const char* format, double a, double b = 0, double c = 0,
                          double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a, b, c, d);
  return buffer;
}

}  // namespace extract_internal
}  // namespace capfit

#endif  // CAPFIT_DATA_EXTRACT_UTIL_H_
