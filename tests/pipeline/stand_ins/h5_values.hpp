#pragma once
// The one-dataset HDF5 files the stand-in stages exchange: /values (f64 [n]) and a root attribute
// "provenance" holding a JSON text. Header-only; used by the test stand-ins and the fixture.
#include <hdf5.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rodbead::stand_in {

inline std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value ? std::string(value) : fallback;
}

// Appends one line to $RB_TEST_COUNT_FILE (if set), so tests can count executions independently
// of the index under test.
inline void count_execution(const std::string& line) {
  const std::string file = env_or("RB_TEST_COUNT_FILE", "");
  if (file.empty())
    return;
  std::ofstream(file, std::ios::app) << line << "\n";
}

inline void sleep_ms(long ms) {
  if (ms > 0) {
    timespec pause{ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&pause, nullptr);
  }
}

// die_mid_write: writes half the data, flushes it to disk and kills the process with SIGKILL.
inline void write_values(const std::string& path, const std::vector<double>& values,
                         const std::string& provenance, bool die_mid_write = false) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot create " + path);
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t dataset =
      H5Dcreate2(file, "values", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (die_mid_write) {
    const hsize_t start = 0, half = n / 2 + 1;
    const hid_t memory = H5Screate_simple(1, &half, nullptr);
    H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &half, nullptr);
    H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, values.data());
    H5Fflush(file, H5F_SCOPE_GLOBAL);
    std::raise(SIGKILL);
  }
  H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t text = H5Tcopy(H5T_C_S1);
  H5Tset_size(text, provenance.size() + 1);
  const hid_t attribute = H5Acreate2(file, "provenance", text, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attribute, text, provenance.c_str());
  H5Aclose(attribute);
  H5Tclose(text);
  H5Sclose(scalar);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Fclose(file);
}

inline std::vector<double> read_values(const std::string& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot open " + path);
  const hid_t dataset = H5Dopen2(file, "values", H5P_DEFAULT);
  const hid_t space = H5Dget_space(dataset);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<double> values(n);
  H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(file);
  return values;
}

inline std::string build_info(const std::string& executable, const std::string& identity) {
  return "{\"executable\":\"" + executable +
         "\",\"version\":\"test\",\"git_sha\":\"none\",\"compiler\":\"test\",\"flags\":\"\","
         "\"source_hashes\":{\"stand_in\":\"" +
         identity + "\"},\"identity\":\"" + identity + "\"}";
}

} // namespace rodbead::stand_in
