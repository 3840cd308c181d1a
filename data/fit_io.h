// The fit's machine-readable output (capfit fit): every measured capsule with its fit
// (inverse/fit.h), as
//   results.json  one object: tool and version, units, the options that shape the result, and per
//                 capsule its laws in rank order with parameters, errors, statistics, covariance
//                 and the per-profile model descriptors (null for every NaN);
//   results.csv   one row per (capsule, law) with the main columns, '#' header lines with the
//                 units, strings quoted as RFC 4180 says;
//   results-best.csv  one row per capsule: its best law's main columns, the delta AIC to the
//                 second converged law and that law, a/R, the profile count, status and message;
//   results.h5    /capsules/<id>/measured/<profile> and /capsules/<id>/laws/<law>/ with the
//                 covariance and the model profiles, and /population: results-best.csv's table
//                 as one 1-d dataset per column (docs/results.md has the layout).
// The text formats are built as strings (tests need no files); the Write functions put each file
// into an output directory atomically and return false with an error naming the path. The HTML
// report is fit_report.h.
#ifndef CAPFIT_DATA_FIT_IO_H_
#define CAPFIT_DATA_FIT_IO_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "inverse/fit.h"
#include "inverse/measured_capsule.h"

namespace capfit {

// A capsule and its fit; fit.laws[k].profiles[i] is the model at measured.profiles[i].
struct FittedCapsule {
  MeasuredCapsule measured;
  CapsuleFit fit;
};

inline constexpr const char* kResultsJsonName = "results.json";
inline constexpr const char* kResultsCsvName = "results.csv";
inline constexpr const char* kResultsBestCsvName = "results-best.csv";
inline constexpr const char* kResultsHdf5Name = "results.h5";
// directory/name ("name" alone for an empty directory).
std::string FitOutputPath(const std::string& directory, const char* name);

// The first converged law of a ranked CapsuleFit (the best), or nullptr when none converged.
const LawFit* BestLaw(const CapsuleFit& fit);
// The first converged law after the best in rank order (the law the CLI table's "dAIC 2nd" and
// results-best.csv's delta_aic_second compare with), or nullptr when fewer than two converged.
const LawFit* SecondLaw(const CapsuleFit& fit);
// LawFit::failures as {"no_steady_state": n, ...} (every reason), and as text naming the reasons
// that occurred ("3 no_steady_state, 1 time_limit"; empty when none).
nlohmann::json FailureCountsJson(const std::array<int, kEvaluationFailureKinds>& counts);
std::string FailureCountsText(const std::array<int, kEvaluationFailureKinds>& counts);
// AIC of the law minus the best law's (BestLaw); NaN when either is missing. At the solver's edge
// (FitStatus::kSolverEdge) the law's AIC is an upper bound, and so is its difference.
double DeltaAic(const CapsuleFit& fit, const LawFit& law);

nlohmann::json FitResultsJson(const std::vector<FittedCapsule>& capsules,
                              const FitOptions& options);
std::string FitResultsCsv(const std::vector<FittedCapsule>& capsules);
std::string FitResultsBestCsv(const std::vector<FittedCapsule>& capsules);

// Each writes directory/<name> (the directory must exist).
bool WriteFitResultsJson(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                         const FitOptions& options, std::string* error);
bool WriteFitResultsCsv(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                        std::string* error);
bool WriteFitResultsBestCsv(const std::string& directory,
                            const std::vector<FittedCapsule>& capsules, std::string* error);
bool WriteFitResultsHdf5(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                         const FitOptions& options, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_FIT_IO_H_
