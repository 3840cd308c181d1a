// Atomic file output: the content goes to a temporary file in the destination's directory, which
// is flushed and renamed over the destination. A reader (or a rerun after an interruption) sees
// either the old file or the complete new one, never a partial write.
#ifndef CAPFIT_DATA_ATOMIC_FILE_H_
#define CAPFIT_DATA_ATOMIC_FILE_H_

#include <string>

namespace capfit {

// Returns false and sets *error (naming the path) on failure; nothing is left behind then.
bool WriteFileAtomically(const std::string& path, const std::string& content, std::string* error);

// Removes the temporary files a killed process left in `directory` (not recursive): the names
// WriteFileAtomically (<name>.tmp.XXXXXX) and WriteHdf5Atomically (<name>.tmp) write. Only for a
// directory no other process is writing into; returns how many were removed.
int RemoveStaleTemporaries(const std::string& directory);

}  // namespace capfit

#endif  // CAPFIT_DATA_ATOMIC_FILE_H_
