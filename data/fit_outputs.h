// The aggregate files of a fit batch, written together: results.json, results.csv,
// results-best.csv, results.h5 (data/fit_io.h) and report.html (data/fit_report.h), each
// atomically. Called by the batch after each finished capsule and by the merge of a sharded fit,
// so that both write the same files.
#ifndef CAPFIT_DATA_FIT_OUTPUTS_H_
#define CAPFIT_DATA_FIT_OUTPUTS_H_

#include <string>
#include <vector>

#include "data/fit_io.h"

namespace capfit {

// Writes every aggregate file into directory (which must exist), in the order above; false with
// *error naming the first file that could not be written (the files after it are not written).
bool WriteFitOutputs(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                     const FitOptions& options, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_FIT_OUTPUTS_H_
