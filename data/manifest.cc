#include "data/manifest.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

namespace capfit {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct UnitFactor {
  const char* name;  // normalised spelling (see NormaliseUnit)
  double si;
};

const std::vector<UnitFactor> kLengthUnits{{"nm", 1e-9}, {"um", 1e-6}, {"mm", 1e-3}, {"m", 1.0}};
const std::vector<UnitFactor> kFlowRateUnits{
    {"m3/s", 1.0},         {"ml/min", 1e-6 / 60}, {"ml/h", 1e-6 / 3600}, {"ul/s", 1e-9},
    {"ul/min", 1e-9 / 60}, {"ul/h", 1e-9 / 3600}, {"nl/s", 1e-12},       {"nl/min", 1e-12 / 60}};
const std::vector<UnitFactor> kViscosityUnits{{"pas", 1.0}, {"mpas", 1e-3}, {"cp", 1e-3}};

// Lower case, micro sign as 'u', no spaces, dots or middle dots: "mPa s", "mPa.s" and "mPa·s"
// agree.
std::string NormaliseUnit(std::string_view unit) {
  std::string out;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(unit[i]);
    const unsigned char next = i + 1 < unit.size() ? static_cast<unsigned char>(unit[i + 1]) : 0;
    if ((c == 0xC2 && next == 0xB5) || (c == 0xCE && next == 0xBC)) {  // µ (micro sign) or μ
      out += 'u';
      ++i;
    } else if (c == 0xC2 && next == 0xB7) {  // middle dot
      ++i;
    } else if (c != ' ' && c != '.' && c != '*') {
      out += static_cast<char>(std::tolower(c));
    }
  }
  return out;
}

std::string UnitList(const std::vector<UnitFactor>& units) {
  std::string out;
  for (const UnitFactor& u : units) out += (out.empty() ? "" : ", ") + std::string(u.name);
  return out;
}

const char* TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

int LineOf(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// The semantic rules, shared by CapsuleManifest::IsValid and the loader (which adds lines).
struct Issue {
  std::string key, what;
  std::vector<std::string> depends_on = {};  // the keys the rule reads, when not just `key`
};

std::vector<Issue> CheckRules(const CapsuleManifest& m) {
  std::vector<Issue> issues;
  auto positive_or_absent = [&](double v, const std::string& key, const char* what) {
    if (!std::isnan(v) && !(v > 0.0 && std::isfinite(v))) issues.push_back({key, what});
  };
  if (m.id.empty()) issues.push_back({"id", "expected a non-empty capsule id"});
  if (m.pixel_size.Given() && m.units != LengthUnit::kPixel)
    issues.push_back({"pixel_size", "expected only with units = 'px'"});
  if (m.pixel_size.Given() && !(m.pixel_size.si > 0.0))
    issues.push_back({"pixel_size", "expected a positive length per pixel"});
  if (!(m.R > 0.0 && std::isfinite(m.R)))
    issues.push_back({"tube.R",
                      "expected a positive tube radius (file units), or tube.wall_y",
                      {"tube.R", "tube.wall_y"}});
  else if (m.units == LengthUnit::kTubeRadius && std::abs(m.R - 1.0) > 1e-12)
    issues.push_back({"tube.R", "expected 1: units = 'R' measures lengths in tube radii"});
  if (!std::isfinite(m.axis))
    issues.push_back({"tube.axis",
                      "expected the y of the tube axis (file units)",
                      {"tube.axis", "tube.wall_y"}});
  if (m.flow_direction != 1 && m.flow_direction != -1)
    issues.push_back({"flow_direction", "expected +1 or -1"});
  positive_or_absent(m.Ks_over_Gs, "Ks_over_Gs", "expected a positive K_s/G_s");
  positive_or_absent(m.a, "a", "expected a positive capsule radius (file units)");
  positive_or_absent(m.sigma, "sigma", "expected a positive digitisation error (file units)");
  if (m.profiles.empty()) issues.push_back({"profile", "expected at least one [[profile]] table"});
  for (std::size_t i = 0; i < m.profiles.size(); ++i) {
    const ProfileEntry& p = m.profiles[i];
    const std::string at = "profile[" + std::to_string(i + 1) + "]";
    if (p.file.empty()) issues.push_back({at + ".file", "expected the profile's file name"});
    const std::vector<FlowCondition> given = p.FlowConditions();
    const std::vector<std::string> flow_keys{at + ".eps", at + ".Ca", at + ".Q", at + ".mu"};
    if (given.empty())
      issues.push_back(
          {at, "expected a flow condition: eps, or Ca (with Ks_over_Gs), or Q with mu", flow_keys});
    if (given.size() > 1)
      issues.push_back({at,
                        std::string("expected one flow condition, found ") + ToString(given[0]) +
                            " and " + ToString(given[1]),
                        flow_keys});
    positive_or_absent(p.eps, at + ".eps", "expected a positive capillary number");
    positive_or_absent(p.Ca, at + ".Ca", "expected a positive capillary number");
    if (!std::isnan(p.Ca) && std::isnan(m.Ks_over_Gs))
      issues.push_back(
          {at + ".Ca", "expected the capsule-level Ks_over_Gs that relates Ca to eps"});
    if (p.Q.Given() != p.mu.Given())
      issues.push_back({at + (p.Q.Given() ? ".mu" : ".Q"),
                        "expected both the flow rate Q and the viscosity mu"});
    positive_or_absent(p.Q.si, at + ".Q", "expected a positive flow rate");
    positive_or_absent(p.mu.si, at + ".mu", "expected a positive viscosity");
    if (p.Q.Given() && std::isnan(m.RadiusInMetres()))
      issues.push_back({at + ".Q",
                        "a flow rate needs the tube radius in metres: expected units "
                        "'um' or 'mm', or units 'px' with pixel_size"});
  }
  return issues;
}

// Reads the manifest's tables, recording where each key was written and what went wrong.
class Loader {
 public:
  explicit Loader(ManifestResult* result) : r_(result) {}

  // io: the error is a file that cannot be read (a profile file that does not exist).
  void Error(const std::string& key, int line, const std::string& what, bool io = false) {
    r_->errors.push_back({r_->manifest.file, line, key + ": " + what, io});
    error_keys_.push_back(key);
  }
  int Line(std::string key) const {  // where the key, or the nearest enclosing table, was written
    while (true) {
      const auto it = lines_.find(key);
      if (it != lines_.end()) return it->second;
      const std::size_t dot = key.rfind('.');
      if (dot == std::string::npos) return 0;
      key.erase(dot);
    }
  }
  // A rule issue is dropped when the loader already reported a key it reads, one inside it or
  // the table holding it: one mistake, one message.
  bool AlreadyReported(const Issue& issue) const {
    auto inside = [](const std::string& a, const std::string& b) {
      return a.compare(0, b.size() + 1, b + ".") == 0;
    };
    const std::vector<std::string> keys =
        issue.depends_on.empty() ? std::vector<std::string>{issue.key} : issue.depends_on;
    for (const std::string& k : keys)
      for (const std::string& e : error_keys_)
        if (e == k || inside(e, k) || inside(k, e)) return true;
    return false;
  }
  void Record(const std::string& key, int line) { lines_[key] = line; }

 private:
  ManifestResult* r_;
  std::map<std::string, int> lines_;
  std::vector<std::string> error_keys_;
};

// One table's keys: typed getters that report wrong types, and the keys nobody asked for.
class Keys {
 public:
  Keys(const toml::table& t, std::string prefix, Loader* loader)
      : t_(t), prefix_(std::move(prefix)), loader_(loader) {
    if (!prefix_.empty()) loader_->Record(prefix_, LineOf(t_));
  }

  std::string Path(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  int TableLine() const { return LineOf(t_); }

  const toml::node* Take(std::string_view key) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (n) loader_->Record(Path(key), LineOf(*n));
    return n;
  }
  void Missing(std::string_view key, const std::string& expected) {
    // A key missing from the top level has no line to point at.
    loader_->Error(Path(key), prefix_.empty() ? 0 : TableLine(),
                   "missing key: expected " + expected);
  }
  void Invalid(std::string_view key, const toml::node& n, const std::string& what) {
    loader_->Error(Path(key), LineOf(n), what);
  }
  void WrongType(std::string_view key, const toml::node& n, const std::string& expected) {
    Invalid(key, n, "expected " + expected + ", found " + TypeName(n));
  }

  std::optional<std::string> String(std::string_view key, const std::string& expected,
                                    bool required) {
    const toml::node* n = Take(key);
    if (!n) {
      if (required) Missing(key, expected);
      return std::nullopt;
    }
    if (const auto* s = n->as_string()) return s->get();
    WrongType(key, *n, expected);
    return std::nullopt;
  }
  // Integers are accepted as numbers; TOML's nan and inf are not.
  double Number(std::string_view key, const std::string& expected) {
    const toml::node* n = Take(key);
    return n ? ToNumber(key, *n, expected) : kNaN;
  }
  double ToNumber(std::string_view key, const toml::node& n, const std::string& expected) {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) {
      if (std::isfinite(f->get())) return f->get();
      Invalid(key, n, "expected " + expected + ", found nan or inf");
    } else {
      WrongType(key, n, expected);
    }
    return kNaN;
  }
  std::optional<bool> Bool(std::string_view key) {
    const toml::node* n = Take(key);
    if (!n) return std::nullopt;
    if (const auto* b = n->as_boolean()) return b->get();
    WrongType(key, *n, "true or false");
    return std::nullopt;
  }
  // { value = 1.5, unit = "uL/min" }
  Quantity GetQuantity(std::string_view key, const std::vector<UnitFactor>& units) {
    Quantity q;
    const toml::node* n = Take(key);
    if (!n) return q;
    const std::string expected = "{ value = <number>, unit = <one of " + UnitList(units) + "> }";
    const toml::table* t = n->as_table();
    if (!t) {
      WrongType(key, *n, "an inline table " + expected);
      return q;
    }
    Keys inner(*t, Path(key), loader_);
    const double value = inner.Number("value", "a number");
    const std::optional<std::string> unit = inner.String("unit", "one of " + UnitList(units), true);
    if (!inner.Get("value")) inner.Missing("value", "a number");
    inner.RejectUnknown();
    if (std::isnan(value) || !unit) return q;
    const std::string norm = NormaliseUnit(*unit);
    const auto u = std::find_if(units.begin(), units.end(),
                                [&](const UnitFactor& f) { return norm == f.name; });
    if (u == units.end()) {
      inner.Invalid("unit", *inner.Get("unit"),
                    "expected one of " + UnitList(units) + ", found '" + *unit + "'");
      return q;
    }
    q.value = value;
    q.unit = *unit;
    q.si = value * u->si;
    return q;
  }
  const toml::node* Get(std::string_view key) const { return t_.get(key); }

  // An enumerated string: the position of the value in `names`, or -1 (reported unless absent
  // and optional).
  int Choice(std::string_view key, const std::vector<std::string>& names, bool required) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
    const std::optional<std::string> s = String(key, "one of " + list, required);
    if (!s) return -1;
    const auto it = std::find(names.begin(), names.end(), *s);
    if (it != names.end()) return static_cast<int>(it - names.begin());
    Invalid(key, *Get(key), "expected one of " + list + ", found '" + *s + "'");
    return -1;
  }

  // Unknown keys are errors: a misspelt optional key (say "sigme") would otherwise vanish.
  void RejectUnknown() {
    for (auto&& [k, v] : t_)
      if (!used_.count(std::string(k.str())))
        loader_->Error(Path(k.str()), LineOf(v), "unknown key (see docs/formats.md)");
  }

 private:
  const toml::table& t_;
  std::string prefix_;
  Loader* loader_;
  std::set<std::string> used_;
};

void ReadTube(Keys* top, CapsuleManifest* m, Loader* loader) {
  const toml::node* n = top->Take("tube");
  if (!n) {
    top->Missing("tube", "a [tube] table with R and axis, or wall_y");
    return;
  }
  const toml::table* t = n->as_table();
  if (!t) {
    top->WrongType("tube", *n, "a [tube] table");
    return;
  }
  Keys tube(*t, "tube", loader);
  m->R = tube.Number("R", "a positive tube radius (file units)");
  m->axis = tube.Number("axis", "the y of the tube axis (file units)");
  if (const toml::node* w = tube.Take("wall_y")) {
    const toml::array* a = w->as_array();
    if (!a) {
      tube.WrongType("wall_y", *w, "the two walls' y, [y1, y2]");
    } else if (a->size() != 2) {
      tube.Invalid(
          "wall_y", *w,
          "expected the two walls' y, [y1, y2], found " + std::to_string(a->size()) + " values");
    } else {
      const double y1 = tube.ToNumber("wall_y", (*a)[0], "numbers [y1, y2]");
      const double y2 = tube.ToNumber("wall_y", (*a)[1], "numbers [y1, y2]");
      if (tube.Get("R") || tube.Get("axis")) {
        loader->Error("tube", LineOf(*w), "expected either wall_y or R with axis, found both");
      } else if (y1 == y2) {
        loader->Error("tube.wall_y", LineOf(*w), "expected two different wall positions");
      } else if (std::isfinite(y1) && std::isfinite(y2)) {
        m->wall_y = {y1, y2};
        m->R = std::abs(y2 - y1) / 2;
        m->axis = (y1 + y2) / 2;
        loader->Record("tube.R", LineOf(*w));
        loader->Record("tube.axis", LineOf(*w));
      }
    }
  }
  tube.RejectUnknown();
}

// An enumerated key spelt as ToString spells the values; *out is left alone unless it matches.
template <typename Enum, std::size_t N>
void ReadEnum(Keys* keys, std::string_view key, const Enum (&values)[N], bool required, Enum* out) {
  std::vector<std::string> names;
  for (Enum v : values) names.push_back(ToString(v));
  const int k = keys->Choice(key, names, required);
  if (k >= 0) *out = values[k];
}

void ReadProfiles(Keys* top, const fs::path& folder, CapsuleManifest* m, Loader* loader) {
  const toml::node* n = top->Take("profile");
  if (!n) return;  // the rules report "expected at least one [[profile]] table"
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) {
    top->WrongType("profile", *n, "[[profile]] tables");
    return;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    Keys keys(*a->get(i)->as_table(), "profile[" + std::to_string(i + 1) + "]", loader);
    ProfileEntry p;
    p.line = keys.TableLine();
    if (std::optional<std::string> file = keys.String("file", "the profile's file name", true)) {
      p.file = *file;
      p.path = (folder / p.file).string();
      std::error_code ec;
      if (!fs::exists(p.path, ec))
        loader->Error(
            keys.Path("file"), LineOf(*keys.Get("file")),
            "no such file '" + p.path + "': expected a profile file next to the manifest",
            true);
      else if (!fs::is_regular_file(p.path, ec))
        loader->Error(keys.Path("file"), LineOf(*keys.Get("file")),
                      "'" + p.path + "' is not a file: expected a profile file");
    }
    ReadEnum(&keys, "format",
             {ProfileFormat::kAuto, ProfileFormat::kDelimited, ProfileFormat::kWpdCsv,
              ProfileFormat::kWpdJson},
             false, &p.format);
    ReadEnum(&keys, "outline", {Outline::kFull, Outline::kHalf}, true, &p.outline);
    p.eps = keys.Number("eps", "a positive capillary number");
    p.Ca = keys.Number("Ca", "a positive capillary number");
    p.Q = keys.GetQuantity("Q", kFlowRateUnits);
    p.mu = keys.GetQuantity("mu", kViscosityUnits);
    keys.RejectUnknown();
    m->profiles.push_back(std::move(p));
  }
}

}  // namespace

const char* ToString(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kPixel:
      return "px";
    case LengthUnit::kMicrometre:
      return "um";
    case LengthUnit::kMillimetre:
      return "mm";
    case LengthUnit::kTubeRadius:
      return "R";
  }
  return "?";
}

const char* ToString(Outline outline) { return outline == Outline::kFull ? "full" : "half"; }

const char* ToString(FlowCondition condition) {
  switch (condition) {
    case FlowCondition::kEps:
      return "eps";
    case FlowCondition::kCa:
      return "Ca";
    case FlowCondition::kFlowRate:
      return "Q";
  }
  return "?";
}

std::vector<FlowCondition> ProfileEntry::FlowConditions() const {
  std::vector<FlowCondition> given;
  if (!std::isnan(eps)) given.push_back(FlowCondition::kEps);
  if (!std::isnan(Ca)) given.push_back(FlowCondition::kCa);
  if (Q.Given() || mu.Given()) given.push_back(FlowCondition::kFlowRate);
  return given;
}

double CapsuleManifest::RadiusInMetres() const {
  switch (units) {
    case LengthUnit::kMicrometre:
      return R * 1e-6;
    case LengthUnit::kMillimetre:
      return R * 1e-3;
    case LengthUnit::kPixel:
      return pixel_size.Given() ? R * pixel_size.si : kNaN;
    case LengthUnit::kTubeRadius:
      return kNaN;
  }
  return kNaN;
}

bool CapsuleManifest::IsValid(std::string* error) const {
  const std::vector<Issue> issues = CheckRules(*this);
  if (!issues.empty()) *error = issues.front().key + ": " + issues.front().what;
  return issues.empty();
}

ManifestResult ParseManifest(std::string_view text, const std::string& file) {
  ManifestResult r;
  r.manifest.file = file;
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    r.errors.push_back({file, static_cast<int>(e.source().begin.line),
                        "invalid TOML: " + std::string(e.description()), false});
    return r;
  }
  CapsuleManifest& m = r.manifest;
  Loader loader(&r);
  Keys top(root, "", &loader);
  m.id = top.String("id", "the capsule id (a string)", true).value_or("");
  m.source =
      top.String("source", "free text saying where the profiles come from", false).value_or("");
  ReadEnum(&top, "units",
           {LengthUnit::kPixel, LengthUnit::kMicrometre, LengthUnit::kMillimetre,
            LengthUnit::kTubeRadius},
           true, &m.units);
  m.pixel_size = top.GetQuantity("pixel_size", kLengthUnits);
  m.image_y_down = top.Bool("image_y_down").value_or(m.units == LengthUnit::kPixel);
  const int direction = top.Choice("flow_direction", {"+x", "-x"}, true);
  if (direction >= 0) m.flow_direction = direction == 0 ? +1 : -1;
  ReadTube(&top, &m, &loader);
  m.Ks_over_Gs = top.Number("Ks_over_Gs", "a positive K_s/G_s");
  m.a = top.Number("a", "a positive capsule radius (file units)");
  m.sigma = top.Number("sigma", "a positive digitisation error (file units)");
  ReadProfiles(&top, fs::path(file).parent_path(), &m, &loader);
  top.RejectUnknown();
  std::vector<Issue> issues = CheckRules(m);
  issues.erase(std::remove_if(issues.begin(), issues.end(),
                              [&](const Issue& i) { return loader.AlreadyReported(i); }),
               issues.end());
  for (const Issue& issue : issues) loader.Error(issue.key, loader.Line(issue.key), issue.what);
  std::stable_sort(r.errors.begin(), r.errors.end(),
                   [](const ReadError& x, const ReadError& y) { return x.line < y.line; });
  r.ok = r.errors.empty();
  return r;
}

ManifestResult LoadManifest(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  ManifestResult r;
  r.manifest.file = file;
  if (!in || fs::is_directory(file, ec)) {
    r.errors.push_back(
        {file, 0, "cannot be read: expected a capsule manifest (docs/formats.md)", true});
    return r;
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!ec && size > kMaxManifestBytes) {
    r.errors.push_back({file, 0,
                        "file of " + std::to_string(size) + " bytes: expected a capsule manifest "
                        "of at most " + std::to_string(kMaxManifestBytes) + " bytes",
                        false});
    return r;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseManifest(text, file);
}

CapsuleFolder LoadCapsuleFolder(const std::string& folder) {
  CapsuleFolder f;
  ManifestResult m = LoadManifest((fs::path(folder) / kManifestName).string());
  f.errors = std::move(m.errors);
  f.manifest = std::move(m.manifest);
  for (const ProfileEntry& p : f.manifest.profiles) {
    ProfileReadResult read;
    std::error_code ec;
    if (!p.path.empty() && fs::is_regular_file(p.path, ec)) {  // else the manifest said why
      ProfileReadOptions options;
      options.format = p.format;
      read = ReadProfile(p.path, options);
      if (!read.ok) f.errors.push_back(read.error);
    }
    f.profiles.push_back(std::move(read));
  }
  f.ok = f.errors.empty();
  return f;
}

}  // namespace capfit
