// Reading an atlas file (capfit atlas build; the layout is that of a sweep file plus the atlas's
// part, data/sweep_io.h) into the grid of curves that inverse/atlas.h interpolates.
#ifndef CAPFIT_DATA_ATLAS_IO_H_
#define CAPFIT_DATA_ATLAS_IO_H_

#include <string>

#include "inverse/atlas.h"

namespace capfit {

// path is an atlas's sweep.h5, or the folder that holds it. False, with *error naming the file
// and why, when it is not an atlas, only one shard of one (merge the shards first: capfit
// merge), or its rows do not fill its grid.
bool ReadAtlas(const std::string& path, Atlas* atlas, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_ATLAS_IO_H_
