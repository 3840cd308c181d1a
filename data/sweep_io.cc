#include "data/sweep_io.h"

#include <H5Cpp.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "data/atomic_file.h"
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

H5::StrType Utf8String() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

void StringAttribute(H5::H5Object& obj, const std::string& name, const std::string& value) {
  const H5::StrType t = Utf8String();
  H5::Attribute a = obj.createAttribute(name, t, H5::DataSpace(H5S_SCALAR));
  a.write(t, value);
}

void StringDataset(H5::H5File& f, const std::string& name, const std::vector<std::string>& v) {
  const hsize_t dims[1] = {v.size()};
  const H5::StrType t = Utf8String();
  H5::DataSet d = f.createDataSet(name, t, H5::DataSpace(1, dims));
  std::vector<const char*> ptrs;
  for (const std::string& s : v) ptrs.push_back(s.c_str());
  if (!v.empty()) d.write(ptrs.data(), t);
}

void MatrixDataset(H5::H5File& f, const std::string& name, const std::vector<double>& data,
                   std::vector<hsize_t> dims, const std::string& columns) {
  H5::DataSet d = f.createDataSet(name, H5::PredType::NATIVE_DOUBLE,
                                  H5::DataSpace(static_cast<int>(dims.size()), dims.data()));
  if (!data.empty()) d.write(data.data(), H5::PredType::NATIVE_DOUBLE);
  if (!columns.empty()) StringAttribute(d, "columns", columns);
}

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
  const std::string tmp = path + ".tmp";
  try {
    H5::Exception::dontPrint();
    H5::H5File f(tmp, H5F_ACC_TRUNC);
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
    MatrixDataset(f, "parameters", params, {n, kParameterNames.size()}, Join(kParameterNames));
    MatrixDataset(f, "descriptors", desc, {n, DescriptorNames().size()}, Join(DescriptorNames()));
    MatrixDataset(f, "profiles", profiles, {n, nodes, 2}, "x,r");
    StringDataset(f, "law", laws);
    StringDataset(f, "status", status);
    f.close();
  } catch (const H5::Exception& e) {
    std::remove(tmp.c_str());
    if (error) *error = path + ": HDF5 error: " + e.getDetailMsg();
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    if (error) *error = path + ": cannot rename the finished file into place";
    return false;
  }
  return true;
}

}  // namespace capfit
