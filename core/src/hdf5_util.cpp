// HDF5 helpers; see hdf5_util.hpp.
#include "hdf5_util.hpp"

#include <numeric>

namespace rodbead::h5 {
namespace {

template <class T> hid_t native();
template <> hid_t native<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <> hid_t native<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <> hid_t native<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <> hid_t native<std::uint64_t>() {
  return H5T_NATIVE_UINT64;
}

Handle untimed(hid_t cls) {
  Handle plist(H5Pcreate(cls), H5Pclose, "property list");
  H5Pset_obj_track_times(plist, false);
  return plist;
}

Handle string_type(std::size_t length) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(type, std::max<std::size_t>(1, length));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  return type;
}

void put_attribute(hid_t object, const std::string& name, hid_t type, hid_t space,
                   const void* data) {
  if (H5Aexists(object, name.c_str()) > 0)
    H5Adelete(object, name.c_str());
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "attribute " + name);
  if (H5Awrite(attr, type, data) < 0)
    throw Error("cannot write attribute " + name);
}

} // namespace

Handle::Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
  if (id < 0)
    throw Error("HDF5: cannot open or create " + what);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_)
    close_(id_);
  id_ = -1;
}

Handle create_file(const std::string& path) {
  Handle fcpl = untimed(H5P_FILE_CREATE);
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT), H5Fclose, path);
}

Handle open_file(const std::string& path, bool writable) {
  return Handle(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT),
                H5Fclose, path);
}

Handle create_group(hid_t parent, const std::string& name) {
  Handle gcpl = untimed(H5P_GROUP_CREATE);
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose,
                "group " + name);
}

Handle open_group(hid_t parent, const std::string& name) {
  return Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose, "group " + name);
}

bool exists(hid_t parent, const std::string& path) {
  std::size_t start = 0;
  while (true) { // H5Lexists needs every intermediate link to exist
    const std::size_t slash = path.find('/', start);
    const std::string prefix = path.substr(0, slash);
    if (H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (slash == std::string::npos)
      return true;
    start = slash + 1;
  }
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type = string_type(value.size());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  put_attribute(object, name, type, space, value.data());
}

void write_attribute(hid_t object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  put_attribute(object, name, H5T_NATIVE_DOUBLE, space, &value);
}

void write_attribute(hid_t object, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  put_attribute(object, name, H5T_NATIVE_INT64, space, &value);
}

void write_attribute(hid_t object, const std::string& name, const std::vector<int>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  put_attribute(object, name, H5T_NATIVE_INT, space, values.data());
}

void write_attribute(hid_t object, const std::string& name,
                     const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values)
    width = std::max(width, v.size());
  std::string packed(width * values.size(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    packed.replace(i * width, values[i].size(), values[i]);
  Handle type = string_type(width);
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  put_attribute(object, name, type, space, packed.data());
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
  Handle type(H5Aget_type(attr), H5Tclose, "attribute type");
  std::string value(H5Tget_size(type), '\0');
  if (H5Aread(attr, type, value.data()) < 0)
    throw Error("cannot read attribute " + name);
  return value.substr(0, value.find('\0'));
}

std::int64_t read_int_attribute(hid_t object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute " + name);
  std::int64_t value = 0;
  if (H5Aread(attr, H5T_NATIVE_INT64, &value) < 0)
    throw Error("cannot read attribute " + name);
  return value;
}

template <class T>
void write_array(hid_t parent, const std::string& name, const std::vector<T>& values,
                 const std::string& unit) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  Handle dcpl = untimed(H5P_DATASET_CREATE);
  Handle set(H5Dcreate2(parent, name.c_str(), native<T>(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose, "dataset " + name);
  if (n && H5Dwrite(set, native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw Error("cannot write dataset " + name);
  if (!unit.empty())
    write_attribute(set, "unit", unit);
}

template <class T> std::vector<T> read_array(hid_t parent, const std::string& name) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "dataset " + name);
  Handle space(H5Dget_space(set), H5Sclose, "dataspace");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> values(std::size_t(std::max<hssize_t>(n, 0)));
  if (n > 0 && H5Dread(set, native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw Error("cannot read dataset " + name);
  return values;
}

template <class T>
Series Series::create(hid_t parent, const std::string& name, const std::vector<hsize_t>& row,
                      const std::string& unit, int compression) {
  Series s;
  s.type_ = native<T>();
  s.row_ = row;
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{1};
  for (hsize_t d : row)
    dims.push_back(d), max.push_back(d), chunk.push_back(std::max<hsize_t>(d, 1));
  if (row.empty())
    chunk[0] = 1024; // scalar series: many frames per chunk
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), max.data()), H5Sclose, "dataspace");
  Handle dcpl = untimed(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
  if (compression > 0) {
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, unsigned(compression));
  }
  s.dataset_ =
      Handle(H5Dcreate2(parent, name.c_str(), s.type_, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose, "dataset " + name);
  if (!unit.empty())
    write_attribute(s.dataset_, "unit", unit);
  return s;
}

template <class T> Series Series::open(hid_t parent, const std::string& name) {
  Series s;
  s.type_ = native<T>();
  s.dataset_ = Handle(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "dataset " + name);
  Handle space(H5Dget_space(s.dataset_), H5Sclose, "dataspace");
  std::vector<hsize_t> dims(std::size_t(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  s.frames_ = dims[0];
  s.row_.assign(dims.begin() + 1, dims.end());
  return s;
}

template <class T> void Series::append(const T* frame) {
  std::vector<hsize_t> dims{frames_ + 1}, start{frames_}, count{1};
  for (hsize_t d : row_)
    dims.push_back(d), start.push_back(0), count.push_back(d);
  if (H5Dset_extent(dataset_, dims.data()) < 0)
    throw Error("cannot extend a dataset");
  Handle file_space(H5Dget_space(dataset_), H5Sclose, "dataspace");
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle memory(H5Screate_simple(int(count.size()), count.data(), nullptr), H5Sclose, "dataspace");
  if (H5Dwrite(dataset_, type_, memory, file_space, H5P_DEFAULT, frame) < 0)
    throw Error("cannot write a frame");
  ++frames_;
}

void Series::truncate(hsize_t frames) {
  std::vector<hsize_t> dims{frames};
  for (hsize_t d : row_)
    dims.push_back(d);
  if (H5Dset_extent(dataset_, dims.data()) < 0)
    throw Error("cannot truncate a dataset");
  frames_ = frames;
}

template void write_array(hid_t, const std::string&, const std::vector<double>&,
                          const std::string&);
template void write_array(hid_t, const std::string&, const std::vector<std::int64_t>&,
                          const std::string&);
template void write_array(hid_t, const std::string&, const std::vector<std::int32_t>&,
                          const std::string&);
template void write_array(hid_t, const std::string&, const std::vector<std::uint64_t>&,
                          const std::string&);
template std::vector<double> read_array(hid_t, const std::string&);
template std::vector<std::int64_t> read_array(hid_t, const std::string&);
template std::vector<std::uint64_t> read_array(hid_t, const std::string&);
template Series Series::create<double>(hid_t, const std::string&, const std::vector<hsize_t>&,
                                       const std::string&, int);
template Series Series::create<std::int64_t>(hid_t, const std::string&, const std::vector<hsize_t>&,
                                             const std::string&, int);
template Series Series::create<std::int32_t>(hid_t, const std::string&, const std::vector<hsize_t>&,
                                             const std::string&, int);
template Series Series::open<double>(hid_t, const std::string&);
template Series Series::open<std::int64_t>(hid_t, const std::string&);
template Series Series::open<std::int32_t>(hid_t, const std::string&);
template void Series::append(const double*);
template void Series::append(const std::int64_t*);
template void Series::append(const std::int32_t*);

} // namespace rodbead::h5
