// The SVG plots of report.html (fit_overview.cc's population plots, fit_report.cc's descriptor
// figures): a fixed frame in pixels, linear axes with about five round ticks, the frame with its
// grid, tick labels and axis labels, and a colour and marker shape per membrane law. Internal to
// the data library; every number computed from the data is written with html::Sig (the frame's
// constants as they are).
#ifndef CAPFIT_DATA_SVG_PLOT_H_
#define CAPFIT_DATA_SVG_PLOT_H_

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "data/html_util.h"
#include "inverse/fit.h"

namespace capfit::svg {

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
inline const LawStyle& StyleOf(FitLaw law) { return kLawStyles[static_cast<int>(law)]; }

// The law's name after its glyph in its colour, as the plots mark it.
inline std::string LawLabel(FitLaw law) {
  return std::string("<span style=\"color:") + StyleOf(law).colour + "\">" + StyleOf(law).glyph +
         "</span>&nbsp;" + ToString(law);
}

// The law's marker, about 9 px across, centred at (x, y) in pixels.
inline std::string Marker(FitLaw law, double x, double y) {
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

inline Axis NiceAxis(double min, double max, double p0, double p1, double min_step = 0.0) {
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

inline std::string SvgOpen(double width) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + Sig(width) + " " +
         Sig(kHeight) + "\" width=\"" + Sig(width) + "\" height=\"" + Sig(kHeight) +
         "\" font-size=\"11\" font-family=\"sans-serif\">\n";
}

// Grid lines and labels of the y ticks, the frame from kLeft to `right`, the axis labels; the x
// ticks unless the caller labels its own categories.
inline void Frame(std::ostringstream& s, const Axis* x, const Axis& y, double right,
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

}  // namespace capfit::svg

#endif  // CAPFIT_DATA_SVG_PLOT_H_
