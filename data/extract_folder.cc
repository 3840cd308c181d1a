#include "data/extract_folder.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "data/atomic_file.h"
#include "data/manifest.h"
#include "data/version.h"

namespace capfit {
namespace {

namespace fs = std::filesystem;

std::string Number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// A TOML basic string.
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04X", static_cast<unsigned char>(c));
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string TomlQuantity(const ExtractQuantity& q) {
  return "{ value = " + Number(q.value) + ", unit = " + Quoted(q.unit) + " }";
}

std::string ProfileCsv(const FrameOutline& f, const TubeWalls& tube) {
  char header[400];
  std::snprintf(header, sizeof header,
                "# capfit extract %s: %s; outline in px of the tube frame (the image rotated by "
                "%.6g deg about (%.4f, %.4f)); edge noise %.4f px\nx,y\n",
                ToolVersion(), f.name.c_str(), -tube.tilt * 180 / M_PI, tube.x_ref, tube.axis_px,
                f.outline.sigma_px);
  std::string out = header;
  for (Eigen::Index k = 0; k < f.tube_points.cols(); ++k) {
    char row[64];
    std::snprintf(row, sizeof row, "%.4f,%.4f\n", f.tube_points(0, k), f.tube_points(1, k));
    out += row;
  }
  return out;
}

// The manifest's own errors for `text`, but for the profile files not written yet.
ExtractWriteResult CheckText(const std::string& text, const std::string& manifest_path) {
  ExtractWriteResult w;
  for (const ReadError& e : ParseManifest(text, manifest_path).errors) {
    if (e.io) continue;
    w.status = ExtractWriteStatus::kInvalidOptions;
    w.message += (w.message.empty() ? "" : "\n") + e.what;  // its line is of no file yet
  }
  return w;
}

std::vector<std::string> ProfileFiles(const ExtractResult& r) {
  std::vector<std::string> files;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    if (!r.frames[k].outline.ok()) continue;
    char name[32];
    std::snprintf(name, sizeof name, "frame%03zu.csv", k + 1);
    files.push_back(name);
  }
  return files;
}

// "capfit extract of FIRST .. LAST", the run's frames.
std::string RunSource(const ExtractResult& r) {
  if (r.frames.empty()) return "capfit extract";
  return "capfit extract of " + r.frames.front().name +
         (r.frames.size() > 1 ? " .. " + r.frames.back().name : "");
}

// Writes each accepted frame's profile into `folder` as files[k], in order, adding the paths
// written to w->files; on failure, kIoError with the message in *w.
bool WriteProfiles(const ExtractResult& r, const fs::path& folder,
                   const std::vector<std::string>& files, ExtractWriteResult* w) {
  std::size_t next = 0;
  for (const FrameOutline& f : r.frames) {
    if (!f.outline.ok()) continue;
    const std::string path = (folder / files[next++]).string();
    std::string error;
    if (!WriteFileAtomically(path, ProfileCsv(f, r.tube), &error)) {
      w->status = ExtractWriteStatus::kIoError;
      w->message = error;
      return false;
    }
    w->files.push_back(path);
  }
  return true;
}

ExtractWriteResult Failure(ExtractWriteStatus status, const std::string& message) {
  ExtractWriteResult w;
  w.status = status;
  w.message = message;
  return w;
}

// The sum of the accepted frames' sigma^2, and their number.
double SigmaSquares(const ExtractResult& r, int* n) {
  double sum = 0;
  *n = 0;
  for (const FrameOutline& f : r.frames) {
    if (!f.outline.ok()) continue;
    sum += f.outline.sigma_px * f.outline.sigma_px;
    ++*n;
  }
  return sum;
}

std::string SigmaLine(double sigma, int profiles, const std::string& how) {
  return "sigma = " + Number(sigma) + "  # px, the edge positions' noise: " +
         (profiles == 1
              ? std::string("the profile's")
              : "the root mean square of the " + std::to_string(profiles) + " profiles' sigmas") +
         how + "\n";
}

// The [[profile]] entries of `files`, each with the options' flow condition.
std::string ProfileEntries(const ExtractFolderOptions& o, const std::vector<std::string>& files) {
  std::string t;
  for (const std::string& file : files) {
    t += "\n[[profile]]\nfile = " + Quoted(file) + "\noutline = \"full\"\n";
    if (!std::isnan(o.eps)) t += "eps = " + Number(o.eps) + "\n";
    if (o.flow_rate.Given()) t += "Q = " + TomlQuantity(o.flow_rate) + "\n";
    if (o.viscosity.Given()) t += "mu = " + TomlQuantity(o.viscosity) + "\n";
  }
  return t;
}

bool ReadText(const std::string& path, std::string* text, std::string* error) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > kMaxManifestBytes) {
    *error = path + ": cannot read it" + (ec ? ": " + ec.message() : ": larger than 1 MiB");
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!in && !in.eof()) {
    *error = path + ": cannot read it";
    return false;
  }
  *text = buffer.str();
  return true;
}

// The tilt (rad) in the header capfit extract writes on a profile file: "... (the image rotated
// by -T deg about (X, Y)) ...", T in degrees.
bool ProfileTilt(const std::string& path, double* tilt) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  const std::string key = "(the image rotated by ";
  const std::size_t at = line.rfind(key);
  if (at == std::string::npos) return false;
  const char* begin = line.c_str() + at + key.size();
  char* end = nullptr;
  const double degrees = std::strtod(begin, &end);
  if (end == begin || std::string(end).rfind(" deg about", 0) != 0 || !std::isfinite(degrees))
    return false;
  *tilt = -degrees * M_PI / 180;
  return true;
}

// The options of a run appended to the folder with manifest m: its pixel size when the run has
// none, its flow direction when the run gives none and its capsule did not move.
ExtractFolderOptions Inherited(const ExtractFolderOptions& o, const CapsuleManifest& m,
                               int run_direction) {
  ExtractFolderOptions run = o;
  if (!run.pixel_size.Given() && m.pixel_size.Given())
    run.pixel_size = {m.pixel_size.value, m.pixel_size.unit};
  if (run.flow_direction == 0 && run_direction == 0) run.flow_direction = m.flow_direction;
  return run;
}

std::string Errors(const std::vector<ReadError>& errors) {
  std::string out;
  for (const ReadError& e : errors) out += (out.empty() ? "" : "\n") + e.ToString();
  return out;
}

// The folder's manifest, when there is one (*exists); kNotAppendable when it is not valid.
ExtractWriteResult ReadFolderManifest(const ExtractFolderOptions& o, bool* exists,
                                      std::string* text, CapsuleManifest* manifest) {
  const std::string path = (fs::path(o.out) / kManifestName).string();
  std::error_code ec;
  *exists = fs::exists(path, ec);
  if (!*exists) return {};
  std::string error;
  if (!ReadText(path, text, &error)) return Failure(ExtractWriteStatus::kIoError, error);
  ManifestResult m = ParseManifest(*text, path);
  if (!m.ok)
    return Failure(ExtractWriteStatus::kNotAppendable,
                   "--append: " + path + " is not a valid capsule manifest:\n" + Errors(m.errors));
  *manifest = std::move(m.manifest);
  return {};
}

}  // namespace

bool ExtractFolderOptions::IsValid(std::string* error) const {
  std::string e;
  if (out.empty()) e = "out: the capsule folder is not given";
  if (flow_direction < -1 || flow_direction > 1)
    e = "flow_direction: expected -1, 0 or +1, found " + std::to_string(flow_direction);
  if (!(append_tube_tolerance_px > 0) || !std::isfinite(append_tube_tolerance_px))
    e = "append_tube_tolerance_px: expected a positive number, found " +
        Number(append_tube_tolerance_px);
  if (!(append_tilt_tolerance_rad > 0) || !std::isfinite(append_tilt_tolerance_rad))
    e = "append_tilt_tolerance_rad: expected a positive number, found " +
        Number(append_tilt_tolerance_rad);
  if (error != nullptr) *error = e;
  return e.empty();
}

const char* ToString(ExtractWriteStatus status) {
  switch (status) {
    case ExtractWriteStatus::kOk:
      return "ok";
    case ExtractWriteStatus::kInvalidOptions:
      return "invalid_options";
    case ExtractWriteStatus::kIoError:
      return "io_error";
    case ExtractWriteStatus::kNotAppendable:
      return "not_appendable";
    case ExtractWriteStatus::kMismatch:
      return "mismatch";
  }
  return "unknown";
}

std::string ExtractManifestText(const ExtractResult& r, const ExtractFolderOptions& o,
                                const std::vector<std::string>& files) {
  const std::string id =
      o.id.empty() ? fs::path(o.out).lexically_normal().filename().string() : o.id;
  const std::string source = !o.source.empty() || r.frames.empty() ? o.source : RunSource(r);
  const int direction = o.flow_direction != 0 ? o.flow_direction : r.flow_direction;
  std::string t = std::string("# Written by capfit extract ") + ToolVersion() +
                  " (docs/images.md).\n" + "# Tube: " + r.tube.BriefReport() + "\n";
  if (!r.steady.message.empty()) t += "# Steady check: " + r.steady.message + "\n";
  t += "id = " + Quoted(id.empty() ? "capsule" : id) + "\n";
  t += "source = " + Quoted(source) + "\n";
  t += "units = \"px\"\n";
  if (o.pixel_size.Given()) t += "pixel_size = " + TomlQuantity(o.pixel_size) + "\n";
  t += "image_y_down = true\n";
  t += std::string("flow_direction = \"") + (direction < 0 ? "-x" : "+x") + "\"";
  if (o.flow_direction == 0)
    t += r.flow_direction == 0 ? "  # the capsule did not move: +x assumed"
                               : "  # the capsule's motion in the frames";
  t += "\n" + SigmaLine(r.sigma_px, static_cast<int>(files.size()), "") + "\n";
  t += "[tube]  # px, in the tube frame of the profile files\n";
  t += "R = " + Number(r.tube.radius_px) + "\naxis = " + Number(r.tube.axis_px) + "\n";
  return t + ProfileEntries(o, files);
}

ExtractWriteResult CheckExtractFolderOptions(const ExtractFolderOptions& o) {
  if (std::string error; !o.IsValid(&error))
    return Failure(ExtractWriteStatus::kInvalidOptions, error);
  ExtractFolderOptions checked = o;
  if (o.append) {
    bool exists = false;
    std::string text;
    CapsuleManifest m;
    if (ExtractWriteResult w = ReadFolderManifest(o, &exists, &text, &m); !w.ok()) return w;
    if (exists) checked = Inherited(o, m, 0);
  }
  ExtractResult placeholder;
  placeholder.tube = GivenTube(100, 120);
  placeholder.sigma_px = 0.1;
  return CheckText(ExtractManifestText(placeholder, checked, {"frame001.csv"}),
                   (fs::path(o.out) / kManifestName).string());
}

ExtractWriteResult AppendExtractedCapsule(const ExtractResult& r, const ExtractFolderOptions& o) {
  if (std::string error; !o.IsValid(&error))
    return Failure(ExtractWriteStatus::kInvalidOptions, error);
  bool exists = false;
  std::string old_text;
  CapsuleManifest m;
  if (ExtractWriteResult w = ReadFolderManifest(o, &exists, &old_text, &m); !w.ok()) return w;
  if (!exists) {
    ExtractFolderOptions fresh = o;
    fresh.append = false;
    return WriteExtractedCapsule(r, fresh);
  }
  const fs::path folder(o.out);
  const std::string manifest_path = (folder / kManifestName).string();
  if (m.profiles.empty() || std::isnan(m.sigma))
    return Failure(ExtractWriteStatus::kNotAppendable,
                   "--append: " + manifest_path +
                       " has no profiles or no sigma: not a folder capfit extract wrote");
  double old_tilt = 0;
  if (!ProfileTilt(m.profiles[0].path, &old_tilt))
    return Failure(ExtractWriteStatus::kNotAppendable,
                   "--append: " + m.profiles[0].path +
                       ": its first line does not give the tube's tilt ('the image rotated by "
                       "T deg about (X, Y)'): not a profile capfit extract wrote");

  // The run as a folder of its own, by the manifest's rules, with the folder's pixel size and
  // flow direction when it has none of its own.
  const ExtractFolderOptions run = Inherited(o, m, r.flow_direction);
  const std::vector<std::string> own_files = ProfileFiles(r);
  const std::string run_text = ExtractManifestText(r, run, own_files);
  if (ExtractWriteResult w = CheckText(run_text, manifest_path); !w.ok()) return w;
  const CapsuleManifest n = ParseManifest(run_text, manifest_path).manifest;

  std::string problems;
  auto problem = [&problems](const std::string& what) {
    problems += (problems.empty() ? "" : "\n") + what;
  };
  char buffer[320];
  if (m.units != LengthUnit::kPixel || !m.image_y_down)
    problem(std::string("units: the folder's are ") + ToString(m.units) +
            (m.image_y_down ? "" : " with y up") + ", this run's px with y down");
  auto size = [](const Quantity& q) {
    return q.Given() ? Number(q.value) + " " + q.unit : std::string("not given");
  };
  if (m.pixel_size.Given() != n.pixel_size.Given() ||
      (m.pixel_size.Given() && std::abs(m.pixel_size.si / n.pixel_size.si - 1) > 1e-9))
    problem("pixel_size: the folder's " + size(m.pixel_size) + ", this run's " +
            size(n.pixel_size));
  if (m.flow_direction != n.flow_direction)
    problem(std::string("flow_direction: the folder's ") + (m.flow_direction < 0 ? "-x" : "+x") +
            ", this run's " + (n.flow_direction < 0 ? "-x" : "+x"));
  const double tol = o.append_tube_tolerance_px;
  if (!(std::abs(m.R - r.tube.radius_px) <= tol)) {
    std::snprintf(buffer, sizeof buffer,
                  "tube R: the folder's %.4f px, this run's %.4f px (they may differ by %g px)",
                  m.R, r.tube.radius_px, tol);
    problem(buffer);
  }
  if (!(std::abs(m.axis - r.tube.axis_px) <= tol)) {
    std::snprintf(buffer, sizeof buffer,
                  "tube axis: the folder's y = %.4f px, this run's %.4f px (they may differ by "
                  "%g px)",
                  m.axis, r.tube.axis_px, tol);
    problem(buffer);
  }
  if (!(std::abs(old_tilt - r.tube.tilt) <= o.append_tilt_tolerance_rad)) {
    std::snprintf(buffer, sizeof buffer,
                  "tube tilt: the folder's %.5f deg, this run's %.5f deg (they may differ by "
                  "%.5f deg)",
                  old_tilt * 180 / M_PI, r.tube.tilt * 180 / M_PI,
                  o.append_tilt_tolerance_rad * 180 / M_PI);
    problem(buffer);
  }
  if (!problems.empty())
    return Failure(ExtractWriteStatus::kMismatch,
                   "--append: this run is not of the camera and tube of " + manifest_path +
                       " (nothing written):\n" + problems);

  // New names: runK-frameNNN.csv, K the first from 2 that no file of the folder starts with.
  std::set<std::string> taken;
  for (const ProfileEntry& p : m.profiles) taken.insert(p.file);
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
    taken.insert(e.path().filename().string());
  int run_number = 2;
  for (;; ++run_number) {
    const std::string prefix = "run" + std::to_string(run_number) + "-";
    bool used = false;
    for (const std::string& name : taken) used = used || name.rfind(prefix, 0) == 0;
    if (!used) break;
  }
  std::vector<std::string> files;
  for (const std::string& f : own_files)
    files.push_back("run" + std::to_string(run_number) + "-" + f);

  // sigma: the RMS over the profiles, the folder's sigma once for each profile it had.
  int added = 0;
  const double added_squares = SigmaSquares(r, &added);
  const int old_count = static_cast<int>(m.profiles.size()), total = old_count + added;
  const double sigma = std::sqrt((old_count * m.sigma * m.sigma + added_squares) / total);
  const std::string sigma_line =
      SigmaLine(sigma, total,
                " (appended: the folder's earlier sigma for each of its " +
                    std::to_string(old_count) + ", each new frame's own)");
  std::string text;
  bool replaced = false, in_table = false;
  std::istringstream lines(old_text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t first = line.find_first_not_of(" \t");
    in_table = in_table || (first != std::string::npos && line[first] == '[');
    const std::size_t equals = first == std::string::npos || line.compare(first, 5, "sigma") != 0
                                   ? std::string::npos
                                   : line.find_first_not_of(" \t", first + 5);
    if (!in_table && !replaced && equals != std::string::npos && line[equals] == '=') {
      text += sigma_line;
      replaced = true;
    } else {
      text += line + "\n";
    }
  }
  if (!replaced)
    return Failure(ExtractWriteStatus::kNotAppendable,
                   "--append: " + manifest_path + ": no 'sigma = ' line before its tables");
  text += "\n# Run " + std::to_string(run_number) + " (" + RunSource(r) + ", --append): tube " +
          r.tube.BriefReport() + "\n";
  if (!r.steady.message.empty()) text += "# Steady check: " + r.steady.message + "\n";
  text += ProfileEntries(run, files);
  ExtractWriteResult w = CheckText(text, manifest_path);
  if (!w.ok()) return w;

  // An error seen here removes the profiles written so far: the manifest does not list them.
  const auto undo = [&w]() {
    std::error_code ignored;
    for (const std::string& path : w.files) fs::remove(path, ignored);
    w.files.clear();
    return w;
  };
  if (!WriteProfiles(r, folder, files, &w)) return undo();
  std::string error;
  if (!WriteFileAtomically(manifest_path, text, &error)) {
    w.status = ExtractWriteStatus::kIoError;
    w.message = error;
    return undo();
  }
  w.files.push_back(manifest_path);
  w.appended = true;
  return w;
}

ExtractWriteResult WriteExtractedCapsule(const ExtractResult& r, const ExtractFolderOptions& o) {
  if (o.append) return AppendExtractedCapsule(r, o);
  if (std::string error; !o.IsValid(&error))
    return Failure(ExtractWriteStatus::kInvalidOptions, error);
  const std::vector<std::string> files = ProfileFiles(r);
  const std::string manifest_path = (fs::path(o.out) / kManifestName).string();
  const std::string text = ExtractManifestText(r, o, files);
  ExtractWriteResult w = CheckText(text, manifest_path);
  if (!w.ok()) return w;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) {
    w.status = ExtractWriteStatus::kIoError;
    w.message = o.out + ": cannot create the folder: " + ec.message();
    return w;
  }
  if (!WriteProfiles(r, o.out, files, &w)) return w;
  std::string error;
  if (!WriteFileAtomically(manifest_path, text, &error)) {
    w.status = ExtractWriteStatus::kIoError;
    w.message = error;
    return w;
  }
  w.files.push_back(manifest_path);
  return w;
}

}  // namespace capfit
