// A batch of capsule folders fitted with every candidate law (capfit fit): the scheduling, the
// resume state and the output files of FitLawToCapsule and RankLawFits (inverse/fit.h) over many
// capsules and threads.
//
// Work: one task per (capsule, law), handed out to `jobs` threads. The capsules go longest first
// by the summed FitCostEstimate of their laws, and each capsule's laws together, longest first
// (ties in folder and law order): a slow capsule's laws run side by side instead of one after the
// other at the end, and only about `jobs` capsules are in progress at a time, so that an
// interrupted batch has stored the capsules it finished. The thread that finishes a capsule's
// last law ranks the laws, runs the critical route and stores the capsule.
//
// Resume: each finished capsule is stored in OUT/capsules/<id>.json (data/fit_state.h) with a
// fingerprint of its folder's files and of the options that decide its fit (FitFingerprint); a
// rerun reads it back instead of fitting while both are unchanged. The aggregate files
// (results.json, results.csv, results-best.csv, results.h5, report.html: data/fit_outputs.h) hold
// every capsule finished so far and are rewritten atomically after each, so an interrupted run
// loses nothing it finished.
//
// Shards (capfit fit --shard K/N, data/shard.h): shard K of N fits the folders k with k mod N = K
// of the whole sorted list into OUT/shard-K-of-N/, with its own resume state there, and at its end
// writes OUT/shard-K-of-N/shard.json (data/fit_shard.h) for capfit merge (inverse/fit_merge.h).
// It marks that record incomplete when it starts, so that an interrupted or failed shard is never
// merged: resubmitting it resumes from its stored capsules.
//
// Failures: a folder that cannot be read is skipped with its errors, and the batch goes on.
// When options.fit.stop returns true (an interrupt), the tasks left return at once; a fit cut
// short is neither kept nor written, nor is a capsule with a law missing.
#ifndef CAPFIT_INVERSE_FIT_BATCH_H_
#define CAPFIT_INVERSE_FIT_BATCH_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "data/fit_io.h"
#include "data/shard.h"
#include "inverse/fit.h"

namespace capfit {

// The capsule folders under path: path itself when it holds a manifest, else its subfolders that
// do, sorted (so that the batch order and the output do not depend on the file system). Empty,
// with *error saying why, when there are none.
std::vector<std::string> CapsuleFolders(const std::string& path, std::string* error);

struct FitBatchProgress {
  int done = 0, total = 0;  // law fits: a capsule counts once per law
  std::string what;         // the law fit or capsule just finished, or the folder skipped
};

struct FitBatchOptions {
  FitOptions fit;                  // each law fit's; fit.stop also ends the batch (an interrupt)
  std::string out = "capfit-fit";  // output folder: the aggregate files and capsules/
  std::optional<Shard> shard;      // only this shard's folders, into out/shard-K-of-N/
  int jobs = 1;                    // threads; with fewer law fits than threads, each fit's profiles
                                   // are solved on jobs / fits of them (FitOptions::threads)
  // Called after each law fit, each finished capsule and each skipped folder, one call at a
  // time (from the worker threads). Empty: none.
  std::function<void(const FitBatchProgress&)> progress;

  bool IsValid(std::string* error) const;
};

enum class FitBatchStatus {
  kConverged,     // every capsule converged (some law of each)
  kNotConverged,  // some capsule had no law converged
  kInvalidData,   // some folder could not be read (skipped; the others are fitted)
  kIoError,       // no capsule folder, or an output could not be written
  kInterrupted,   // stopped by fit.stop; the finished capsules are written
  kInvalidOptions,
};
const char* ToString(FitBatchStatus status);

struct FitBatchResult {
  FitBatchStatus status = FitBatchStatus::kInvalidOptions;
  std::string message;                  // the first I/O or option error, if any
  std::vector<FittedCapsule> capsules;  // the finished ones, in folder order
  std::vector<std::string> skipped;     // folders that could not be read, each with its errors
  int resumed = 0;                      // capsules read back from OUT/capsules, not refitted
  int folders = 0;                      // capsule folders in the batch (in this shard)
  std::string out;                      // the folder written: out, or out/shard-K-of-N
  std::string BriefReport() const;
};

// The fingerprint of a capsule folder's files (truth.json excepted: the fit never reads it) and
// of the options that decide its fit (FitOptionsFingerprint, after the files' hash and a '-'): a
// stored result with another one is stale and refitted.
std::string FitFingerprint(const std::string& folder, const FitOptions& options);
std::string FitOptionsFingerprint(const FitOptions& options);

FitBatchResult RunFitBatch(const std::vector<std::string>& folders, const FitBatchOptions& options);

}  // namespace capfit

#endif  // CAPFIT_INVERSE_FIT_BATCH_H_
