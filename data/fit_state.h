// One capsule's complete fit result as a JSON document, so that an interrupted `capfit fit` batch
// can resume: the fit writes OUT/capsules/<id>.json after each capsule and, on a rerun, reloads
// the finished capsules instead of refitting them. The state holds everything the result writers
// (fit_io.h) and the report (fit_report.h) read: the MeasuredCapsule and the CapsuleFit with
// every LawFit, ProfileFit and model CapsuleSolution, except each CapsuleSolution's `membrane`
// (MembraneState), which no writer uses and which reads back default-constructed.
// Lossless: doubles are written with round-trip precision, NaN as null, +-infinity as the strings
// "inf" and "-inf"; enums by their ToString names, a membrane law by LawName and its parameter.
// A matrix is written as its rows, so one with no rows reads back as 0 x 0.
// The document carries a format version; another version, or malformed or truncated JSON, is an
// error. The fingerprint is an opaque string the caller computes from the capsule's input files
// and the fit options and compares on reload to tell whether the stored result is still valid.
#ifndef CAPFIT_DATA_FIT_STATE_H_
#define CAPFIT_DATA_FIT_STATE_H_

#include <nlohmann/json.hpp>
#include <string>

#include "data/fit_io.h"

namespace capfit {

// 2: the critical-capillary route; 3: failed evaluations by reason; 4: typed failures and the
// evidence of a shape; 5: the growth rate in that evidence (ShapeEvidence::growth_rate); 6: both
// halves of a full outline as measured points; 7: a profile's crossing scale; 8: solver_edge; 9:
// the best law's model curve along eps; 10: per-solve limits in work units, not seconds, and
// failures counted as work_limit.
inline constexpr int kFitStateVersion = 10;

nlohmann::json FitStateJson(const FittedCapsule& capsule, const std::string& input_fingerprint);
// Returns false with *error set (out untouched) for another version or a missing or ill-typed
// field.
bool ParseFitState(const nlohmann::json& j, FittedCapsule* out, std::string* fingerprint,
                   std::string* error);

// One CapsuleSolution alone, by the same rules (for the sweep's state, sweep_io.h).
nlohmann::json CapsuleSolutionJson(const CapsuleSolution& solution);
bool ParseCapsuleSolution(const nlohmann::json& j, CapsuleSolution* out, std::string* error);

// The file at `path`, written atomically (atomic_file.h); errors name the path.
bool WriteFitState(const std::string& path, const FittedCapsule& capsule,
                   const std::string& input_fingerprint, std::string* error);
bool ReadFitState(const std::string& path, FittedCapsule* out, std::string* fingerprint,
                  std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_FIT_STATE_H_
