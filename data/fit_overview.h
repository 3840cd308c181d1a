// The population overview that opens report.html (fit_report.h), one HTML <section> built from
// the batch's capsules:
//   - a summary line: how many capsules each candidate law wins (it is their best law, BestLaw in
//     fit_io.h) and for how many no law converged; then a table per law of the inverse-variance
//     weighted mean +- its error and the weighted spread of alpha and of G_s over the capsules it
//     wins, with their numbers (inverse/population.h has the formulas);
//   - three inline SVG plots: alpha (%) per capsule with its 1-sigma error bar against a/R; G_s
//     (N/m) likewise, for the capsules with a fitted G_s (a sentence instead when none has one);
//     each marker coloured and shaped by the capsule's best law (legend at the right), each law's
//     weighted mean a dashed line, each marker a link to its capsule's section with the id as its
//     tooltip; and the law vote as a bar chart;
//   - a table, one row per capsule in the batch's order: the id as a link to its section
//     (html_util.h, CapsuleAnchor), the best law, alpha (%), the law parameter and G_s with their
//     errors, the delta AIC to the second converged law (as the command line's "dAIC 2nd"), rms
//     and status.
// Every text from the data is HTML-escaped; SVG numbers have 4 significant digits.
#ifndef CAPFIT_DATA_FIT_OVERVIEW_H_
#define CAPFIT_DATA_FIT_OVERVIEW_H_

#include <string>
#include <vector>

#include "data/fit_io.h"

namespace capfit {

// options.laws are the candidates the summary lists, each with its wins (none: 0).
std::string FitOverviewHtml(const std::vector<FittedCapsule>& capsules, const FitOptions& options);

}  // namespace capfit

#endif  // CAPFIT_DATA_FIT_OVERVIEW_H_
