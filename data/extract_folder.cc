#include "data/extract_folder.h"

#include <cstdio>
#include <filesystem>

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

}  // namespace

const char* ToString(ExtractWriteStatus status) {
  switch (status) {
    case ExtractWriteStatus::kOk:
      return "ok";
    case ExtractWriteStatus::kInvalidOptions:
      return "invalid_options";
    case ExtractWriteStatus::kIoError:
      return "io_error";
  }
  return "unknown";
}

std::string ExtractManifestText(const ExtractResult& r, const ExtractFolderOptions& o,
                                const std::vector<std::string>& files) {
  const std::string id =
      o.id.empty() ? fs::path(o.out).lexically_normal().filename().string() : o.id;
  std::string source = o.source;
  if (source.empty() && !r.frames.empty())
    source = "capfit extract of " + r.frames.front().name +
             (r.frames.size() > 1 ? " .. " + r.frames.back().name : "");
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
  t += "\nsigma = " + Number(r.sigma_px) + "  # px, the edge positions' noise\n\n";
  t += "[tube]  # px, in the tube frame of the profile files\n";
  t += "R = " + Number(r.tube.radius_px) + "\naxis = " + Number(r.tube.axis_px) + "\n";
  for (const std::string& file : files) {
    t += "\n[[profile]]\nfile = " + Quoted(file) + "\noutline = \"full\"\n";
    if (!std::isnan(o.eps)) t += "eps = " + Number(o.eps) + "\n";
    if (o.flow_rate.Given()) t += "Q = " + TomlQuantity(o.flow_rate) + "\n";
    if (o.viscosity.Given()) t += "mu = " + TomlQuantity(o.viscosity) + "\n";
  }
  return t;
}

ExtractWriteResult CheckExtractFolderOptions(const ExtractFolderOptions& o) {
  ExtractResult placeholder;
  placeholder.tube = GivenTube(100, 120);
  placeholder.sigma_px = 0.1;
  return CheckText(ExtractManifestText(placeholder, o, {"frame001.csv"}),
                   (fs::path(o.out) / kManifestName).string());
}

ExtractWriteResult WriteExtractedCapsule(const ExtractResult& r, const ExtractFolderOptions& o) {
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
  std::size_t next = 0;
  for (const FrameOutline& f : r.frames) {
    if (!f.outline.ok()) continue;
    const std::string path = (fs::path(o.out) / files[next++]).string();
    std::string error;
    if (!WriteFileAtomically(path, ProfileCsv(f, r.tube), &error)) {
      w.status = ExtractWriteStatus::kIoError;
      w.message = error;
      return w;
    }
    w.files.push_back(path);
  }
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
