#pragma once
// A small writer of synthetic trajectories in exactly the layout of docs/h5md.md, so that every
// analysis can be tested on inputs with known answers (aligned rods, random headings, planted
// rotational diffusion, Poisson positions) without running the engine. Frames are appended one at
// a time, so benchmarks can write files larger than memory. Also what the analysis tests share to
// run a command or an executable and read its result back.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hdf5_handle.hpp"
#include "trajectory.hpp"

namespace rodbead::synthetic {

// The paper's rod (Fig. 1b): 13 spheres, 7 of 1.1 mm, 3 of 0.88 mm, 3 of 0.72 mm diameter, centres
// uniformly spaced with the end spheres tangent to the ends of a 4.5 mm rod; the projected area is
// measured on a fine grid (about 4.12 mm^2). Mass and inertia are nominal (unused by analyses).
reader::RodGeometry paper_rod_geometry();

struct SyntheticHeader {
  double box_length = 100; // mm
  double gap = 1.2;        // mm
  std::size_t rods = 0, beads = 0;
  double bead_radius = 0.4; // mm
  nlohmann::json scene = nlohmann::json::object();
  std::uint64_t seed = 1;
  reader::RodGeometry rod_geometry = paper_rod_geometry();
  int deflate_level = 0; // the engine compresses; tests skip it (zlib set-up per chunk is slow)
  std::string creator = "rodbead"; // another name makes a file the reader must reject
};

// Appends frames. Missing fields of a frame are written as zeros (orientation as +x); positions
// are wrapped into [0, L) in x and y, and when the frame has no image field the image counts are
// computed from the unwrapped positions given.
class SyntheticWriter {
public:
  SyntheticWriter(const std::string& path, const SyntheticHeader& header);
  void add_frame(std::int64_t step, double time, const reader::SpeciesFrame& rods,
                 const reader::SpeciesFrame& beads = {});
  void close() { file_.reset(); }

private:
  void write_species(const std::string& group, std::size_t count, std::size_t frame,
                     const reader::SpeciesFrame& data);
  SyntheticHeader header_;
  h5::Handle file_;
  std::size_t frames_ = 0;
};

// A uniquely named path in the temporary directory, removed by nobody (tests clean up).
std::string temp_path(const std::string& stem);

// Deletes one link (dataset or group) from a written file, to make a deliberately broken input.
void remove_object(const std::string& path, const std::string& object);

// Calls an analysis command (e.g. order::run_command) with argv = {"rb-test", args...}.
void call_command(const std::function<void(int, const char* const*)>& command,
                  const std::vector<std::string>& args);

// Runs build/bin/<tool> (beside this test's build/tests folder) with `args` (appended to the
// shell command line), its standard output discarded, and returns its exit status (-1 when it
// did not exit normally).
int run_tool(const std::string& tool, const std::string& args);

// Reading back an analysis result: a whole dataset, and a numeric or string attribute.
std::vector<double> read_dataset(const std::string& path, const std::string& dataset);
double read_number_attribute(const std::string& path, const std::string& object,
                             const std::string& name);
std::string read_text_attribute(const std::string& path, const std::string& object,
                                const std::string& name);

// Headings at angles theta: (cos, sin, 0).
std::vector<reader::Vec3> headings(const std::vector<double>& theta);

} // namespace rodbead::synthetic
