// Building blocks of capfit's HDF5 files (sweep_io, fit_io): UTF-8 variable-length strings (h5py
// reads them as str), scalar attributes, int and row-major double datasets, and the atomic write
// (the file is built under a temporary name in the destination's directory, flushed and renamed,
// so a reader never sees a partial file). Internal to capfit_data: it exposes the HDF5 C++ API,
// whose include path the library keeps private.
#ifndef CAPFIT_DATA_HDF5_WRITER_H_
#define CAPFIT_DATA_HDF5_WRITER_H_

#include <H5Cpp.h>

#include <functional>
#include <string>
#include <vector>

namespace capfit {

H5::StrType Utf8String();
void StringAttribute(H5::H5Object& obj, const std::string& name, const std::string& value);
void DoubleAttribute(H5::H5Object& obj, const std::string& name, double value);
void IntAttribute(H5::H5Object& obj, const std::string& name, int value);
// A 1-d array attribute of doubles.
void DoubleArrayAttribute(H5::H5Object& obj, const std::string& name,
                          const std::vector<double>& values);
// A 1-d dataset of UTF-8 strings.
H5::DataSet StringDataset(H5::Group& g, const std::string& name,
                          const std::vector<std::string>& v);
// A 1-d dataset of ints.
H5::DataSet IntDataset(H5::Group& g, const std::string& name, const std::vector<int>& v);
// prod(dims) doubles in row-major order; `columns` (comma-separated), when not empty, becomes the
// dataset's attribute of that name. `compress`: chunked by whole rows of the first dimension,
// about 64 KiB (8192 doubles) a chunk, and deflated (level 6, after byte shuffling); an empty
// dataset stays contiguous (HDF5 has no chunks of extent 0).
H5::DataSet MatrixDataset(H5::Group& g, const std::string& name, const double* data,
                          const std::vector<hsize_t>& dims, const std::string& columns,
                          bool compress = false);

// Creates path's temporary twin, lets fill() write into it, then flushes and renames it over
// path. H5::Exception from fill() or HDF5 is caught: returns false with *error naming path, and
// nothing is left behind.
bool WriteHdf5Atomically(const std::string& path, const std::function<void(H5::H5File&)>& fill,
                         std::string* error);

}  // namespace capfit

#endif  // CAPFIT_DATA_HDF5_WRITER_H_
