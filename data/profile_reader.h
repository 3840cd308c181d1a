// Readers of digitised capsule contours: plain delimited text (CSV, semicolon with decimal comma,
// tab, whitespace; ImageJ/Fiji XY coordinates and measurement tables; pandas exports with an
// index column), WebPlotDigitizer "export all datasets" CSV and WebPlotDigitizer project JSON.
// They return the raw points in file units with the source line of each point, so that later
// stages (scaling to tube radii, fitting) can point the user at the offending line. Bad input
// never throws: the result says what was expected, in which file and on which line. The formats
// and their detection rules are documented in docs/formats.md.
#ifndef CAPFIT_DATA_PROFILE_READER_H_
#define CAPFIT_DATA_PROFILE_READER_H_

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace capfit {

enum class ProfileFormat {
  kAuto,       // detected from the content (see docs/formats.md)
  kDelimited,  // one contour as rows of numbers, optional header rows naming the X and Y columns
  kWpdCsv,     // WebPlotDigitizer "export all datasets": one contour per pair of columns
  kWpdJson,    // WebPlotDigitizer project JSON: one contour per dataset
};

// "auto", "delimited", "wpd-csv", "wpd-json": the names the manifest and the CLI use.
const char* ToString(ProfileFormat format);
bool ParseProfileFormat(std::string_view name, ProfileFormat* format);

// One contour as it is in the file: no unit conversion, no reordering.
struct RawContour {
  std::string name;         // dataset name (WebPlotDigitizer) or the file's stem
  Eigen::Matrix2Xd points;  // column k = (x, y) of point k, in file units
  std::vector<int> lines;   // 1-based source line of each point; 0 where the format has no lines
};

struct ReadError {
  std::string file;
  int line = 0;      // 1-based; 0 when the error concerns the whole file
  std::string what;  // what was expected, and what was found
  bool io = false;   // the file could not be read at all (as opposed to invalid content)
  std::string ToString() const;  // "file:line: what" (no line part when line is 0)
};

struct ProfileReadOptions {
  ProfileFormat format = ProfileFormat::kAuto;
  int min_points = 3;          // per contour; fewer cannot describe a shape
  // Limits that keep the cost of a file bounded (ordering the points is O(n^2)): a larger file
  // is refused before it is read, more points (all contours together) once they are counted.
  long max_bytes = 16L << 20;
  long max_points = 10000;
  bool IsValid(std::string* error) const;
};

struct ProfileReadResult {
  bool ok = false;
  ReadError error;                              // set when !ok
  ProfileFormat format = ProfileFormat::kAuto;  // the format used (detected or requested)
  std::string layout;  // how it was understood: "separated by ';', decimal comma accepted, ..."
  std::vector<RawContour> contours;
};

// Parses the content of a file; `file` names it in errors and gives delimited contours their name.
ProfileReadResult ParseProfile(std::string_view text, const std::string& file,
                               const ProfileReadOptions& options = {});
// Reads the file at `path` and parses it; an unreadable file gives an error with io = true.
ProfileReadResult ReadProfile(const std::string& path, const ProfileReadOptions& options = {});

}  // namespace capfit

#endif  // CAPFIT_DATA_PROFILE_READER_H_
