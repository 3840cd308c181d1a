// Output of parameter sweeps (capfit sweep): one row per solved point with its parameters,
// status and descriptors, as CSV and as HDF5 (with the steady profiles), written atomically;
// and the merge of a sharded sweep's files (capfit merge, data/shard.h).
//
// HDF5 layout (readable with h5py): root attributes `units` and `created_by` (UTF-8
// variable-length strings), `fingerprint` (the sweep's options and grid, as the resume key of
// capfit sweep), `branches` (the whole sweep's branch count), `shard_index` and `shard_count`
// (ints: the file holds shard K of N, 0 of 1 for a whole sweep); datasets `branch` (rows, int:
// each row's branch, the task index of data/shard.h), `parameters` (rows x [Ks_over_Gs, alpha,
// size, eps, bending], attribute `columns`), `law` (UTF-8 strings), `status` (UTF-8 strings),
// `descriptors` (rows x [Lx, Ly, Lfr, Lm, Cf, Cr, T1f, T1r, T1max, lambda1_max, dp, U,
// volume_error], NaN when not steady, attribute `columns`), `profiles` (rows x nodes x 2 (x, r),
// nodes the most any row has, NaN when not steady or with fewer nodes). The CSV holds `law`,
// `parameters`, `status` and `descriptors` (empty when NaN); no branch column, as before shards.
// An atlas (capfit atlas build, SweepTable::curve_points > 0) is such a file and more: its
// numeric datasets chunked (one row per chunk) and deflate-compressed; a dataset `curves` (rows x
// curve_points x 2 (x, r): each steady profile resampled by arc length, inverse/atlas.h says
// why; NaN when not steady); root attributes `atlas_version` (int, 1), `tool_version`, `law`
// (sk, mr, nh, es), `preset`, `command` (the creating command line, of shard 0 once merged),
// `grid_law_parameter`, `grid_alpha`, `grid_size`, `grid_eps` (1-d double arrays: the grid, its
// rows in the order law parameter, alpha, a/R, eps fastest, as `branch` and the row order say).
#ifndef CAPFIT_DATA_SWEEP_IO_H_
#define CAPFIT_DATA_SWEEP_IO_H_

#include <cstddef>
#include <string>
#include <vector>

#include "data/shard.h"
#include "forward/capsule.h"

namespace capfit {

// Descriptor names in the order of the CSV columns and of the HDF5 `descriptors` dataset.
const std::vector<std::string>& DescriptorNames();

// A sweep file's content, as its datasets hold it (row-major), so that a file read back and
// written again gives the same bytes.
struct SweepTable {
  std::string created_by;
  std::string fingerprint;
  int branches = 0;  // of the whole sweep
  Shard shard;       // the branches this table is for
  std::vector<int> branch;
  std::vector<std::string> law, status;
  std::vector<double> parameters, descriptors;  // rows x 5, rows x DescriptorNames().size()
  std::size_t nodes = 0;
  std::vector<double> profiles;  // rows x nodes x 2
  // An atlas's part (curve_points > 0); a plain sweep has none.
  struct AtlasPart {
    int curve_points = 0;
    std::string tool_version, law, preset, command;
    std::vector<double> grid[4];  // law parameter, alpha, a/R, eps
  } atlas;
  std::vector<double> curves;  // rows x atlas.curve_points x 2

  std::size_t rows() const { return law.size(); }
};

// The table of solved rows, branch[i] the branch of rows[i]; the caller sets the header fields
// (for an atlas, `atlas` but its curve_points). curve_points > 0: with the atlas's curves.
SweepTable MakeSweepTable(const std::vector<CapsuleSolution>& rows,
                          const std::vector<int>& branch, int curve_points = 0);

bool WriteSweepCsv(const std::string& path, const SweepTable& table, std::string* error);
bool WriteSweepHdf5(const std::string& path, const SweepTable& table, std::string* error);
// Reads a file WriteSweepHdf5 wrote; false with *error naming the path when it is not one.
bool ReadSweepHdf5(const std::string& path, SweepTable* table, std::string* error);

// The whole sweep from its shards' tables (names[i] is shards[i]'s file, for the messages): the
// rows in branch order, shard 0 of 1, equal to the table of the same sweep run whole. False, with
// *error saying which file and why, unless the shards are of one sweep (same fingerprint,
// created_by, branch count and N), each of 0..N-1 exactly once, each with every branch it owns
// and the same number of rows per branch.
bool MergeSweepShards(const std::vector<SweepTable>& shards, const std::vector<std::string>& names,
                      SweepTable* merged, std::string* error);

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
