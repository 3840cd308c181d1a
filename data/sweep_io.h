// Output of parameter sweeps (capfit sweep): one row per solved point with its parameters,
// status and descriptors, as CSV and as HDF5 (with the steady profiles), written atomically.
//
// HDF5 layout (readable with h5py): root attributes `units` and `created_by` (UTF-8
// variable-length strings); datasets `parameters` (rows x [Ks_over_Gs, alpha, size, eps, bending],
// attribute `columns`), `law` (UTF-8 strings), `status` (UTF-8 strings), `descriptors`
// (rows x [Lx, Ly, Lfr, Lm, Cf, Cr, T1f, T1r, T1max, lambda1_max, dp, U, volume_error], NaN
// when not steady, attribute `columns`), `profiles` (rows x nodes x 2 (x, r), NaN when not steady).
#ifndef CAPFIT_DATA_SWEEP_IO_H_
#define CAPFIT_DATA_SWEEP_IO_H_

#include <string>
#include <vector>

#include "forward/capsule.h"

namespace capfit {

// Descriptor names in the order of the CSV columns and of the HDF5 `descriptors` dataset.
const std::vector<std::string>& DescriptorNames();

bool WriteSweepCsv(const std::string& path, const std::vector<CapsuleSolution>& rows,
                   std::string* error);
bool WriteSweepHdf5(const std::string& path, const std::vector<CapsuleSolution>& rows,
                    const std::string& created_by, std::string* error);

// One finished branch of a sweep (its rows, every eps), kept so that an interrupted sweep resumes
// without solving it again: a JSON document with a format version, the caller's fingerprint (the
// sweep's options and the branch's parameters) and the rows, exact as in the fit state
// (fit_state.h: every CapsuleSolution field but `membrane`, which the sweep files do not use), so
// that the resumed sweep's files equal an uninterrupted run's. Written atomically; reading
// fails (false, *error naming the path) on another version, malformed or truncated JSON.
bool WriteSweepBranch(const std::string& path, const std::vector<CapsuleSolution>& rows,
                      const std::string& fingerprint, std::string* error);
bool ReadSweepBranch(const std::string& path, std::vector<CapsuleSolution>* rows,
                     std::string* fingerprint, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_SWEEP_IO_H_
