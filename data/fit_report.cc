#include "data/fit_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "data/atomic_file.h"
#include "data/fit_overview.h"
#include "data/html_util.h"
#include "data/svg_plot.h"
#include "data/units.h"
#include "data/version.h"
#include "inverse/profile_metrics.h"

namespace capfit {
namespace {

using html::CapsuleAnchor;
using html::Cell;
using html::Escape;
using html::Sig;

bool Steady(const ProfileFit& p) {
  return p.model.status == SolveStatus::kSteady && p.model.nodes.cols() > 0;
}

// The full outline of a half-profile (front pole first), shifted by dx: the upper half (SVG's y
// points down, so y = -r) from front to rear, then the mirror image back. Coordinates are in R.
std::string OutlinePath(const Eigen::Matrix2Xd& xr, double dx) {
  const Eigen::Index n = xr.cols();
  std::string d;
  int written = 0;
  auto point = [&](Eigen::Index i, double sign) {
    d += (written == 0   ? "M"
          : written == 1 ? "L"
                         : " ") +
         Sig(xr(0, i) + dx) + "," + Sig(sign * xr(1, i));
    ++written;
  };
  for (Eigen::Index i = 0; i < n; ++i) point(i, -1.0);
  for (Eigen::Index i = n - 2; i >= 1; --i) point(i, 1.0);  // the poles are not repeated
  return d + "Z";
}

const char* const kPalette[] = {"#d95f02", "#1b9e77", "#7570b3", "#e7298a", "#66a61e"};
constexpr double kPixelsPerR = 170.0;

struct Curve {
  const LawFit* law;
  const ProfileFit* profile;
};

// Figure of profile i: tube walls, measured points (both halves), the best law's model (solid)
// and the other laws' (dashed), in R with equal scales; legend at the right.
std::string ShapeFigure(const MeasuredProfile& measured, const std::vector<Curve>& curves) {
  const Eigen::Matrix2Xd& points = measured.Samples();
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    xmin = std::min(xmin, points(0, j));
    xmax = std::max(xmax, points(0, j));
  }
  for (const Curve& c : curves)
    for (Eigen::Index j = 0; j < c.profile->model.nodes.cols(); ++j) {
      xmin = std::min(xmin, c.profile->model.nodes(0, j) + c.profile->offset);
      xmax = std::max(xmax, c.profile->model.nodes(0, j) + c.profile->offset);
    }
  if (!(xmin <= xmax)) xmin = -1.0, xmax = 1.0;
  xmin -= 0.2;
  xmax += 0.2;
  const double left = xmin - 0.3, top = -1.25, legend = 1.2;
  const double width = xmax - left + legend, height = 2.8;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"" << Sig(left) << " " << Sig(top) << " "
    << Sig(width) << " " << Sig(height) << "\" width=\"" << std::lround(width * kPixelsPerR)
    << "\" height=\"" << std::lround(height * kPixelsPerR)
    << "\" font-size=\"0.075\" font-family=\"sans-serif\">\n";
  // Walls, axis, ticks.
  for (double r : {-1.0, 1.0})
    s << "<line x1=\"" << Sig(xmin) << "\" y1=\"" << Sig(r) << "\" x2=\"" << Sig(xmax) << "\" y2=\""
      << Sig(r) << "\" class=\"wall\"/>\n";
  s << "<line x1=\"" << Sig(xmin) << "\" y1=\"0\" x2=\"" << Sig(xmax)
    << "\" y2=\"0\" class=\"axis\"/>\n";
  for (double x = std::ceil(xmin * 2) / 2; x <= xmax; x += 0.5)
    s << "<line x1=\"" << Sig(x) << "\" y1=\"1.1\" x2=\"" << Sig(x)
      << "\" y2=\"1.14\" class=\"tick\"/><text x=\"" << Sig(x)
      << "\" y=\"1.24\" text-anchor=\"middle\">" << Sig(x) << "</text>\n";
  for (double r : {-1.0, 0.0, 1.0})
    s << "<text x=\"" << Sig(xmin - 0.04) << "\" y=\"" << Sig(-r + 0.025)
      << "\" text-anchor=\"end\">" << Sig(r) << "</text>\n";
  s << "<text x=\"" << Sig((xmin + xmax) / 2) << "\" y=\"1.45\" text-anchor=\"middle\">x / R"
    << "</text>\n<text x=\"" << Sig(left + 0.08) << "\" y=\"0\" text-anchor=\"middle\" "
    << "transform=\"rotate(-90 " << Sig(left + 0.08) << " 0)\">r / R</text>\n";
  // Models: the others first, so that the best is drawn on top.
  for (std::size_t k = curves.size(); k-- > 0;) {
    const Curve& c = curves[k];
    s << "<path d=\"" << OutlinePath(c.profile->model.nodes, c.profile->offset) << "\" "
      << (k == 0 ? std::string("class=\"best\"")
                 : std::string("class=\"other\" stroke=\"") + kPalette[(k - 1) % 5] + "\"")
      << " data-law=\"" << ToString(c.law->law) << "\"/>\n";
  }
  for (Eigen::Index j = 0; j < points.cols(); ++j)
    for (double sign : {-1.0, 1.0})
      s << "<circle cx=\"" << Sig(points(0, j)) << "\" cy=\"" << Sig(sign * points(1, j))
        << "\" r=\"0.012\" class=\"measured\"/>";
  s << "\n";
  // Legend: measured, then the laws in rank order.
  const double lx = xmax + 0.15;
  double ly = -0.95;
  s << "<circle cx=\"" << Sig(lx + 0.1) << "\" cy=\"" << Sig(ly) << "\" r=\"0.02\" "
    << "class=\"measured\"/><text x=\"" << Sig(lx + 0.25) << "\" y=\"" << Sig(ly + 0.025)
    << "\">measured</text>\n";
  for (std::size_t k = 0; k < curves.size(); ++k) {
    ly += 0.15;
    s << "<path d=\"M" << Sig(lx) << "," << Sig(ly) << "h0.2\" "
      << (k == 0 ? std::string("class=\"best\"")
                 : std::string("class=\"other\" stroke=\"") + kPalette[(k - 1) % 5] + "\"")
      << "/><text x=\"" << Sig(lx + 0.25) << "\" y=\"" << Sig(ly + 0.025) << "\">"
      << ToString(curves[k].law->law) << (k == 0 ? " (best)" : "") << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

// Residual distance of each measured point to the best model, against the point index.
std::string ResidualFigure(const Eigen::VectorXd& d) {
  const double w = 360, h = 120, l = 46, r = 8, t = 8, b = 30;
  const double dmax = std::max(d.maxCoeff(), 1e-12), dmin = std::min(d.minCoeff(), 0.0);
  const Eigen::Index n = d.size();
  auto X = [&](Eigen::Index i) { return l + (w - l - r) * (n > 1 ? double(i) / (n - 1) : 0.5); };
  auto Y = [&](double v) { return t + (h - t - b) * (dmax - v) / (dmax - dmin); };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << w << " " << h << "\" width=\""
    << w << "\" height=\"" << h << "\" font-size=\"10\" "
    << "font-family=\"sans-serif\">\n<path d=\"M" << l << "," << t << "V" << Sig(Y(dmin)) << "H"
    << w - r << "\" class=\"frame\"/>\n<polyline class=\"residual\" points=\"";
  for (Eigen::Index i = 0; i < n; ++i) s << (i ? " " : "") << Sig(X(i)) << "," << Sig(Y(d[i]));
  s << "\"/>\n<text x=\"" << l - 4 << "\" y=\"" << t + 8 << "\" text-anchor=\"end\">" << Sig(dmax)
    << "</text><text x=\"" << l - 4 << "\" y=\"" << Sig(Y(dmin)) << "\" text-anchor=\"end\">"
    << Sig(dmin) << "</text>\n<text x=\"" << l - 34 << "\" y=\"" << Sig((t + h - b) / 2)
    << "\" transform=\"rotate(-90 " << l - 34 << " " << Sig((t + h - b) / 2)
    << ")\" text-anchor=\"middle\">d / R</text>\n<text x=\"" << Sig((l + w - r) / 2) << "\" y=\""
    << h - 6 << "\" text-anchor=\"middle\">measured point "
    << "(front pole 0 to rear pole " << n - 1 << ")</text>\n</svg>\n";
  return s.str();
}

std::string StatusCell(const LawFit& l) {
  if (l.status == FitStatus::kNoSteadyState)
    return "<b>no steady state</b> at the measured flow strengths: " + Escape(l.message);
  if (l.status == FitStatus::kSolverEdge)
    return "<b>solver edge</b> (" + std::string(ToString(l.edge_failure)) +
           "): the best point the forward solves reached, not a minimum; its AIC is an upper "
           "bound of the law's: " +
           Escape(l.message);
  return Escape(ToString(l.status)) + (l.message.empty() ? "" : ": " + Escape(l.message));
}

void ComparisonTable(std::ostringstream& s, const CapsuleFit& fit) {
  s << "<table>\n<tr><th>rank</th><th>law</th><th>status</th><th>rms / R</th><th>AIC</th>"
    << "<th>&Delta;AIC</th><th>BIC</th><th>evaluations</th><th>failed</th></tr>\n";
  for (std::size_t k = 0; k < fit.laws.size(); ++k) {
    const LawFit& l = fit.laws[k];
    const char* row = l.status == FitStatus::kConverged       ? "ok"
                      : l.status == FitStatus::kNoSteadyState ? "nss"
                      : l.status == FitStatus::kSolverEdge    ? "edge"
                                                              : "failed";
    s << "<tr class=\"" << row << "\"><td>" << k + 1 << "</td><td>" << ToString(l.law)
      << "</td><td>" << StatusCell(l) << "</td><td>" << Cell(l.rms) << "</td><td>" << Cell(l.aic)
      << "</td><td>" << Cell(DeltaAic(fit, l)) << "</td><td>" << Cell(l.bic) << "</td><td>"
      << l.evaluations << "</td><td>" << l.failed_evaluations;
    if (l.failed_evaluations > 0) s << " (" << Escape(FailureCountsText(l.failures)) << ")";
    s << "</td></tr>\n";
  }
  s << "</table>\n";
}

void ParameterTable(std::ostringstream& s, const LawFit& l) {
  s << "<h3>Parameters of the best law, " << ToString(l.law)
    << " (1-&sigma; errors)</h3>\n<table>\n<tr><th>&alpha; (pre-inflation)</th><td>"
    << Cell(100 * l.alpha, 100 * l.alpha_error) << " %</td></tr>\n";
  if (*LawParameterName(l.law))
    s << "<tr><th>" << LawParameterName(l.law) << "</th><td>"
      << Cell(l.law_parameter, l.law_parameter_error) << "</td></tr>\n";
  s << "<tr><th>K<sub>s</sub>/G<sub>s</sub></th><td>" << Cell(l.Ks_over_Gs) << "</td></tr>\n";
  if (std::isfinite(l.shear_modulus))
    s << "<tr><th>G<sub>s</sub></th><td>" << Cell(l.shear_modulus, l.shear_modulus_error)
      << " N/m</td></tr>\n";
  for (const ProfileFit& p : l.profiles)
    s << "<tr><th>&epsilon; (" << Escape(p.name) << ")</th><td>" << Cell(p.eps, p.eps_error)
      << "</td></tr>\n";
  s << "<tr><th>rms</th><td>" << Cell(l.rms) << " R over " << l.points << " points, "
    << l.free_parameters << " free parameters</td></tr>\n</table>\n";
}

// The paper's Table 1 route: alpha bounded by the measured slug-to-parachute transition.
void CriticalRouteLine(std::ostringstream& s, const CriticalRouteResult& c) {
  s << "<p>Critical-capillary route (alpha from the slug-to-parachute transition): ";
  if (c.status == CriticalRouteResult::Status::kEstimated)
    s << "eps<sub>c</sub> between " << Cell(c.eps_slug) << " and " << Cell(c.eps_parachute)
      << ", so &alpha; between " << Cell(100 * c.alpha_low) << " % and " << Cell(100 * c.alpha_high)
      << " % (- outside the table of eps<sub>c</sub>(&alpha;)).</p>\n";
  else
    s << Escape(ToString(c.status)) << ": " << Escape(c.message) << ".</p>\n";
}

// The measured profiles' Lx, Lfr and Cr against their eps (red circles; the descriptors of each
// profile's averaged half-profile, ComputeDescriptors) and the best law's along eps at its fitted
// parameters (its model curve, a line in the law's colour): the reference paper's figures 11
// and 12, one plot each.
void DescriptorFigures(std::ostringstream& s, const FittedCapsule& c, const LawFit& best) {
  const ModelCurve& curve = c.fit.curve;
  std::vector<double> eps;
  std::vector<ProfileDescriptors> measured;
  for (std::size_t i = 0; i < c.measured.profiles.size() && i < best.profiles.size(); ++i) {
    const ProfileDescriptors d = ComputeDescriptors(c.measured.profiles[i].points);
    if (d.status != ProfileStatus::kOk || !std::isfinite(best.profiles[i].eps)) continue;
    eps.push_back(best.profiles[i].eps);
    measured.push_back(d);
  }
  if (eps.empty() && curve.eps.size() == 0) return;
  struct Panel {
    const Eigen::VectorXd* model;
    double ProfileDescriptors::*value;
    const char* label;
  };
  const Panel panels[] = {
      {&curve.Lx, &ProfileDescriptors::Lx,
       "L<tspan baseline-shift=\"sub\" font-size=\"8\">x</tspan> (R)"},
      {&curve.Lfr, &ProfileDescriptors::Lfr,
       "L<tspan baseline-shift=\"sub\" font-size=\"8\">fr</tspan> (R)"},
      {&curve.Cr, &ProfileDescriptors::Cr,
       "C<tspan baseline-shift=\"sub\" font-size=\"8\">r</tspan> (1/R)"}};
  double eps_min = std::numeric_limits<double>::infinity(), eps_max = -eps_min;
  for (double e : eps) {
    eps_min = std::min(eps_min, e);
    eps_max = std::max(eps_max, e);
  }
  if (curve.eps.size() > 0) {
    eps_min = std::min(eps_min, curve.eps.minCoeff());
    eps_max = std::max(eps_max, curve.eps.maxCoeff());
  }
  const svg::Axis x = svg::NiceAxis(eps_min, eps_max, svg::kLeft, svg::kRight);
  const char* colour = svg::StyleOf(best.law).colour;
  for (const Panel& panel : panels) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const ProfileDescriptors& d : measured) {
      lo = std::min(lo, d.*panel.value);
      hi = std::max(hi, d.*panel.value);
    }
    if (panel.model->size() > 0) {
      lo = std::min(lo, panel.model->minCoeff());
      hi = std::max(hi, panel.model->maxCoeff());
    }
    const svg::Axis y = svg::NiceAxis(lo, hi, svg::kBottom, svg::kTop);
    s << "<figure class=\"plot\">\n" << svg::SvgOpen(svg::kRight + 20);
    svg::Frame(s, &x, y, svg::kRight, "&#949;", panel.label);
    if (panel.model->size() > 0) {
      s << "<path d=\"";
      for (Eigen::Index k = 0; k < panel.model->size(); ++k)
        s << (k == 0 ? "M" : "L") << Sig(x(curve.eps[k])) << "," << Sig(y((*panel.model)[k]));
      s << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\"/>\n";
    }
    for (std::size_t k = 0; k < eps.size(); ++k)
      s << "<circle cx=\"" << Sig(x(eps[k])) << "\" cy=\"" << Sig(y(measured[k].*panel.value))
        << "\" r=\"3.5\" fill=\"none\" stroke=\"#c00\" stroke-width=\"1.5\"/>\n";
    s << "</svg>\n</figure>\n";
  }
  s << "<p>Descriptors against &epsilon;: the measured profiles (red circles) and the "
    << ToString(best.law) << " model at its fitted parameters (line, " << curve.eps.size()
    << " steady shapes)";
  if (curve.failure != SolveFailure::kNone)
    s << "; its continuation ended before &epsilon; = " << Cell(curve.failed_eps) << " ("
      << ToString(curve.failure) << ")";
  else if (curve.eps.size() == 0 && !curve.message.empty())
    s << "; no model curve: " << Escape(curve.message);
  s << ".</p>\n";
}

// A collapsible section: its summary line names the capsule, its best law and status; the overview
// links to its id.
void CapsuleSection(std::ostringstream& s, const FittedCapsule& c, bool open) {
  const CapsuleFit& fit = c.fit;
  const LawFit* best = BestLaw(fit);
  s << "<details class=\"capsule\" id=\"" << CapsuleAnchor(fit.id) << "\"" << (open ? " open" : "")
    << ">\n<summary><h2>Capsule " << Escape(fit.id) << "</h2> best law "
    << (best ? ToString(best->law) : "none") << ", " << Escape(ToString(fit.status))
    << "</summary>\n<p>";
  if (!c.measured.source.empty()) s << Escape(c.measured.source) << "<br>";
  s << "a/R = " << Cell(fit.size, fit.size_spread) << ", digitisation error "
    << Cell(c.measured.sigma) << " R; status " << Escape(ToString(fit.status))
    << (fit.message.empty() ? "" : ": " + Escape(fit.message)) << "</p>\n";
  ComparisonTable(s, fit);
  if (!best) {
    s << "<p>No law converged.</p>\n";
  } else {
    ParameterTable(s, *best);
    CriticalRouteLine(s, fit.critical);
    DescriptorFigures(s, c, *best);
  }
  for (std::size_t i = 0; i < c.measured.profiles.size(); ++i) {
    const MeasuredProfile& m = c.measured.profiles[i];
    std::vector<Curve> curves;  // the best first
    if (best && i < best->profiles.size() && Steady(best->profiles[i]))
      curves.push_back({best, &best->profiles[i]});
    for (const LawFit& l : fit.laws)
      if (&l != best && l.status == FitStatus::kConverged && i < l.profiles.size() &&
          Steady(l.profiles[i]))
        curves.push_back({&l, &l.profiles[i]});
    const ProfileFit* bp = best && i < best->profiles.size() ? &best->profiles[i] : nullptr;
    s << "<figure>\n" << ShapeFigure(m, curves) << "<figcaption>" << Escape(m.name);
    if (bp)
      s << ": &epsilon; = " << Cell(bp->eps, bp->eps_error) << ", rms " << Cell(bp->rms)
        << " R, model shifted by " << Cell(bp->offset) << " R along x";
    else if (std::isfinite(m.eps))
      s << ": &epsilon; = " << Cell(m.eps);
    s << "</figcaption>\n</figure>\n";
    if (bp && bp->distances.size() > 0 && bp->distances.size() == m.Samples().cols())
      s << "<figure>\n"
        << ResidualFigure(bp->distances) << "<figcaption>" << Escape(m.name)
        << ": distance of each measured point to the " << ToString(best->law)
        << " model</figcaption>\n</figure>\n";
  }
  s << "</details>\n";
}

}  // namespace

std::string FitReportHtml(const std::vector<FittedCapsule>& capsules, const FitOptions& options) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << kToolName
    << " fit report</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:70em;margin:1em auto;padding:0 1em}\n"
    << "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;"
    << "padding:0.2em 0.5em;text-align:left}\n"
    << "tr.nss{background:#fde0dc}tr.edge{background:#fff4d6}"
    << "tr.failed{background:#eee;color:#666}\n"
    << "figure{display:inline-block;margin:0.5em}\n"
    // The shape figures are drawn in R (170 px per R): their stroke widths are in R too.
    << ".wall{stroke:#333;stroke-width:0.012}.tick{stroke:#999;stroke-width:0.006}\n"
    << ".axis{stroke:#999;stroke-width:0.005;stroke-dasharray:0.02 0.03}\n"
    << ".best{fill:none;stroke:#000;stroke-width:0.01}\n"
    << ".other{fill:none;stroke-width:0.008;stroke-dasharray:0.05 0.03;opacity:0.8}\n"
    << ".measured{fill:none;stroke:#c00;stroke-width:0.006}\n"
    << ".frame{fill:none;stroke:#333}.residual{fill:none;stroke:#c00}\n"
    // The overview's plots (fit_overview.h), in pixels.
    << ".grid{stroke:#e4e4e4}.mean{stroke-width:1.2;stroke-dasharray:6 4;opacity:0.8}"
    << ".bar{fill:none;stroke-width:1.2}\n"
    << "table.overview td,table.population td{white-space:nowrap}\n"
    // A plot's caption wraps at its plot's width.
    << "figure.plot{display:inline-table;vertical-align:top}"
    << "figure.plot>figcaption{display:table-caption;caption-side:bottom}\n"
    << "details.capsule{border-top:1px solid #bbb;padding:0.3em 0}"
    << "details.capsule>summary{cursor:pointer}\n"
    << "details.capsule>summary h2{display:inline;font-size:1.15em;margin-right:0.5em}\n"
    << "</style>\n</head>\n<body>\n<h1>" << kToolName << " fit report</h1>\n<p>" << kToolName << " "
    << ToolVersion() << ". Units: " << Escape(kFitUnitsNote) << "; " << Escape(kUnitsNote)
    << ".</p>\n<p>Options: laws";
  for (FitLaw l : options.laws) s << " " << ToString(l);
  s << "; backend " << ToString(options.backend) << "; metric " << ToString(options.metric)
    << "; preset " << Escape(options.preset) << "; eps "
    << (options.free_eps ? "fitted per profile" : "as the manifest gives it")
    << "; wall-time limit per law ";
  if (options.max_wall_seconds > 0.0)
    s << options.max_wall_seconds << " s";
  else
    s << "none";
  s << ".</p>\n" << FitOverviewHtml(capsules, options) << "<h2>Capsules</h2>\n";
  // Closed: the overview is the index, and a batch of 200 stays a list of 200 summary lines (the
  // browser lays out no figure until its section is opened). A lone capsule is the whole report.
  for (const FittedCapsule& c : capsules) CapsuleSection(s, c, capsules.size() == 1);
  s << "</body>\n</html>\n";
  return s.str();
}

bool WriteFitReport(const std::string& directory, const std::vector<FittedCapsule>& capsules,
                    const FitOptions& options, std::string* error) {
  return WriteFileAtomically(FitOutputPath(directory, kReportName),
                             FitReportHtml(capsules, options), error);
}

}  // namespace capfit
