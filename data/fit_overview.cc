#include "data/fit_overview.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "data/html_util.h"
#include "data/svg_plot.h"
#include "inverse/population.h"

namespace capfit {
namespace {

using html::CapsuleAnchor;
using svg::Axis;
using svg::LawLabel;
using svg::Frame;
using svg::kBottom;
using svg::kLeft;
using svg::kRight;
using svg::kTop;
using svg::Marker;
using svg::NiceAxis;
using svg::StyleOf;
using svg::SvgOpen;
using html::Cell;
using html::Escape;
using html::Sig;

// One capsule's point in a scatter plot, in the plot's units; error NaN: no bar.
struct Mark {
  double x, y, error;
  FitLaw law;
  const std::string* id;
};

// The marks with their error bars, each law's weighted mean of `quantity` (times `scale`, the
// plot's units) dashed, a legend of the laws with marks in the population's order. The axes
// cover the values and their error bars up to the values' own range: a longer bar (an error
// barely estimable) is clipped at the frame rather than flattening every other capsule.
std::string ScatterPlot(const char* name, const std::vector<Mark>& marks, const Population& p,
                        WeightedMean LawPopulation::*quantity, double scale,
                        const std::string& x_label, const std::string& y_label,
                        const std::string& unit) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, vmin = xmin, vmax = -xmin;
  for (const Mark& m : marks) {
    xmin = std::min(xmin, m.x);
    xmax = std::max(xmax, m.x);
    vmin = std::min(vmin, m.y);
    vmax = std::max(vmax, m.y);
  }
  const double reach = vmax > vmin ? vmax - vmin : 0.5 * std::max(std::abs(vmax), 1e-12);
  double ymin = vmin, ymax = vmax;
  for (const Mark& m : marks)
    if (std::isfinite(m.error)) {
      ymin = std::min(ymin, m.y - std::min(m.error, reach));
      ymax = std::max(ymax, m.y + std::min(m.error, reach));
    }
  // a/R ticks of at least 0.01: capsules of nearly one size would otherwise get ticks finer than
  // 4 digits print apart.
  const Axis x = NiceAxis(xmin, xmax, kLeft, kRight, 0.01);
  const Axis y = NiceAxis(ymin, ymax, kBottom, kTop);
  std::ostringstream s;
  s << SvgOpen(kRight + 90) << "<clipPath id=\"clip-" << name << "\"><rect x=\"" << kLeft
    << "\" y=\"" << kTop << "\" width=\"" << kRight - kLeft << "\" height=\"" << kBottom - kTop
    << "\"/></clipPath>\n";
  Frame(s, &x, y, kRight, x_label, y_label);
  s << "<g clip-path=\"url(#clip-" << name << ")\">\n";
  for (const LawPopulation& l : p.laws)
    if (std::isfinite((l.*quantity).mean))
      s << "<path d=\"M" << kLeft << "," << Sig(y(scale * (l.*quantity).mean)) << "H" << kRight
        << "\" class=\"mean\" stroke=\"" << StyleOf(l.law).colour << "\"/>\n";
  for (const Mark& m : marks) {
    const double px = x(m.x), py = y(m.y);
    s << "<a class=\"pt\" href=\"#" << CapsuleAnchor(*m.id) << "\"><title>" << Escape(*m.id) << ": "
      << Cell(m.y, m.error) << " " << unit << "</title>";
    if (std::isfinite(m.error)) {
      const double lo = y(m.y - m.error), hi = y(m.y + m.error);
      s << "<path d=\"M" << Sig(px - 3) << "," << Sig(lo) << "h6M" << Sig(px) << "," << Sig(lo)
        << "V" << Sig(hi) << "M" << Sig(px - 3) << "," << Sig(hi) << "h6\" stroke=\""
        << StyleOf(m.law).colour << "\" class=\"bar\"/>";
    }
    s << Marker(m.law, px, py) << "</a>\n";
  }
  s << "</g>\n";
  double ly = kTop + 10;
  for (const LawPopulation& l : p.laws) {
    const long n =
        std::count_if(marks.begin(), marks.end(), [&](const Mark& m) { return m.law == l.law; });
    if (n == 0) continue;
    s << Marker(l.law, kRight + 16, ly) << "<text x=\"" << kRight + 26 << "\" y=\"" << ly + 4
      << "\">" << ToString(l.law) << " (" << n << ")</text>\n";
    ly += 18;
  }
  s << "<path d=\"M" << kRight + 8 << "," << ly
    << "h16\" class=\"mean\" stroke=\"#555\"/><text x=\"" << kRight + 26 << "\" y=\"" << ly + 4
    << "\">mean</text>\n</svg>\n";
  return s.str();
}

// The law vote: one bar per candidate law, the capsules it wins, and one for the capsules no law
// converged for.
std::string VoteChart(const Population& p) {
  struct Bar {
    std::string label, colour;
    int count;
  };
  std::vector<Bar> bars;
  for (const LawPopulation& l : p.laws)
    bars.push_back({ToString(l.law), StyleOf(l.law).colour, l.wins});
  if (p.unfitted > 0) bars.push_back({"none", "#999", p.unfitted});
  int most = 1;
  for (const Bar& b : bars) most = std::max(most, b.count);
  Axis y = NiceAxis(0, most, kBottom, kTop, 1.0);
  y.first = 0;  // bars stand on 0
  const double band = 56, right = kLeft + band * std::max<std::size_t>(bars.size(), 3);
  std::ostringstream s;
  s << SvgOpen(right + 10);
  Frame(s, nullptr, y, right, "best law", "capsules");
  for (std::size_t k = 0; k < bars.size(); ++k) {
    const double cx = kLeft + band * (k + 0.5), top = y(bars[k].count);
    s << "<rect x=\"" << Sig(cx - 0.3 * band) << "\" y=\"" << Sig(top) << "\" width=\""
      << Sig(0.6 * band) << "\" height=\"" << Sig(kBottom - top) << "\" fill=\"" << bars[k].colour
      << "\" class=\"vote\"/><text x=\"" << Sig(cx) << "\" y=\"" << Sig(top - 4)
      << "\" text-anchor=\"middle\">" << bars[k].count << "</text><text x=\"" << Sig(cx)
      << "\" y=\"" << kBottom + 17 << "\" text-anchor=\"middle\">" << bars[k].label << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

// The wins, then per winning law the weighted means of alpha and G_s.
void PopulationSummary(std::ostringstream& s, const Population& p) {
  s << "<p class=\"summary\">" << p.capsules << (p.capsules == 1 ? " capsule" : " capsules")
    << "; wins (best law: the lowest AIC of the converged laws):";
  for (std::size_t k = 0; k < p.laws.size(); ++k)
    s << (k ? ", " : " ") << ToString(p.laws[k].law) << " " << p.laws[k].wins;
  s << "; no law converged: " << p.unfitted << ".</p>\n";
  if (p.unfitted == p.capsules) return;
  const auto count = [](const WeightedMean& m) {
    return std::to_string(m.count) +
           (m.left_out ? " (+" + std::to_string(m.left_out) + " without an error)" : "");
  };
  s << "<table class=\"population\">\n<tr><th>best law</th><th>capsules</th>"
    << "<th>&alpha; (%), weighted mean</th><th>spread (%)</th><th>n</th>"
    << "<th>G<sub>s</sub> (N/m), weighted mean</th><th>spread (N/m)</th><th>n</th></tr>\n";
  for (const LawPopulation& l : p.laws) {
    if (l.wins == 0) continue;
    s << "<tr><td>" << LawLabel(l.law) << "</td><td>" << l.wins << "</td><td>"
      << Cell(100 * l.alpha.mean, 100 * l.alpha.error) << "</td><td>" << Cell(100 * l.alpha.spread)
      << "</td><td>" << count(l.alpha) << "</td><td>"
      << Cell(l.shear_modulus.mean, l.shear_modulus.error) << "</td><td>"
      << Cell(l.shear_modulus.spread) << "</td><td>" << count(l.shear_modulus) << "</td></tr>\n";
  }
  s << "</table>\n<p class=\"note\">Over the capsules each law wins: weights w = 1/&sigma;<sup>2"
    << "</sup> (&sigma; the 1-&sigma; error), mean &plusmn; 1/&radic;&Sigma;w, spread the weighted "
    << "standard deviation; a value without a finite, non-zero error is left out (the +).</p>\n";
}

// One row per capsule, the id a link to its section.
void CapsuleTable(std::ostringstream& s, const std::vector<FittedCapsule>& capsules) {
  s << "<table class=\"overview\">\n<tr><th>capsule</th><th>best law</th><th>&alpha; (%)</th>"
    << "<th>law parameter</th><th>G<sub>s</sub> (N/m)</th><th>&Delta;AIC 2nd</th>"
    << "<th>rms / R</th><th>status</th></tr>\n";
  const LawFit none;  // NaN throughout: dashes
  for (const FittedCapsule& c : capsules) {
    const LawFit* best = BestLaw(c.fit);
    const LawFit* second = SecondLaw(c.fit);
    const LawFit& b = best ? *best : none;
    s << "<tr" << (best ? "" : " class=\"failed\"") << "><td><a href=\"#" << CapsuleAnchor(c.fit.id)
      << "\">" << Escape(c.fit.id) << "</a></td><td>" << (best ? LawLabel(b.law) : "&ndash;")
      << "</td><td>" << Cell(100 * b.alpha, 100 * b.alpha_error) << "</td><td>";
    if (best && *LawParameterName(b.law))
      s << LawParameterName(b.law) << " " << Cell(b.law_parameter, b.law_parameter_error);
    else
      s << "&ndash;";
    s << "</td><td>" << Cell(b.shear_modulus, b.shear_modulus_error) << "</td><td>"
      << (second ? Cell(DeltaAic(c.fit, *second)) + " (" + ToString(second->law) + ")"
                 : std::string("&ndash;"))
      << "</td><td>" << Cell(b.rms) << "</td><td>" << Escape(ToString(c.fit.status))
      << (best || c.fit.message.empty() ? "" : ": " + Escape(c.fit.message)) << "</td></tr>\n";
  }
  s << "</table>\n";
}

}  // namespace

std::string FitOverviewHtml(const std::vector<FittedCapsule>& capsules, const FitOptions& options) {
  std::vector<const LawFit*> best;
  for (const FittedCapsule& c : capsules) best.push_back(BestLaw(c.fit));
  const Population p = SummarizePopulation(best, options.laws);
  std::vector<Mark> alpha, gs;
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    const LawFit* b = best[i];
    if (!b || !std::isfinite(capsules[i].fit.size)) continue;
    const std::string* id = &capsules[i].fit.id;
    if (std::isfinite(b->alpha))
      alpha.push_back({capsules[i].fit.size, 100 * b->alpha, 100 * b->alpha_error, b->law, id});
    if (std::isfinite(b->shear_modulus))
      gs.push_back({capsules[i].fit.size, b->shear_modulus, b->shear_modulus_error, b->law, id});
  }
  std::ostringstream s;
  s << "<section id=\"overview\">\n<h2>Population</h2>\n";
  PopulationSummary(s, p);
  if (alpha.empty())
    s << "<p>No capsule has a converged law: no &alpha; plot.</p>\n";
  else
    s << "<figure class=\"plot\">\n"
      << ScatterPlot("alpha", alpha, p, &LawPopulation::alpha, 100.0, "a / R", "&#945; (%)", "%")
      << "<figcaption>Pre-inflation &alpha; of each capsule's best law against a/R, 1-&sigma; "
      << "error bars; dashed: each law's weighted mean</figcaption>\n</figure>\n";
  if (!gs.empty())
    s << "<figure class=\"plot\">\n"
      << ScatterPlot("gs", gs, p, &LawPopulation::shear_modulus, 1.0, "a / R",
                     "G<tspan baseline-shift=\"sub\" font-size=\"8\">s</tspan> (N/m)", "N/m")
      << "<figcaption>Shear modulus G<sub>s</sub> of each capsule's best law against a/R, "
      << "1-&sigma; error bars; dashed: each law's weighted mean</figcaption>\n</figure>\n";
  s << "<figure class=\"plot\">\n"
    << VoteChart(p) << "<figcaption>The law vote: capsules per best law</figcaption>\n</figure>\n";
  if (gs.empty())  // after the figures, which stand side by side
    s << "<p>No capsule has a fitted G<sub>s</sub> (each profile's eps is given): no "
      << "G<sub>s</sub> plot.</p>\n";
  CapsuleTable(s, capsules);
  s << "</section>\n";
  return s.str();
}

}  // namespace capfit
