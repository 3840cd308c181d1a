#include "data/sweep_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "data/atomic_file.h"
#include "data/fit_state.h"
#include "data/hdf5_writer.h"
#include "inverse/atlas.h"
#include "data/units.h"

namespace capfit {
namespace {

std::vector<double> Descriptors(const CapsuleSolution& s) {
  if (s.status != SolveStatus::kSteady)
    return std::vector<double>(DescriptorNames().size(), std::numeric_limits<double>::quiet_NaN());
  return {s.Lx, s.Ly, s.Lfr, s.Lm, s.Cf, s.Cr, s.T1f, s.T1r, s.T1max, s.lambda1_max, s.dp, s.U,
          s.volume_error};
}

std::vector<double> Parameters(const CapsuleParameters& p) {
  return {AreaModulusRatio(p.law), p.alpha, p.size, p.eps, p.bending};
}

constexpr const char* kBranchFormat = "capfit sweep branch";
constexpr int kBranchVersion = 3;

constexpr int kAtlasVersion = 1;
const char* const kGridNames[4] = {"grid_law_parameter", "grid_alpha", "grid_size", "grid_eps"};

const std::vector<std::string> kParameterNames{"Ks_over_Gs", "alpha", "size", "eps", "bending"};

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

const std::vector<std::string>& DescriptorNames() {
  static const std::vector<std::string> names{"Lx", "Ly", "Lfr", "Lm", "Cf", "Cr", "T1f",
                                              "T1r", "T1max", "lambda1_max", "dp", "U",
                                              "volume_error"};
  return names;
}

SweepTable MakeSweepTable(const std::vector<CapsuleSolution>& rows,
                          const std::vector<int>& branch, int curve_points) {
  SweepTable t;
  t.branch = branch;
  t.atlas.curve_points = std::max(curve_points, 0);
  for (const CapsuleSolution& s : rows) {
    if (t.atlas.curve_points == 0) break;
    const Eigen::Matrix2Xd c = s.status == SolveStatus::kSteady
                                   ? SampleModelProfile(s, t.atlas.curve_points)
                                   : Eigen::Matrix2Xd();
    for (int j = 0; j < t.atlas.curve_points; ++j)
      for (int k = 0; k < 2; ++k)
        t.curves.push_back(c.cols() == t.atlas.curve_points
                               ? c(k, j)
                               : std::numeric_limits<double>::quiet_NaN());
  }
  for (const CapsuleSolution& s : rows) t.nodes = std::max<std::size_t>(t.nodes, s.nodes.cols());
  for (const CapsuleSolution& s : rows) {
    for (double v : Parameters(s.parameters)) t.parameters.push_back(v);
    for (double v : Descriptors(s)) t.descriptors.push_back(v);
    t.law.push_back(LawLabel(s.parameters.law));
    t.status.push_back(ToString(s.status));
    const bool steady =
        s.status == SolveStatus::kSteady && s.nodes.cols() == static_cast<long>(t.nodes);
    for (std::size_t j = 0; j < t.nodes; ++j)
      for (int c = 0; c < 2; ++c)
        t.profiles.push_back(steady ? s.nodes(c, j) : std::numeric_limits<double>::quiet_NaN());
  }
  return t;
}

bool WriteSweepCsv(const std::string& path, const SweepTable& t, std::string* error) {
  std::ostringstream out;
  out << "# capfit sweep: one steady solve per row (empty descriptors when not steady)\n"
      << "# units: " << kUnitsNote << "\n"
      << "law," << Join(kParameterNames) << ",status," << Join(DescriptorNames()) << "\n";
  char buf[64];
  const std::size_t np = kParameterNames.size(), nd = DescriptorNames().size();
  for (std::size_t i = 0; i < t.rows(); ++i) {
    out << t.law[i];
    for (std::size_t j = 0; j < np; ++j) {
      std::snprintf(buf, sizeof buf, ",%.10g", t.parameters[i * np + j]);
      out << buf;
    }
    out << "," << t.status[i];
    for (std::size_t j = 0; j < nd; ++j) {
      const double v = t.descriptors[i * nd + j];
      if (std::isnan(v)) {
        out << ",";
      } else {
        std::snprintf(buf, sizeof buf, ",%.12g", v);
        out << buf;
      }
    }
    out << "\n";
  }
  return WriteFileAtomically(path, out.str(), error);
}

bool WriteSweepHdf5(const std::string& path, const SweepTable& t, std::string* error) {
  return WriteHdf5Atomically(path, [&](H5::H5File& f) {
    StringAttribute(f, "units", kUnitsNote);
    StringAttribute(f, "created_by", t.created_by);
    StringAttribute(f, "fingerprint", t.fingerprint);
    IntAttribute(f, "branches", t.branches);
    IntAttribute(f, "shard_index", t.shard.index);
    IntAttribute(f, "shard_count", t.shard.count);
    const hsize_t n = t.rows();
    const SweepTable::AtlasPart& a = t.atlas;
    const bool atlas = a.curve_points > 0;  // then chunked and compressed
    MatrixDataset(f, "parameters", t.parameters.data(), {n, kParameterNames.size()},
                  Join(kParameterNames), atlas);
    MatrixDataset(f, "descriptors", t.descriptors.data(), {n, DescriptorNames().size()},
                  Join(DescriptorNames()), atlas);
    MatrixDataset(f, "profiles", t.profiles.data(), {n, t.nodes, 2}, "x,r", atlas);
    if (atlas) {
      IntAttribute(f, "atlas_version", kAtlasVersion);
      StringAttribute(f, "tool_version", a.tool_version);
      StringAttribute(f, "law", a.law);
      StringAttribute(f, "preset", a.preset);
      StringAttribute(f, "command", a.command);
      for (int k = 0; k < 4; ++k) DoubleArrayAttribute(f, kGridNames[k], a.grid[k]);
      MatrixDataset(f, "curves", t.curves.data(),
                    {n, static_cast<hsize_t>(a.curve_points), 2}, "x,r", true);
    }
    StringDataset(f, "law", t.law);
    StringDataset(f, "status", t.status);
    IntDataset(f, "branch", t.branch);
  }, error);
}

namespace {

std::string ReadStringAttribute(const H5::H5File& f, const std::string& name) {
  const H5::Attribute a = f.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

std::vector<double> ReadDoubleArrayAttribute(const H5::H5File& f, const std::string& name) {
  const H5::Attribute a = f.openAttribute(name);
  std::vector<double> v(a.getSpace().getSimpleExtentNpoints());
  if (!v.empty()) a.read(H5::PredType::NATIVE_DOUBLE, v.data());
  return v;
}

int ReadIntAttribute(const H5::H5File& f, const std::string& name) {
  const H5::Attribute a = f.openAttribute(name);
  int v = 0;
  a.read(H5::PredType::NATIVE_INT, &v);
  return v;
}

std::vector<hsize_t> Dims(const H5::DataSet& d) {
  const H5::DataSpace space = d.getSpace();
  std::vector<hsize_t> dims(space.getSimpleExtentNdims());
  space.getSimpleExtentDims(dims.data());
  return dims;
}

// A dataset of the expected shape (dims[0] rows; the other dimensions as given, 0: any), read
// as `type` into *out; false with *why otherwise.
template <typename T>
bool ReadNumbers(const H5::H5File& f, const std::string& name, const H5::PredType& type,
                 std::vector<hsize_t> expected, std::vector<T>* out, std::vector<hsize_t>* dims,
                 std::string* why) {
  const H5::DataSet d = f.openDataSet(name);
  *dims = Dims(d);
  bool ok = dims->size() == expected.size();
  for (std::size_t i = 0; ok && i < expected.size(); ++i)
    ok = expected[i] == 0 || (*dims)[i] == expected[i];
  if (!ok) {
    *why = "dataset '" + name + "' has an unexpected shape";
    return false;
  }
  hsize_t size = 1;
  for (hsize_t n : *dims) size *= n;
  out->assign(size, T{});
  if (size > 0) d.read(out->data(), type);
  return true;
}

std::vector<std::string> ReadStrings(const H5::H5File& f, const std::string& name) {
  const H5::DataSet d = f.openDataSet(name);
  const std::vector<hsize_t> dims = Dims(d);
  std::vector<std::string> v;
  if (dims.size() != 1 || dims[0] == 0) return v;
  std::vector<char*> raw(dims[0]);
  const H5::StrType type = Utf8String();
  d.read(raw.data(), type);
  for (char* c : raw) v.emplace_back(c ? c : "");
  H5::DataSet::vlenReclaim(raw.data(), type, d.getSpace());
  return v;
}

}  // namespace

bool ReadSweepHdf5(const std::string& path, SweepTable* table, std::string* error) {
  SweepTable t;
  std::string why;
  try {
    H5::Exception::dontPrint();
    const H5::H5File f(path, H5F_ACC_RDONLY);
    t.created_by = ReadStringAttribute(f, "created_by");
    t.fingerprint = ReadStringAttribute(f, "fingerprint");
    t.branches = ReadIntAttribute(f, "branches");
    t.shard.index = ReadIntAttribute(f, "shard_index");
    t.shard.count = ReadIntAttribute(f, "shard_count");
    t.law = ReadStrings(f, "law");
    t.status = ReadStrings(f, "status");
    const hsize_t n = t.law.size();
    std::vector<hsize_t> dims;
    if (ReadNumbers(f, "branch", H5::PredType::NATIVE_INT, {n}, &t.branch, &dims, &why) &&
        ReadNumbers(f, "parameters", H5::PredType::NATIVE_DOUBLE, {n, kParameterNames.size()},
                    &t.parameters, &dims, &why) &&
        ReadNumbers(f, "descriptors", H5::PredType::NATIVE_DOUBLE,
                    {n, DescriptorNames().size()}, &t.descriptors, &dims, &why) &&
        ReadNumbers(f, "profiles", H5::PredType::NATIVE_DOUBLE, {n, 0, 2}, &t.profiles, &dims,
                    &why)) {
      t.nodes = dims[1];
      if (t.status.size() != n) why = "datasets 'law' and 'status' differ in length";
    }
    if (why.empty() && f.attrExists("atlas_version")) {
      SweepTable::AtlasPart& a = t.atlas;
      if (ReadIntAttribute(f, "atlas_version") != kAtlasVersion) {
        why = "an atlas of another format version than " + std::to_string(kAtlasVersion);
      } else {
        a.tool_version = ReadStringAttribute(f, "tool_version");
        a.law = ReadStringAttribute(f, "law");
        a.preset = ReadStringAttribute(f, "preset");
        a.command = ReadStringAttribute(f, "command");
        for (int k = 0; k < 4; ++k) a.grid[k] = ReadDoubleArrayAttribute(f, kGridNames[k]);
        if (ReadNumbers(f, "curves", H5::PredType::NATIVE_DOUBLE, {n, 0, 2}, &t.curves, &dims,
                        &why))
          a.curve_points = static_cast<int>(dims[1]);
        if (why.empty() && a.curve_points < 2) why = "an atlas with fewer than 2 curve points";
      }
    }
  } catch (const H5::Exception& e) {
    why = "not a sweep.h5 of capfit sweep, or one from a capfit before shards (HDF5: " +
          e.getDetailMsg() + ")";
  }
  if (!why.empty()) {
    if (error) *error = path + ": " + why;
    return false;
  }
  *table = std::move(t);
  return true;
}

bool MergeSweepShards(const std::vector<SweepTable>& shards, const std::vector<std::string>& names,
                      SweepTable* merged, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const auto of = [](const Shard& s) { return "shard " + std::to_string(s.index) + " of " +
                                              std::to_string(s.count); };
  if (shards.empty()) return fail("no shard file to merge");
  const SweepTable& first = shards[0];
  std::map<int, std::size_t> file_of_shard;
  std::size_t per_branch = 0;  // rows per branch, the same in every file
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const SweepTable& s = shards[i];
    std::string why;
    if (!s.shard.IsValid(&why)) return fail(names[i] + ": " + why);
    if (s.branches < 0) return fail(names[i] + ": a negative branch count");
    if (s.fingerprint != first.fingerprint || s.created_by != first.created_by ||
        s.branches != first.branches)
      return fail(names[i] + ": from another sweep than " + names[0] +
                  " (its options or grid differ: attribute 'fingerprint')");
    if (s.atlas.curve_points != first.atlas.curve_points || s.atlas.law != first.atlas.law ||
        s.atlas.preset != first.atlas.preset || s.atlas.tool_version != first.atlas.tool_version)
      return fail(names[i] + ": not the same kind of file as " + names[0] +
                  " (an atlas and a sweep, or atlases of another law, preset, curve points or "
                  "capfit version)");
    if (s.shard.count != first.shard.count)
      return fail(names[i] + " is " + of(s.shard) + " but " + names[0] + " is " + of(first.shard) +
                  ": the files must come from one --shard K/N split");
    const auto [it, fresh] = file_of_shard.emplace(s.shard.index, i);
    if (!fresh)
      return fail(names[it->second] + " and " + names[i] + " are both " + of(s.shard) +
                  " (a duplicated shard)");
    // Its rows: each of its branches once, in order, with equally many rows.
    const std::vector<std::size_t> mine = ShardTasks(s.shard, static_cast<std::size_t>(s.branches));
    std::size_t row = 0;
    for (std::size_t b : mine) {
      std::size_t count = 0;
      while (row + count < s.rows() && s.branch[row + count] == static_cast<int>(b)) ++count;
      if (count == 0)
        return fail(names[i] + ": " + of(s.shard) + " is incomplete: branch " +
                    std::to_string(b) + " is missing (an interrupted run? rerun that shard)");
      if (per_branch == 0) per_branch = count;
      if (count != per_branch)
        return fail(names[i] + ": branch " + std::to_string(b) + " has " + std::to_string(count) +
                    " rows, the other branches " + std::to_string(per_branch));
      row += count;
    }
    if (row != s.rows())
      return fail(names[i] + ": row " + std::to_string(row) + " is of branch " +
                  std::to_string(s.branch[row]) + ", not one of " + of(s.shard) +
                  "'s in order");
  }
  if (file_of_shard.size() != static_cast<std::size_t>(first.shard.count)) {
    std::string missing;
    int listed = 0;
    for (int k = 0; k < first.shard.count && listed < 5; ++k)
      if (!file_of_shard.count(k)) missing += (listed++ ? ", " : "") + std::to_string(k);
    return fail("shard " + missing + (listed == 5 ? ", ..." : "") + " of " +
                std::to_string(first.shard.count) + " missing: " +
                std::to_string(file_of_shard.size()) + " of the " +
                std::to_string(first.shard.count) + " shards given");
  }
  SweepTable t;
  t.created_by = first.created_by;
  t.fingerprint = first.fingerprint;
  t.branches = first.branches;
  t.atlas = first.atlas;
  if (first.shard.index != 0) t.atlas.command = shards[file_of_shard.at(0)].atlas.command;
  const std::size_t nc = 2 * static_cast<std::size_t>(t.atlas.curve_points);
  for (const SweepTable& s : shards) t.nodes = std::max(t.nodes, s.nodes);
  const std::size_t np = kParameterNames.size(), nd = DescriptorNames().size();
  const std::size_t n_shards = static_cast<std::size_t>(first.shard.count);
  for (std::size_t b = 0; b < static_cast<std::size_t>(first.branches); ++b) {
    const SweepTable& s = shards[file_of_shard.at(static_cast<int>(b % n_shards))];
    const std::size_t start = b / n_shards * per_branch;  // its branches are K, K + N, ...
    for (std::size_t r = start; r < start + per_branch; ++r) {
      t.branch.push_back(s.branch[r]);
      t.law.push_back(s.law[r]);
      t.status.push_back(s.status[r]);
      t.parameters.insert(t.parameters.end(), s.parameters.begin() + r * np,
                          s.parameters.begin() + (r + 1) * np);
      t.descriptors.insert(t.descriptors.end(), s.descriptors.begin() + r * nd,
                           s.descriptors.begin() + (r + 1) * nd);
      t.curves.insert(t.curves.end(), s.curves.begin() + r * nc, s.curves.begin() + (r + 1) * nc);
      // A whole run keeps a profile only with the most nodes of all rows (MakeSweepTable).
      if (s.nodes == t.nodes)
        t.profiles.insert(t.profiles.end(), s.profiles.begin() + r * 2 * s.nodes,
                          s.profiles.begin() + (r + 1) * 2 * s.nodes);
      else
        t.profiles.insert(t.profiles.end(), 2 * t.nodes, std::numeric_limits<double>::quiet_NaN());
    }
  }
  *merged = std::move(t);
  return true;
}

bool WriteSweepBranch(const std::string& path, const std::vector<CapsuleSolution>& rows,
                      const std::string& fingerprint, std::string* error) {
  nlohmann::json j;
  j["format"] = kBranchFormat;
  j["format_version"] = kBranchVersion;
  j["fingerprint"] = fingerprint;
  j["rows"] = nlohmann::json::array();
  for (const CapsuleSolution& s : rows) j["rows"].push_back(CapsuleSolutionJson(s));
  return WriteFileAtomically(path, j.dump(1) + "\n", error);
}

bool ReadSweepBranch(const std::string& path, std::vector<CapsuleSolution>* rows,
                     std::string* fingerprint, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = path + ": " + why;
    return false;
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail("not valid JSON (truncated?)");
  if (j.value("format", "") != kBranchFormat || j.value("format_version", 0) != kBranchVersion ||
      !j.contains("fingerprint") || !j["fingerprint"].is_string() || !j.contains("rows") ||
      !j["rows"].is_array())
    return fail(std::string("not a ") + kBranchFormat + " of version " +
                std::to_string(kBranchVersion));
  std::vector<CapsuleSolution> out(j["rows"].size());
  std::string why;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!ParseCapsuleSolution(j["rows"][i], &out[i], &why))
      return fail("row " + std::to_string(i) + ": " + why);
  *rows = std::move(out);
  if (fingerprint) *fingerprint = j["fingerprint"].get<std::string>();
  return true;
}

}  // namespace capfit
