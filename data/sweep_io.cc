#include "data/sweep_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "data/atomic_file.h"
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

}  // namespace capfit
