// The fit's report for people (report.html): one self-contained HTML file (inline CSS and SVG, no
// JavaScript, no external assets), in three parts:
//   1. the tool version, the units and the options;
//   2. the population overview (fit_overview.h): the law vote and each law's weighted means of
//      alpha and G_s, plots of alpha and G_s against a/R and of the vote, and a table with one row
//      per capsule linking to its section;
//   3. one collapsible section per capsule (<details>, its id html_util.h's CapsuleAnchor), its
//      <summary> line the id, best law and status; closed in a batch, where the overview is the
//      index, open when the report holds one capsule. Inside: the law comparison (rank, status,
//      rms, AIC, delta AIC, BIC, evaluations; laws without a steady state at the measured flow
//      strengths marked with their message), the best law's parameters with their 1-sigma errors,
//      the reference paper's figures 11 and 12 for the capsule (Lx, Lfr and Cr of the measured
//      profiles against their eps, and the best law's model curve, inverse/model_curve.h), and per
//      profile two figures in the manner of the reference paper's figures 13-18: the full
//      outline (half-profiles mirrored) of the measured points and the models in the tube (walls
//      at r = +-1, equal aspect ratio, lengths in R; best law solid, the others dashed), and the
//      residual distance of each measured point to the best model.
// Every text from the data (ids, file names, messages) is HTML-escaped; SVG coordinates have 4
// significant digits.
#ifndef CAPFIT_DATA_FIT_REPORT_H_
#define CAPFIT_DATA_FIT_REPORT_H_

#include <string>
#include <vector>

#include "data/fit_io.h"

namespace capfit {

inline constexpr const char* kReportName = "report.html";

std::string FitReportHtml(const std::vector<FittedCapsule>& capsules, const FitOptions& options);

// Writes directory/report.html atomically; false with an error naming the path on failure.
bool WriteFitReport(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                    const FitOptions& options, std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_FIT_REPORT_H_
