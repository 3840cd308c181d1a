#include "data/version.h"

namespace capfit {

// CAPFIT_VERSION comes from data/CMakeLists.txt; only this file needs to be rebuilt when it moves.
const char* ToolVersion() { return CAPFIT_VERSION; }

}  // namespace capfit
