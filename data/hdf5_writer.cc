#include "data/hdf5_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace capfit {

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

void DoubleAttribute(H5::H5Object& obj, const std::string& name, double value) {
  H5::Attribute a =
      obj.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void IntAttribute(H5::H5Object& obj, const std::string& name, int value) {
  H5::Attribute a = obj.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_INT, &value);
}

void DoubleArrayAttribute(H5::H5Object& obj, const std::string& name,
                          const std::vector<double>& values) {
  const hsize_t dims[1] = {values.size()};
  H5::Attribute a = obj.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims));
  if (!values.empty()) a.write(H5::PredType::NATIVE_DOUBLE, values.data());
}

namespace {

// Without the objects' creation and modification times, equal content gives equal bytes (a
// resumed sweep's file is then identical to an uninterrupted run's).
H5::DSetCreatPropList Untimed() {
  H5::DSetCreatPropList p;
  H5Pset_obj_track_times(p.getId(), false);
  return p;
}

}  // namespace

H5::DataSet StringDataset(H5::Group& g, const std::string& name,
                          const std::vector<std::string>& v) {
  const hsize_t dims[1] = {v.size()};
  const H5::StrType t = Utf8String();
  H5::DataSet d = g.createDataSet(name, t, H5::DataSpace(1, dims), Untimed());
  std::vector<const char*> ptrs;
  for (const std::string& s : v) ptrs.push_back(s.c_str());
  if (!v.empty()) d.write(ptrs.data(), t);
  return d;
}

H5::DataSet IntDataset(H5::Group& g, const std::string& name, const std::vector<int>& v) {
  const hsize_t dims[1] = {v.size()};
  H5::DataSet d =
      g.createDataSet(name, H5::PredType::NATIVE_INT, H5::DataSpace(1, dims), Untimed());
  if (!v.empty()) d.write(v.data(), H5::PredType::NATIVE_INT);
  return d;
}

H5::DataSet MatrixDataset(H5::Group& g, const std::string& name, const double* data,
                          const std::vector<hsize_t>& dims, const std::string& columns,
                          bool compress) {
  hsize_t size = 1;
  for (hsize_t n : dims) size *= n;
  H5::DSetCreatPropList p = Untimed();
  if (compress && size > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min(dims[0], std::max<hsize_t>(1, 8192 / (size / dims[0])));
    p.setChunk(static_cast<int>(chunk.size()), chunk.data());
    p.setShuffle();
    p.setDeflate(6);
  }
  H5::DataSet d = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE,
                                  H5::DataSpace(static_cast<int>(dims.size()), dims.data()), p);
  if (size > 0) d.write(data, H5::PredType::NATIVE_DOUBLE);
  if (!columns.empty()) StringAttribute(d, "columns", columns);
  return d;
}

bool WriteHdf5Atomically(const std::string& path, const std::function<void(H5::H5File&)>& fill,
                         std::string* error) {
  const std::string tmp = path + ".tmp";
  try {
    H5::Exception::dontPrint();
    H5::H5File f(tmp, H5F_ACC_TRUNC);
    fill(f);
    f.close();
  } catch (const H5::Exception& e) {
    std::remove(tmp.c_str());
    if (error) *error = path + ": HDF5 error: " + e.getDetailMsg();
    return false;
  }
  // HDF5's close leaves the data in the OS cache; as WriteFileAtomically, sync before the rename.
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    if (error)
      *error = path + (synced ? ": cannot rename the finished file into place"
                              : ": cannot flush the finished file");
    return false;
  }
  return true;
}

}  // namespace capfit
