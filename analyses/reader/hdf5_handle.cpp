// Implementation of the shared HDF5 helpers (see hdf5_handle.hpp).
#include "hdf5_handle.hpp"

#include <stdexcept>

namespace rodbead::h5 {

void silence_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

bool path_exists(hid_t file, const std::string& path) {
  if (path.empty() || path[0] != '/')
    return false;
  std::string prefix;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = path.find('/', start);
    prefix += '/';
    prefix.append(path, start, end - start);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (end == std::string::npos)
      break;
    start = end + 1;
  }
  return true;
}

std::vector<hsize_t> dataset_dims(hid_t dataset) {
  Handle space = space_handle(H5Dget_space(dataset));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0)
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::string read_string_attribute(hid_t attribute) {
  Handle type = type_handle(H5Aget_type(attribute));
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw std::runtime_error("not a string attribute");
  // The memory type takes the file type's character set: HDF5 1.10 converts no string between
  // ASCII and UTF-8, so a UTF-8 attribute read as ASCII fails with "no conversion path".
  const H5T_cset_t cset = H5Tget_cset(type.get());
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle memtype = type_handle(H5Tcopy(H5T_C_S1));
    H5Tset_size(memtype.get(), H5T_VARIABLE);
    H5Tset_cset(memtype.get(), cset);
    char* text = nullptr;
    if (H5Aread(attribute, memtype.get(), &text) < 0 || text == nullptr)
      throw std::runtime_error("unreadable string attribute");
    std::string out(text);
    H5free_memory(text);
    return out;
  }
  // One byte more than stored, so that a NULLPAD or SPACEPAD string of full length keeps its last
  // character when HDF5 converts it to a NUL-terminated one.
  const std::size_t size = H5Tget_size(type.get());
  std::string out(size + 1, '\0');
  Handle memtype = type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(memtype.get(), size + 1);
  H5Tset_cset(memtype.get(), cset);
  if (H5Aread(attribute, memtype.get(), out.data()) < 0)
    throw std::runtime_error("unreadable string attribute");
  out.resize(out.find('\0'));
  return out;
}

Handle untracked_group_plist() {
  Handle plist = plist_handle(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(plist.get(), false);
  return plist;
}

Handle untracked_dataset_plist() {
  Handle plist = plist_handle(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(plist.get(), false);
  return plist;
}

void ensure_groups(hid_t file, const std::string& path) {
  std::string prefix;
  std::size_t start = 1;
  Handle gcpl = untracked_group_plist();
  while (start <= path.size()) {
    const std::size_t end = path.find('/', start);
    prefix += '/';
    prefix.append(path, start, end - start);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      Handle group =
          group_handle(H5Gcreate2(file, prefix.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
      if (!group.valid())
        throw std::runtime_error("cannot create group " + prefix);
    }
    if (end == std::string::npos)
      break;
    start = end + 1;
  }
}

} // namespace rodbead::h5
