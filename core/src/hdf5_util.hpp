#pragma once
// Thin RAII and helper layer over the HDF5 C API for the engine's files: handles that close
// themselves, string and numeric attributes, extendible per-frame series, and creation property
// lists with time tracking off (identical content gives identical bytes).
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rodbead::h5 {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Owns one HDF5 identifier and closes it with the right function.
class Handle {
public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what);
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  void reset();

private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::string& path); // truncates
Handle open_file(const std::string& path, bool writable);
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& path);

void write_attribute(hid_t object, const std::string& name, const std::string& value);
void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, std::int64_t value);
void write_attribute(hid_t object, const std::string& name, const std::vector<int>& values);
void write_attribute(hid_t object, const std::string& name, const std::vector<std::string>& values);
std::string read_string_attribute(hid_t object, const std::string& name);
std::int64_t read_int_attribute(hid_t object, const std::string& name);

// A fixed-size dataset (e.g. ids, masses).
template <class T>
void write_array(hid_t parent, const std::string& name, const std::vector<T>& values,
                 const std::string& unit = "");
template <class T> std::vector<T> read_array(hid_t parent, const std::string& name);

// A dataset growing by one frame at a time along its first axis: shape [T][row...].
class Series {
public:
  Series() = default;
  // Creates `name` under `parent` with per-frame shape `row` (empty for scalars).
  template <class T>
  static Series create(hid_t parent, const std::string& name, const std::vector<hsize_t>& row,
                       const std::string& unit, int compression);
  template <class T> static Series open(hid_t parent, const std::string& name);
  template <class T> void append(const T* frame);
  void truncate(hsize_t frames);
  hsize_t frames() const { return frames_; }

private:
  Handle dataset_;
  hid_t type_ = -1;
  std::vector<hsize_t> row_;
  hsize_t frames_ = 0;
};

} // namespace rodbead::h5
