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

}  // namespace capfit

#endif  // CAPFIT_DATA_SWEEP_IO_H_
