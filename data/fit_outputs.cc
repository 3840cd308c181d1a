#include "data/fit_outputs.h"

#include "data/fit_report.h"

namespace capfit {

bool WriteFitOutputs(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                     const FitOptions& options, std::string* error) {
  return WriteFitResultsJson(directory, capsules, options, error) &&
         WriteFitResultsCsv(directory, capsules, error) &&
         WriteFitResultsBestCsv(directory, capsules, error) &&
         WriteFitResultsHdf5(directory, capsules, options, error) &&
         WriteFitReport(directory, capsules, options, error);
}

}  // namespace capfit
