// capfit's version (the CMake project version), stated in every fit output file so that a result
// can be traced to the code that produced it.
#ifndef CAPFIT_DATA_VERSION_H_
#define CAPFIT_DATA_VERSION_H_

namespace capfit {

inline constexpr const char* kToolName = "capfit";
const char* ToolVersion();  // e.g. "0.1.0"

}  // namespace capfit

#endif  // CAPFIT_DATA_VERSION_H_
