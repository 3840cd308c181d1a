#include "data/sweep_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "data/atomic_file.h"
#include "data/fit_state.h"
#include "data/hdf5_writer.h"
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
constexpr int kBranchVersion = 1;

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

bool WriteSweepCsv(const std::string& path, const std::vector<CapsuleSolution>& rows,
                   std::string* error) {
  std::ostringstream out;
  out << "# capfit sweep: one steady solve per row (empty descriptors when not steady)\n"
      << "# units: " << kUnitsNote << "\n"
      << "law," << Join(kParameterNames) << ",status," << Join(DescriptorNames()) << "\n";
  char buf[64];
  for (const CapsuleSolution& s : rows) {
    out << LawLabel(s.parameters.law);
    for (double v : Parameters(s.parameters)) {
      std::snprintf(buf, sizeof buf, ",%.10g", v);
      out << buf;
    }
    out << "," << ToString(s.status);
    for (double v : Descriptors(s)) {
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

bool WriteSweepHdf5(const std::string& path, const std::vector<CapsuleSolution>& rows,
                    const std::string& created_by, std::string* error) {
  return WriteHdf5Atomically(path, [&](H5::H5File& f) {
    StringAttribute(f, "units", kUnitsNote);
    StringAttribute(f, "created_by", created_by);
    const hsize_t n = rows.size();
    std::vector<double> params, desc, profiles;
    std::vector<std::string> laws, status;
    hsize_t nodes = 0;
    for (const CapsuleSolution& s : rows) nodes = std::max<hsize_t>(nodes, s.nodes.cols());
    for (const CapsuleSolution& s : rows) {
      for (double v : Parameters(s.parameters)) params.push_back(v);
      for (double v : Descriptors(s)) desc.push_back(v);
      laws.push_back(LawLabel(s.parameters.law));
      status.push_back(ToString(s.status));
      const bool steady = s.status == SolveStatus::kSteady && s.nodes.cols() == static_cast<long>(nodes);
      for (hsize_t j = 0; j < nodes; ++j)
        for (int c = 0; c < 2; ++c)
          profiles.push_back(steady ? s.nodes(c, j) : std::numeric_limits<double>::quiet_NaN());
    }
    MatrixDataset(f, "parameters", params.data(), {n, kParameterNames.size()},
                  Join(kParameterNames));
    MatrixDataset(f, "descriptors", desc.data(), {n, DescriptorNames().size()},
                  Join(DescriptorNames()));
    MatrixDataset(f, "profiles", profiles.data(), {n, nodes, 2}, "x,r");
    StringDataset(f, "law", laws);
    StringDataset(f, "status", status);
  }, error);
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
