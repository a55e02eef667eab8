#pragma once
// The one HDF5 result file each analysis writes. It is written to a temporary file beside the
// destination and renamed into place by commit(), so a reader never sees a half-written result
// and a failed run leaves nothing behind (the destructor removes an uncommitted temporary).
// Every object is created with time tracking off, so equal results give equal bytes; the root
// carries the attributes schema = "rodbead-analysis", schema_version, analysis, inputs (the
// input file names, as a JSON array) and build_info, plus one attribute per parameter.
#include <cstdint>
#include <string>
#include <vector>

#include "hdf5_handle.hpp"

namespace rodbead::analyses {

inline constexpr int kResultSchemaVersion = 1;

class ResultWriter {
public:
  ResultWriter(const std::string& out_path, const std::string& analysis,
               const std::string& build_info, const std::vector<std::string>& inputs);
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  // Attributes on an object ("/" or a group path; missing groups are created).
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, std::int64_t value);
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, const char* value) {
    attribute(object, name, std::string(value));
  }
  // Shorthand for attributes of the root: the analysis parameters.
  template <typename T> void parameter(const std::string& name, const T& value) {
    attribute("/", name, value);
  }

  // A dataset of the given shape (default: 1-D); the product of dims must equal values.size().
  // Missing parent groups are created. A unit, when given, is stored as attribute "unit".
  void dataset(const std::string& path, const std::vector<double>& values,
               const std::string& unit = "", std::vector<std::uint64_t> dims = {});
  void dataset(const std::string& path, const std::vector<std::int64_t>& values,
               const std::string& unit = "", std::vector<std::uint64_t> dims = {});
  void strings(const std::string& path, const std::vector<std::string>& values);

  // Closes the file and renames it onto out_path.
  void commit();

private:
  hid_t object(const std::string& path);
  void write_dataset(const std::string& path, hid_t type, const void* data, std::size_t count,
                     const std::string& unit, std::vector<std::uint64_t> dims);
  std::string out_path_, temp_path_;
  h5::Handle file_;
  bool committed_ = false;
};

} // namespace rodbead::analyses
