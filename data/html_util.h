// Text helpers of report.html shared by its parts (fit_report.cc, fit_overview.cc): HTML escaping,
// numbers to 4 significant digits (SVG coordinates and table entries alike), table cells with a
// dash for a missing number, and the id of a capsule's section, which the overview links to.
// Internal to the data library.
#ifndef CAPFIT_DATA_HTML_UTIL_H_
#define CAPFIT_DATA_HTML_UTIL_H_

#include <cmath>
#include <cstdio>
#include <string>

namespace capfit::html {

inline std::string Escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// 4 significant digits: enough for a figure, and a compact file. +0.0 turns -0 into 0.
inline std::string Sig(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v + 0.0);
  return buf;
}

// A table entry: a dash for a missing number.
inline std::string Cell(double v) { return std::isfinite(v) ? Sig(v) : "&ndash;"; }
inline std::string Cell(double v, double error) {
  return std::isfinite(error) ? Cell(v) + " &plusmn; " + Sig(error) : Cell(v);
}

// The id of a capsule's section: "capsule-" and the capsule id with every byte but letters,
// digits, '_' and '.' written as '-' and two hex digits. Safe in an attribute and a URL fragment
// without escaping, and one-to-one, so that distinct ids never share a section id.
inline std::string CapsuleAnchor(const std::string& id) {
  std::string out = "capsule-";
  for (char c : id) {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
        c == '.') {
      out += c;
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "-%02x", static_cast<unsigned char>(c));
      out += buf;
    }
  }
  return out;
}

}  // namespace capfit::html

#endif  // CAPFIT_DATA_HTML_UTIL_H_
