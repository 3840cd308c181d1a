#include "data/fit_overview.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "data/html_util.h"
#include "inverse/population.h"

namespace capfit {
namespace {

using html::CapsuleAnchor;
using html::Cell;
using html::Escape;
using html::Sig;

enum class Shape { kCircle, kSquare, kTriangle, kDiamond };
struct LawStyle {
  const char* colour;
  Shape shape;
  const char* glyph;  // the shape as a character, for the tables
};
// Per law in FitLaw's order (sk, mr, nh, es): ColorBrewer's Dark2 colours, and a shape each, so
// that the laws stay apart in grey print and for colour-blind readers.
constexpr LawStyle kLawStyles[] = {{"#d95f02", Shape::kCircle, "&#9679;"},
                                   {"#1b9e77", Shape::kSquare, "&#9632;"},
                                   {"#7570b3", Shape::kTriangle, "&#9650;"},
                                   {"#e7298a", Shape::kDiamond, "&#9670;"}};
const LawStyle& StyleOf(FitLaw law) { return kLawStyles[static_cast<int>(law)]; }

// The law's name after its glyph in its colour, as the plots mark it.
std::string LawLabel(FitLaw law) {
  return std::string("<span style=\"color:") + StyleOf(law).colour + "\">" + StyleOf(law).glyph +
         "</span>&nbsp;" + ToString(law);
}

// The law's marker, about 9 px across, centred at (x, y) in pixels.
std::string Marker(FitLaw law, double x, double y) {
  const LawStyle& style = StyleOf(law);
  const std::string fill = std::string(" fill=\"") + style.colour + "\"/>";
  switch (style.shape) {
    case Shape::kCircle:
      return "<circle cx=\"" + Sig(x) + "\" cy=\"" + Sig(y) + "\" r=\"4\"" + fill;
    case Shape::kSquare:
      return "<rect x=\"" + Sig(x - 3.5) + "\" y=\"" + Sig(y - 3.5) +
             "\" width=\"7\" height=\"7\"" + fill;
    case Shape::kTriangle:
      return "<path d=\"M" + Sig(x) + "," + Sig(y - 5) + "l4.5,8h-9z\"" + fill;
    case Shape::kDiamond:
      return "<path d=\"M" + Sig(x) + "," + Sig(y - 5) + "l5,5l-5,5l-5,-5z\"" + fill;
  }
  return {};
}

// The scatter plots' frame in pixels (the vote's ends further left); the legend goes right of it.
constexpr double kLeft = 64, kRight = 390, kTop = 14, kBottom = 246, kHeight = 296;

// A linear axis from first * step to last * step (its ticks), step 1, 2 or 5 times a power of
// ten for about five ticks, drawn from pixel p0 to p1. Ticks as integer multiples of the step
// print exactly (0, not 1e-17).
struct Axis {
  double step = 1.0, p0 = 0.0, p1 = 1.0;
  long first = 0, last = 1;
  double operator()(double v) const { return p0 + (v / step - first) / (last - first) * (p1 - p0); }
};

Axis NiceAxis(double min, double max, double p0, double p1, double min_step = 0.0) {
  if (!(max > min)) {  // one value: a range about it
    const double half = min != 0.0 ? 0.1 * std::abs(min) : 1.0;
    min -= half;
    max += half;
  }
  const double pad = 0.04 * (max - min);  // no marker on the frame
  min -= pad;
  max += pad;
  const double raw = (max - min) / 5;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  Axis a;
  a.step = std::max((f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * power, min_step);
  a.first = std::lround(std::floor(min / a.step + 1e-9));
  a.last = std::lround(std::ceil(max / a.step - 1e-9));
  a.p0 = p0;
  a.p1 = p1;
  return a;
}

std::string SvgOpen(double width) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + Sig(width) + " " +
         Sig(kHeight) + "\" width=\"" + Sig(width) + "\" height=\"" + Sig(kHeight) +
         "\" font-size=\"11\" font-family=\"sans-serif\">\n";
}

// Grid lines and labels of the y ticks, the frame from kLeft to `right`, the axis labels; the x
// ticks unless the caller labels its own categories.
void Frame(std::ostringstream& s, const Axis* x, const Axis& y, double right,
           const std::string& x_label, const std::string& y_label) {
  for (long i = y.first; i <= y.last; ++i) {
    const double v = i * y.step, py = y(v);
    s << "<path d=\"M" << kLeft << "," << Sig(py) << "H" << right << "\" class=\"grid\"/><text x=\""
      << kLeft - 5 << "\" y=\"" << Sig(py + 4) << "\" text-anchor=\"end\">" << Sig(v)
      << "</text>\n";
  }
  if (x)
    for (long i = x->first; i <= x->last; ++i) {
      const double v = i * x->step, px = (*x)(v);
      s << "<path d=\"M" << Sig(px) << "," << kBottom << "v5\" class=\"frame\"/><text x=\""
        << Sig(px) << "\" y=\"" << kBottom + 17 << "\" text-anchor=\"middle\">" << Sig(v)
        << "</text>\n";
    }
  s << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << right - kLeft
    << "\" height=\"" << kBottom - kTop << "\" class=\"frame\"/>\n<text x=\"" << (kLeft + right) / 2
    << "\" y=\"" << kHeight - 8 << "\" text-anchor=\"middle\">" << x_label
    << "</text>\n<text x=\"14\" y=\"" << (kTop + kBottom) / 2 << "\" text-anchor=\"middle\" "
    << "transform=\"rotate(-90 14 " << (kTop + kBottom) / 2 << ")\">" << y_label << "</text>\n";
}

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
  const Axis x = NiceAxis(xmin, xmax, kLeft, kRight), y = NiceAxis(ymin, ymax, kBottom, kTop);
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
