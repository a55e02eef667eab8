#pragma once
// Small RAII and helper layer over the HDF5 C API, shared by the trajectory reader, the result
// writer and the synthetic-trajectory writer of the tests. HDF5 identifiers leak easily on the
// error paths of hand-written C code; owning each one in a Handle closes it whatever happens.
#include <hdf5.h>

#include <string>
#include <utility>
#include <vector>

namespace rodbead::h5 {

// Owns one hid_t and closes it with the matching H5*close function.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      close_ = other.close_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_ != nullptr)
      close_(id_);
    id_ = H5I_INVALID_HID;
  }

private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

inline Handle file_handle(hid_t id) {
  return {id, H5Fclose};
}
inline Handle group_handle(hid_t id) {
  return {id, H5Gclose};
}
inline Handle dataset_handle(hid_t id) {
  return {id, H5Dclose};
}
inline Handle space_handle(hid_t id) {
  return {id, H5Sclose};
}
inline Handle type_handle(hid_t id) {
  return {id, H5Tclose};
}
inline Handle attribute_handle(hid_t id) {
  return {id, H5Aclose};
}
inline Handle plist_handle(hid_t id) {
  return {id, H5Pclose};
}

// Silences HDF5's own error-stack printing: callers report errors with their own context.
void silence_hdf5_errors();

// True when every component of an absolute path like "/a/b/c" exists (no error printed).
bool path_exists(hid_t file, const std::string& path);

// Extent of a dataset, outermost first.
std::vector<hsize_t> dataset_dims(hid_t dataset);

// A variable- or fixed-length string attribute, read as std::string.
std::string read_string_attribute(hid_t attribute);

// Object creation properties with time tracking off, so equal content gives equal bytes.
Handle untracked_group_plist();
Handle untracked_dataset_plist();

// Creates the groups along "/a/b/c" that are missing (all of them, c included).
void ensure_groups(hid_t file, const std::string& path);

} // namespace rodbead::h5
