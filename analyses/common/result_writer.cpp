// Writes an analysis result atomically (temp file + rename; see result_writer.hpp).
#include "result_writer.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rodbead::analyses {
namespace {

using h5::Handle;

std::runtime_error write_error(const std::string& path, const std::string& what) {
  return std::runtime_error(path + ": cannot write " + what);
}

std::string parent_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
}

} // namespace

ResultWriter::ResultWriter(const std::string& out_path, const std::string& analysis,
                           const std::string& build_info, const std::vector<std::string>& inputs)
    : out_path_(out_path), temp_path_(out_path + ".tmp-" + std::to_string(getpid())) {
  h5::silence_hdf5_errors();
  Handle fcpl = h5::plist_handle(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(fcpl.get(), false);
  file_ = h5::file_handle(H5Fcreate(temp_path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT));
  if (!file_.valid())
    throw write_error(out_path, "(cannot create " + temp_path_ + ")");
  attribute("/", "schema", "rodbead-analysis");
  attribute("/", "schema_version", std::int64_t{kResultSchemaVersion});
  attribute("/", "analysis", analysis);
  attribute("/", "inputs", nlohmann::json(inputs).dump());
  attribute("/", "build_info", build_info);
}

ResultWriter::~ResultWriter() {
  if (committed_)
    return;
  file_.reset();
  std::remove(temp_path_.c_str());
}

hid_t ResultWriter::object(const std::string& path) {
  if (path != "/")
    h5::ensure_groups(file_.get(), path);
  const hid_t id = H5Oopen(file_.get(), path.c_str(), H5P_DEFAULT);
  if (id < 0)
    throw write_error(out_path_, "object " + path);
  return id;
}

void ResultWriter::attribute(const std::string& path, const std::string& name, double value) {
  Handle target(object(path), H5Oclose);
  Handle space = h5::space_handle(H5Screate(H5S_SCALAR));
  Handle attr = h5::attribute_handle(H5Acreate2(target.get(), name.c_str(), H5T_NATIVE_DOUBLE,
                                                space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    throw write_error(out_path_, "attribute " + name);
}

void ResultWriter::attribute(const std::string& path, const std::string& name, std::int64_t value) {
  Handle target(object(path), H5Oclose);
  Handle space = h5::space_handle(H5Screate(H5S_SCALAR));
  Handle attr = h5::attribute_handle(H5Acreate2(target.get(), name.c_str(), H5T_NATIVE_INT64,
                                                space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0)
    throw write_error(out_path_, "attribute " + name);
}

void ResultWriter::attribute(const std::string& path, const std::string& name,
                             const std::string& value) {
  Handle target(object(path), H5Oclose);
  Handle type = h5::type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space = h5::space_handle(H5Screate(H5S_SCALAR));
  Handle attr = h5::attribute_handle(
      H5Acreate2(target.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  const char* text = value.c_str();
  if (H5Awrite(attr.get(), type.get(), &text) < 0)
    throw write_error(out_path_, "attribute " + name);
}

void ResultWriter::write_dataset(const std::string& path, hid_t type, const void* data,
                                 std::size_t count, const std::string& unit,
                                 std::vector<std::uint64_t> dims) {
  if (dims.empty())
    dims = {count};
  std::size_t product = 1;
  for (auto d : dims)
    product *= d;
  if (product != count)
    throw write_error(out_path_, path + " (shape does not match data)");
  if (parent_of(path) != "/")
    h5::ensure_groups(file_.get(), parent_of(path));
  std::vector<hsize_t> extent(dims.begin(), dims.end());
  Handle space = h5::space_handle(H5Screate_simple(extent.size(), extent.data(), nullptr));
  Handle dcpl = h5::untracked_dataset_plist();
  Handle dataset = h5::dataset_handle(H5Dcreate2(file_.get(), path.c_str(), type, space.get(),
                                                 H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!dataset.valid() ||
      (count > 0 && H5Dwrite(dataset.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
    throw write_error(out_path_, "dataset " + path);
  if (!unit.empty())
    attribute(path, "unit", unit);
}

void ResultWriter::dataset(const std::string& path, const std::vector<double>& values,
                           const std::string& unit, std::vector<std::uint64_t> dims) {
  write_dataset(path, H5T_NATIVE_DOUBLE, values.data(), values.size(), unit, std::move(dims));
}

void ResultWriter::dataset(const std::string& path, const std::vector<std::int64_t>& values,
                           const std::string& unit, std::vector<std::uint64_t> dims) {
  write_dataset(path, H5T_NATIVE_INT64, values.data(), values.size(), unit, std::move(dims));
}

void ResultWriter::strings(const std::string& path, const std::vector<std::string>& values) {
  Handle type = h5::type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  std::vector<const char*> pointers;
  for (const auto& v : values)
    pointers.push_back(v.c_str());
  write_dataset(path, type.get(), pointers.data(), pointers.size(), "", {});
}

void ResultWriter::commit() {
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0)
    throw write_error(out_path_, "(flush)");
  file_.reset();
  std::error_code error;
  std::filesystem::rename(temp_path_, out_path_, error);
  if (error) {
    std::remove(temp_path_.c_str());
    throw write_error(out_path_, "(rename: " + error.message() + ")");
  }
  committed_ = true;
}

} // namespace rodbead::analyses
