#include "data/extract_sidecar.h"

#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace capfit {
namespace {

constexpr std::uintmax_t kMaxSidecarBytes = 1 << 16;

struct Reader {
  std::string file;
  SidecarResult result;

  void Error(const toml::node* n, const std::string& key, const std::string& what) {
    result.status = SidecarStatus::kInvalid;
    const int line = n ? static_cast<int>(n->source().begin.line) : 0;
    result.message += (result.message.empty() ? "" : "\n") + file +
                      (line > 0 ? ":" + std::to_string(line) : "") + ": " + key + ": " + what;
  }

  // A { value, unit } table or a bare number in `si_unit`.
  void Quantity(const toml::table& top, const std::string& key, const char* si_unit,
                ExtractQuantity* out) {
    const toml::node* n = top.get(key);
    if (!n) return;
    const std::string expected = std::string("expected { value = <number>, unit = \"<unit>\" } ") +
                                 "or a number in " + si_unit;
    if (std::optional<double> v = n->value<double>()) {
      *out = {*v, si_unit};
      return;
    }
    const toml::table* t = n->as_table();
    if (!t) return Error(n, key, expected);
    std::optional<double> value = t->get("value") ? t->get("value")->value<double>() : std::nullopt;
    std::optional<std::string> unit =
        t->get("unit") ? t->get("unit")->value<std::string>() : std::nullopt;
    if (!value || !unit || t->size() != 2) return Error(n, key, expected);
    *out = {*value, *unit};
  }
};

}  // namespace

SidecarResult ReadExtractSidecar(const std::string& path, ExtractFolderOptions* options) {
  Reader r{path, {}};
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || !std::filesystem::is_regular_file(path, ec)) {
    r.result.status = SidecarStatus::kIoError;
    r.result.message = path + ": cannot read the sidecar file: expected a TOML file";
    return r.result;
  }
  if (size > kMaxSidecarBytes) {
    r.result.status = SidecarStatus::kInvalid;
    r.result.message = path + ": file of " + std::to_string(size) + " bytes: expected at most " +
                       std::to_string(kMaxSidecarBytes) + " bytes";
    return r.result;
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  toml::table top;
  try {
    top = toml::parse(text.str(), path);
  } catch (const toml::parse_error& e) {
    r.result.status = SidecarStatus::kInvalid;
    r.result.message = path + ":" + std::to_string(e.source().begin.line) +
                       ": invalid TOML: " + std::string(e.description());
    return r.result;
  }
  for (const auto& [key, node] : top) {
    const std::string k(key.str());
    if (k != "id" && k != "source" && k != "pixel_size" && k != "flow_direction" && k != "eps" &&
        k != "Q" && k != "mu")
      r.Error(&node, k,
              "unknown key: expected id, source, pixel_size, flow_direction, eps, Q, mu "
              "(docs/images.md)");
  }
  for (const char* key : {"id", "source"}) {
    const toml::node* n = top.get(key);
    if (!n) continue;
    if (std::optional<std::string> s = n->value<std::string>())
      (std::string(key) == "id" ? options->id : options->source) = *s;
    else
      r.Error(n, key, "expected a string");
  }
  if (const toml::node* n = top.get("flow_direction")) {
    const std::optional<std::string> s = n->value<std::string>();
    if (s && (*s == "+x" || *s == "-x"))
      options->flow_direction = *s == "+x" ? +1 : -1;
    else
      r.Error(n, "flow_direction", "expected \"+x\" or \"-x\"");
  }
  if (const toml::node* n = top.get("eps")) {
    if (std::optional<double> v = n->value<double>())
      options->eps = *v;
    else
      r.Error(n, "eps", "expected a number");
  }
  r.Quantity(top, "pixel_size", "m", &options->pixel_size);
  r.Quantity(top, "Q", "m3/s", &options->flow_rate);
  r.Quantity(top, "mu", "Pa s", &options->viscosity);
  return r.result;
}

}  // namespace capfit
