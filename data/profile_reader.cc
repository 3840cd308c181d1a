#include "data/profile_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

namespace capfit {
namespace {

// Thrown by the helpers below and caught in ParseProfile, which turns it into a ReadError; it
// never leaves this file.
struct Failure {
  int line;
  std::string what;
};

struct Line {
  int number;  // 1-based
  std::string_view text;
};

constexpr char kWhitespace = ' ';  // separator value meaning "runs of spaces or tabs"

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A field for an error message: quoted, at most 40 characters, non-printable bytes as '?'.
std::string Quote(std::string_view s) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  return out + (s.size() > 40 ? "...'" : "'");
}

std::string SeparatorName(char sep) {
  if (sep == '\t') return "tabs";
  if (sep == kWhitespace) return "whitespace";
  return std::string("'") + sep + "'";
}

std::string Plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// Checks that the bytes are text, strips a UTF-8 byte-order mark and splits at LF, CRLF or CR.
std::vector<Line> SplitLines(std::string_view text) {
  if (text.substr(0, 2) == "\xFF\xFE" || text.substr(0, 2) == "\xFE\xFF")
    throw Failure{0, "UTF-16 text: expected UTF-8 or ASCII (save the file as UTF-8)"};
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<Line> lines;
  int number = 1;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const bool end = i == text.size();
    const unsigned char c = end ? '\n' : static_cast<unsigned char>(text[i]);
    if (c == '\n' || c == '\r') {
      lines.push_back({number++, text.substr(start, i - start)});
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      start = i + 1;
    } else if ((c < 0x20 && c != '\t') || c == 0x7f) {
      char what[96];
      std::snprintf(what, sizeof what, "binary data (byte 0x%02X): expected a text file", c);
      throw Failure{number, what};
    }
  }
  if (std::all_of(lines.begin(), lines.end(), [](const Line& l) { return Trim(l.text).empty(); }))
    throw Failure{0, "empty file: expected points (x, y)"};
  return lines;
}

bool IsBlank(const Line& line) { return Trim(line.text).empty(); }
bool IsComment(const Line& line) {
  const std::string_view t = Trim(line.text);
  return !t.empty() && t.front() == '#';
}

std::vector<std::string_view> SplitFields(std::string_view text, char sep) {
  std::vector<std::string_view> fields;
  if (sep == kWhitespace) {
    std::size_t i = 0;
    while (true) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
      if (i == text.size()) break;
      const std::size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
      fields.push_back(text.substr(start, i - start));
    }
    return fields;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(sep, start);
    fields.push_back(Trim(text.substr(start, at == std::string_view::npos ? at : at - start)));
    if (at == std::string_view::npos) return fields;
    start = at + 1;
  }
}

enum class NumberKind { kNumber, kNotFinite, kNotNumber };

// Locale-independent (std::from_chars); a decimal comma only where the separator is ';'.
NumberKind ParseNumber(std::string_view field, bool decimal_comma, double* value) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);  // from_chars refuses '+'
  if (field.empty() || field.front() == '+') return NumberKind::kNotNumber;
  std::string buffer;
  if (decimal_comma && field.find(',') != std::string_view::npos) {
    buffer.assign(field);
    std::replace(buffer.begin(), buffer.end(), ',', '.');
    field = buffer;
  }
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, *value);
  if (ec != std::errc() || ptr != end) return NumberKind::kNotNumber;
  return std::isfinite(*value) ? NumberKind::kNumber : NumberKind::kNotFinite;
}

bool LooksNumeric(std::string_view field, bool decimal_comma) {
  double v;
  return ParseNumber(field, decimal_comma, &v) != NumberKind::kNotNumber;
}

// Header cell -> "x", "y" or something else: lower case, units in brackets dropped, so that
// "X", "x [px]" and "Y (um)" all match; image "col"/"row" headers are x and y.
std::string ColumnRole(std::string_view header) {
  std::string name;
  for (char c : header) {
    if (c == '(' || c == '[') break;
    if (c != ' ') name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (name == "x" || name == "col" || name == "column") return "x";
  if (name == "y" || name == "row") return "y";
  return name;
}

// Calls visit(line, fields) for each line that is neither blank nor a comment.
template <typename Visit>
void ForEachRow(const std::vector<Line>& lines, char sep, Visit visit) {
  for (const Line& line : lines)
    if (!IsBlank(line) && !IsComment(line)) visit(line, SplitFields(line.text, sep));
}

// A contour being read (points appended in amortised constant time), shared by all the readers.
struct PointList {
  std::string name;
  std::vector<double> xy;
  std::vector<int> lines;

  void Add(double x, double y, int line) {
    xy.push_back(x);
    xy.push_back(y);
    lines.push_back(line);
  }
  std::size_t size() const { return lines.size(); }
  // `what` names the contour in the error when it is too short to describe a shape.
  RawContour Finish(int min_points, const std::string& what) const {
    if (static_cast<int>(size()) < min_points)
      throw Failure{lines.empty() ? 0 : lines.back(),
                    what + " has " + Plural(size(), "point") + ": expected at least " +
                        std::to_string(min_points) + " points (x, y)"};
    RawContour c;
    c.name = name;
    c.points = Eigen::Map<const Eigen::Matrix2Xd>(xy.data(), 2, static_cast<Eigen::Index>(size()));
    c.lines = lines;
    return c;
  }
};

// The non-empty lists as contours: each must be long enough, and one at least must exist.
std::vector<RawContour> FinishDatasets(const std::vector<PointList>& lists, int min_points) {
  std::vector<RawContour> contours;
  for (const PointList& list : lists)
    if (list.size() > 0) contours.push_back(list.Finish(min_points, "dataset " + Quote(list.name)));
  if (contours.empty()) throw Failure{0, "no points in any dataset: expected points (x, y)"};
  return contours;
}

// --- Delimited text ---------------------------------------------------------------------------

char DetectSeparator(const std::vector<Line>& lines) {
  for (const Line& line : lines) {
    if (IsBlank(line) || IsComment(line)) continue;
    for (char sep : {'\t', ';', ','})
      if (line.text.find(sep) != std::string_view::npos) return sep;
    return kWhitespace;
  }
  return kWhitespace;
}

struct HeaderRow {
  int line;
  std::vector<std::string_view> fields;
};

RawContour ReadDelimited(const std::vector<Line>& lines, const std::string& name, int min_points,
                         std::string* layout) {
  const char sep = DetectSeparator(lines);
  const bool decimal_comma = sep == ';';
  std::vector<HeaderRow> headers;
  std::optional<HeaderRow> comment_header;  // the last '#' line before the data, e.g. "# row,col"
  const Line* first_data = nullptr;
  for (const Line& line : lines) {
    if (IsBlank(line)) continue;
    if (IsComment(line)) {
      if (headers.empty()) {
        std::string_view t = Trim(line.text);
        t.remove_prefix(1);
        comment_header = HeaderRow{line.number, SplitFields(Trim(t), sep)};
      }
      continue;
    }
    const std::vector<std::string_view> fields = SplitFields(line.text, sep);
    if (std::any_of(fields.begin(), fields.end(),
                    [&](std::string_view f) { return LooksNumeric(f, decimal_comma); })) {
      first_data = &line;
      break;
    }
    if (headers.size() == 2)
      throw Failure{line.number, "expected numbers (x, y) after at most two header rows, found " +
                                     Quote(Trim(line.text))};
    headers.push_back({line.number, fields});
  }
  if (!first_data)
    throw Failure{0, "no data rows: expected at least " + std::to_string(min_points) +
                         " points (x, y) separated by " + SeparatorName(sep)};
  const std::size_t n = SplitFields(first_data->text, sep).size();
  for (const HeaderRow& h : headers)
    if (h.fields.size() != n)
      throw Failure{h.line, "header has " + Plural(h.fields.size(), "field") + ", expected " +
                                std::to_string(n) + " like the data on line " +
                                std::to_string(first_data->number)};
  std::vector<HeaderRow> named = headers;
  if (named.empty() && comment_header && comment_header->fields.size() == n)
    named.push_back(*comment_header);

  // Column choice: by header name, else (x, y) in a two-column file, else an index column first.
  int ix = -1, iy = -1, header_line = 0;
  for (auto h = named.rbegin(); h != named.rend() && ix < 0; ++h) {
    int cx = -1, cy = -1;
    for (std::size_t k = 0; k < n; ++k) {
      const std::string role = ColumnRole(h->fields[k]);
      int* slot = role == "x" ? &cx : role == "y" ? &cy : nullptr;
      if (!slot) continue;
      if (*slot >= 0)
        throw Failure{h->line, "expected one column named " + role + ", found two (fields " +
                                   std::to_string(*slot + 1) + " and " + std::to_string(k + 1) +
                                   "); a WebPlotDigitizer export of several datasets?"};
      *slot = static_cast<int>(k);
    }
    if (cx >= 0 && cy >= 0) ix = cx, iy = cy, header_line = h->line;
  }
  bool index_column = false, check_index = false;
  if (ix < 0) {
    if (n == 2) {
      ix = 0, iy = 1;
    } else if (n == 3 && (headers.empty() || headers.back().fields[0].empty())) {
      ix = 1, iy = 2, index_column = true, check_index = headers.empty();
    } else {
      throw Failure{headers.empty() ? first_data->number : headers.back().line,
                    "found " + Plural(n, "column") +
                        ": expected a header row naming the X "
                        "and Y columns"};
    }
  }

  PointList contour{name, {}, {}};
  double next_index = 0.0;
  ForEachRow(lines, sep, [&](const Line& line, const std::vector<std::string_view>& fields) {
    if (line.number < first_data->number) return;
    if (fields.size() != n) {
      if (n == 2)
        throw Failure{line.number, "expected two numbers (x, y) separated by " +
                                       SeparatorName(sep) + ", found " + Quote(Trim(line.text))};
      throw Failure{line.number,
                    "expected " + std::to_string(n) + " fields separated by " + SeparatorName(sep) +
                        " as on line " + std::to_string(first_data->number) + ", found " +
                        std::to_string(fields.size()) + " in " + Quote(Trim(line.text))};
    }
    if (check_index) {
      double index;
      const bool first = line.number == first_data->number;
      if (ParseNumber(fields[0], decimal_comma, &index) != NumberKind::kNumber ||
          index != std::floor(index) ||
          (first ? index != 0.0 && index != 1.0 : index != next_index))
        throw Failure{line.number,
                      "three columns without a header: expected an index column "
                      "counting up by 1 first, found " +
                          Quote(fields[0])};
      next_index = index + 1.0;
    }
    double xy[2];
    const int columns[2] = {ix, iy};
    for (int c = 0; c < 2; ++c) {
      const std::string_view field = fields[columns[c]];
      const NumberKind kind = ParseNumber(field, decimal_comma, &xy[c]);
      if (kind == NumberKind::kNumber) continue;
      const std::string expected = kind == NumberKind::kNotFinite ? "finite numbers" : "numbers";
      if (n == 2)
        throw Failure{line.number, "expected two " + expected + " (x, y) separated by " +
                                       SeparatorName(sep) + ", found " + Quote(field)};
      throw Failure{line.number, "expected " + expected + " in field " +
                                     std::to_string(columns[c] + 1) + " (" + (c ? "y" : "x") +
                                     "), found " + Quote(field)};
    }
    contour.Add(xy[0], xy[1], line.number);
  });

  *layout = "separated by " + SeparatorName(sep);
  if (decimal_comma) *layout += ", decimal comma accepted";
  if (headers.size()) *layout += ", " + Plural(headers.size(), "header row");
  if (header_line)
    *layout += ", x and y are fields " + std::to_string(ix + 1) + " and " + std::to_string(iy + 1) +
               " by the names on line " + std::to_string(header_line);
  if (index_column) *layout += ", leading index column dropped";
  return contour.Finish(min_points, "the contour");
}

// --- WebPlotDigitizer "export all datasets" CSV -----------------------------------------------

struct WpdHeader {
  std::vector<std::string> names;
  int names_line = 0, xy_line = 0;
};

// The first two rows: dataset names each followed by an empty cell, then X,Y per dataset. Returns
// nothing, and in *why what was expected, when the rows are not in that layout.
std::optional<WpdHeader> ParseWpdHeader(const std::vector<Line>& lines, Failure* why) {
  std::vector<const Line*> rows;
  ForEachRow(lines, ',', [&](const Line& line, const std::vector<std::string_view>&) {
    if (rows.size() < 2) rows.push_back(&line);
  });
  if (rows.size() < 2) {
    *why = {0, "expected a row of dataset names and a row of X,Y headers"};
    return std::nullopt;
  }
  const std::vector<std::string_view> names = SplitFields(rows[0]->text, ',');
  const std::vector<std::string_view> xy = SplitFields(rows[1]->text, ',');
  WpdHeader header;
  header.names_line = rows[0]->number;
  header.xy_line = rows[1]->number;
  for (std::size_t k = 0; k < names.size(); k += 2) {
    if (names[k].empty() || LooksNumeric(names[k], false) ||
        (k + 1 < names.size() && !names[k + 1].empty())) {
      *why = {header.names_line, "expected dataset names each followed by an empty cell, found " +
                                     Quote(Trim(rows[0]->text))};
      return std::nullopt;
    }
    header.names.emplace_back(names[k]);
  }
  bool xy_ok = xy.size() == 2 * header.names.size();
  for (std::size_t k = 0; xy_ok && k < xy.size(); ++k)
    xy_ok = ColumnRole(xy[k]) == (k % 2 ? "y" : "x");
  if (!xy_ok) {
    *why = {header.xy_line, "expected X,Y for each of the " +
                                Plural(header.names.size(), "dataset") + ", found " +
                                Quote(Trim(rows[1]->text))};
    return std::nullopt;
  }
  return header;
}

std::vector<RawContour> ReadWpdCsv(const std::vector<Line>& lines, const WpdHeader& header,
                                   int min_points) {
  const std::size_t m = header.names.size();
  std::vector<PointList> contours(m);
  std::vector<int> ended(m, 0);  // line where the dataset's padding began
  for (std::size_t d = 0; d < m; ++d) contours[d].name = header.names[d];
  ForEachRow(lines, ',', [&](const Line& line, const std::vector<std::string_view>& fields) {
    if (line.number <= header.xy_line) return;
    if (fields.size() > 2 * m)
      throw Failure{line.number, "expected at most " + std::to_string(2 * m) + " fields (" +
                                     Plural(m, "dataset") + "), found " +
                                     std::to_string(fields.size())};
    for (std::size_t d = 0; d < m; ++d) {
      const std::string_view fx = 2 * d < fields.size() ? fields[2 * d] : "";
      const std::string_view fy = 2 * d + 1 < fields.size() ? fields[2 * d + 1] : "";
      const std::string dataset = " of dataset " + Quote(header.names[d]);
      if (fx.empty() && fy.empty()) {
        if (!ended[d]) ended[d] = line.number;
        continue;
      }
      if (fx.empty() || fy.empty())
        throw Failure{line.number, "expected both x and y" + dataset + " or neither, found " +
                                       Quote(fx) + " and " + Quote(fy)};
      if (ended[d])
        throw Failure{line.number, "expected the padding" + dataset + " (empty since line " +
                                       std::to_string(ended[d]) + ") to continue, found " +
                                       Quote(fx)};
      double x, y;
      const NumberKind kx = ParseNumber(fx, false, &x), ky = ParseNumber(fy, false, &y);
      if (kx != NumberKind::kNumber || ky != NumberKind::kNumber)
        throw Failure{
            line.number,
            std::string("expected two ") +
                (kx == NumberKind::kNotFinite || ky == NumberKind::kNotFinite ? "finite numbers"
                                                                              : "numbers") +
                " (x, y)" + dataset + ", found " + Quote(kx == NumberKind::kNumber ? fy : fx)};
      contours[d].Add(x, y, line.number);
    }
  });
  return FinishDatasets(contours, min_points);
}

// --- WebPlotDigitizer project JSON ------------------------------------------------------------

int LineOfByte(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
}

// Reads datasetColl (WebPlotDigitizer 4) or wpd.dataSeries (version 3). nlohmann reports no line
// numbers for values, so errors name the JSON path and the points carry line 0.
std::vector<RawContour> ReadWpdJson(std::string_view text, int min_points, std::string* layout) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    const std::size_t colon = what.find("] ");
    if (colon != std::string::npos) what.erase(0, colon + 2);
    throw Failure{LineOfByte(text, e.byte ? e.byte - 1 : 0),
                  "expected a WebPlotDigitizer project (JSON): " + what};
  }
  const nlohmann::json* sets = nullptr;
  std::string path = "datasetColl";
  if (j.is_object() && j.contains("datasetColl")) {
    sets = &j["datasetColl"];
  } else if (j.is_object() && j.contains("wpd") && j["wpd"].is_object() &&
             j["wpd"].contains("dataSeries")) {
    sets = &j["wpd"]["dataSeries"];
    path = "wpd.dataSeries";
  }
  if (!sets || !sets->is_array())
    throw Failure{0, "expected a WebPlotDigitizer project: an object with a 'datasetColl' array"};
  std::vector<PointList> lists;
  for (std::size_t d = 0; d < sets->size(); ++d) {
    const nlohmann::json& set = (*sets)[d];
    const std::string at = path + "[" + std::to_string(d) + "]";
    if (!set.is_object() || !set.contains("data") || !set["data"].is_array())
      throw Failure{0, at + ": expected an object with a 'data' array"};
    PointList c;
    c.name = set.contains("name") && set["name"].is_string() ? set["name"].get<std::string>()
                                                             : "dataset " + std::to_string(d);
    const nlohmann::json& data = set["data"];
    for (std::size_t k = 0; k < data.size(); ++k) {
      const nlohmann::json* v =
          data[k].is_object() && data[k].contains("value") ? &data[k]["value"] : nullptr;
      if (!v || !v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number() ||
          !std::isfinite((*v)[0].get<double>()) || !std::isfinite((*v)[1].get<double>()))
        throw Failure{
            0, at + ".data[" + std::to_string(k) + "].value: expected [x, y], two finite numbers"};
      c.Add((*v)[0].get<double>(), (*v)[1].get<double>(), 0);
    }
    lists.push_back(std::move(c));
  }
  std::vector<RawContour> contours = FinishDatasets(lists, min_points);
  *layout = path + ", " + Plural(contours.size(), "dataset") + " with points";
  return contours;
}

bool StartsWithBrace(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  const std::size_t k = text.find_first_not_of(" \t\r\n");
  return k != std::string_view::npos && text[k] == '{';
}

}  // namespace

const char* ToString(ProfileFormat format) {
  switch (format) {
    case ProfileFormat::kAuto:
      return "auto";
    case ProfileFormat::kDelimited:
      return "delimited";
    case ProfileFormat::kWpdCsv:
      return "wpd-csv";
    case ProfileFormat::kWpdJson:
      return "wpd-json";
  }
  return "?";
}

bool ParseProfileFormat(std::string_view name, ProfileFormat* format) {
  for (ProfileFormat f : {ProfileFormat::kAuto, ProfileFormat::kDelimited, ProfileFormat::kWpdCsv,
                          ProfileFormat::kWpdJson})
    if (name == ToString(f)) {
      *format = f;
      return true;
    }
  return false;
}

std::string ReadError::ToString() const {
  return file + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what;
}

bool ProfileReadOptions::IsValid(std::string* error) const {
  if (min_points < 1)
    *error = "min_points must be at least 1";
  else if (max_bytes < 1)
    *error = "max_bytes must be positive";
  else if (max_points < min_points)
    *error = "max_points must be at least min_points";
  else
    return true;
  return false;
}

ProfileReadResult ParseProfile(std::string_view text, const std::string& file,
                               const ProfileReadOptions& options) {
  ProfileReadResult r;
  r.error.file = file;
  if (!options.IsValid(&r.error.what)) return r;
  try {
    if (static_cast<long>(text.size()) > options.max_bytes)
      throw Failure{0, "file of " + std::to_string(text.size()) + " bytes: expected at most " +
                           std::to_string(options.max_bytes) + " bytes"};
    r.format = options.format;
    if (r.format == ProfileFormat::kAuto && StartsWithBrace(text))
      r.format = ProfileFormat::kWpdJson;
    if (r.format == ProfileFormat::kWpdJson) {
      r.contours = ReadWpdJson(text, options.min_points, &r.layout);
    } else {
      const std::vector<Line> lines = SplitLines(text);
      Failure why{0, ""};
      const std::optional<WpdHeader> wpd =
          r.format == ProfileFormat::kDelimited ? std::nullopt : ParseWpdHeader(lines, &why);
      if (r.format == ProfileFormat::kWpdCsv && !wpd) throw why;
      if (wpd) {
        r.format = ProfileFormat::kWpdCsv;
        r.contours = ReadWpdCsv(lines, *wpd, options.min_points);
        r.layout = Plural(wpd->names.size(), "dataset") + " in column pairs, names on line " +
                   std::to_string(wpd->names_line) + ", X,Y on line " +
                   std::to_string(wpd->xy_line);
      } else {
        r.format = ProfileFormat::kDelimited;
        r.contours = {ReadDelimited(lines, std::filesystem::path(file).stem().string(),
                                    options.min_points, &r.layout)};
      }
    }
    long total = 0;
    for (const RawContour& c : r.contours) {
      if (total + c.points.cols() > options.max_points) {
        const long first_beyond = options.max_points - total;
        throw Failure{c.lines[first_beyond],
                      "more than " + std::to_string(options.max_points) +
                          " points: expected at most " + std::to_string(options.max_points) +
                          " per file (thin the contour out)"};
      }
      total += c.points.cols();
    }
    r.ok = true;
  } catch (const Failure& f) {
    r.error.line = f.line;
    r.error.what = f.what;
    r.contours.clear();
  } catch (const std::exception& e) {  // e.g. std::bad_alloc: still no exception escapes
    r.error.what = std::string("cannot be read: ") + e.what();
    r.contours.clear();
  }
  return r;
}

ProfileReadResult ReadProfile(const std::string& path, const ProfileReadOptions& options) {
  ProfileReadResult r;
  r.error = {path, 0, "", true};
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    r.error.what = "is a folder: expected a profile file";
    return r;
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    r.error.what = "cannot be read: " + ec.message();
    return r;
  }
  if (size > static_cast<std::uintmax_t>(options.max_bytes)) {
    r.error = {path, 0,
               "file of " + std::to_string(size) + " bytes: expected at most " +
                   std::to_string(options.max_bytes) + " bytes",
               false};
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  std::string content(size, '\0');
  if (!in || !in.read(content.data(), static_cast<std::streamsize>(size))) {
    r.error.what = "cannot be read";
    return r;
  }
  return ParseProfile(content, path, options);
}

}  // namespace capfit
