// rb-figure's infrastructure (see figure.hpp): reading analysis results and trajectory state
// points, the gnuplot runner, the summary table and the atomic figure file. The recipes are in
// recipes.cpp.
#include "figure.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <build_info_json.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "command_line.hpp"
#include "geometry.hpp"
#include "hdf5_handle.hpp"
#include "result_writer.hpp"
#include "trajectory.hpp"

namespace rodbead::analyses::figure {

const char* const kHelp =
    R"(rb-figure: one of the paper's figures from analysis results (and trajectories)

usage: rb-figure --figure NAME --in FILE [--in FILE ...] --out FIGURE.h5 [options]

  --figure NAME    the recipe (below)
  --in FILE        an analysis result (root attribute schema = "rodbead-analysis") or an engine
                   trajectory; recognised by content, repeatable, any order
  --out FILE       the figure (HDF5), written atomically
  --title TEXT     title over the figure (default: none)
  --width PX, --height PX   image size (default: the recipe's)
  --pixels PX      side of one snapshot panel (default 480)
  --columns C      snapshot panels per row (default: up to 3)
  --first-letter X panel letter of the first snapshot (default a)
  --series KEY     order-vs-beads: label the curves by phi_r (default) or L
  --panel-a R,B    bands: (Phi_r, Phi_b) of panel (a) (default 0.15,0.25)
  --panel-b R,B    bands: (Phi_r, Phi_b) of panels (b) and (c) (default 0.15,0.10)
  --band-total T   bands: Phi_r + Phi_b of the runs of panels (d) and (e) (default 0.40)
  --band-rods R    bands: Phi_r of the runs of panels (f) and (g) (default 0.15)
  --k K            sound-spectra: k of panel (a), q = k 2 pi / L (default: the result's polar_k)
  --gnuplot PROG   the gnuplot program (default gnuplot, from the PATH)
  --help, --build-info

Recipes (inputs):
  orientation        Fig. 1c-d: C(t) per eps with exp(-t/tau), tau vs eps with tau = A eps^b
                     (one rb-orientation-autocorr result over several eps)
  phase-diagram      Fig. 2a: the phase of each run in the (Phi_b, Phi_r) plane (rb-phase results)
  snapshots          Fig. 2b-f, 5, 8b, 17: top views of the last frame of each trajectory, with
                     the rb-phase label of the run when an rb-phase result covers it
  order-vs-beads     Fig. 3a-b: P vs Phi_b, one curve per rb-order result (seeds averaged);
                     --series L needs the trajectories
  polar-correlation  Fig. 3c: G(r) per run (rb-polar-correlation; trajectories for r / l)
  bands              Fig. 4a-g: rb-band-profile results and their trajectories
  sound-spectra      Fig. 6: S(q, omega), its heat maps, S0 map, S0(q) (rb-structure-factor)
  sound-dispersion   Fig. 7: omega_p(q), widths with beta, polar v_s(theta) (rb-structure-factor)
  number-fluctuations  Fig. 8a: Delta N / sqrt(N) vs N (rb-number-fluctuations results, one per
                     state; trajectories label them; an rb-phase result marks them O or D)
  density-autocorr   Fig. 9: C_sigma(t) / C_sigma(0) with its four fits (rb-density-autocorr)
  order-time         Fig. 12: P(t) of each run (rb-order)

Result: /figure/{png, script, summary, summary_json} as uint8 datasets (h5dump -b exports them),
root attributes figure, caption, title and the options.
)";

std::string build_info() {
  return build_info_json(
      "rb-figure", {"analyses/reader", "analyses/common", "analyses/snapshot", "analyses/figure"});
}

// ---------------------------------------------------------------------------------------------
// Reading results

namespace {

hid_t as_hid(long long id) {
  return static_cast<hid_t>(id);
}

reader::Error error(const std::string& path, const std::string& what) {
  return reader::Error(path + ": " + what);
}

// Opens a dataset of the result file at `path`, or throws naming the file.
h5::Handle open_dataset(long long file, const std::string& path, const std::string& dataset) {
  if (!h5::path_exists(as_hid(file), dataset))
    throw error(path, "no dataset " + dataset);
  return h5::dataset_handle(H5Dopen2(as_hid(file), dataset.c_str(), H5P_DEFAULT));
}

std::size_t element_count(const h5::Handle& dataset) {
  std::size_t n = 1;
  for (auto x : h5::dataset_dims(dataset.get()))
    n *= x;
  return n;
}

} // namespace

Result::Result(const std::string& path) : path_(path) {
  h5::silence_hdf5_errors();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw error(path, "cannot open as HDF5");
  file_ = f;
  try {
    if (!has_attribute("/", "schema") || text("/", "schema") != "rodbead-analysis")
      throw error(path, "not an analysis result (no root attribute schema = rodbead-analysis)");
    analysis_ = text("/", "analysis");
    const auto list = nlohmann::json::parse(text("/", "inputs"), nullptr, false);
    if (list.is_array())
      for (const auto& item : list)
        if (item.is_string())
          inputs_.push_back(item.get<std::string>());
  } catch (...) {
    H5Fclose(f);
    file_ = -1;
    throw;
  }
}

Result::~Result() {
  if (file_ >= 0)
    H5Fclose(as_hid(file_));
}

bool Result::has(const std::string& object) const {
  return h5::path_exists(as_hid(file_), object);
}

std::vector<std::uint64_t> Result::dims(const std::string& dataset) const {
  h5::Handle d = open_dataset(file_, path_, dataset);
  const auto dims = h5::dataset_dims(d.get());
  return {dims.begin(), dims.end()};
}

std::vector<double> Result::doubles(const std::string& dataset) const {
  h5::Handle d = open_dataset(file_, path_, dataset);
  const std::size_t n = element_count(d);
  std::vector<double> out(n);
  if (n > 0 && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw error(path_, "cannot read " + dataset + " as numbers");
  return out;
}

std::vector<std::string> Result::strings(const std::string& dataset) const {
  h5::Handle d = open_dataset(file_, path_, dataset);
  const std::size_t n = element_count(d);
  h5::Handle file_type = h5::type_handle(H5Dget_type(d.get()));
  if (H5Tget_class(file_type.get()) != H5T_STRING || H5Tis_variable_str(file_type.get()) <= 0)
    throw error(path_, dataset + " is not a variable-length string dataset");
  h5::Handle type = h5::type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5Tget_cset(file_type.get()));
  std::vector<char*> raw(n, nullptr);
  if (n > 0 && H5Dread(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0)
    throw error(path_, "cannot read " + dataset + " as strings");
  std::vector<std::string> out;
  for (char* s : raw) {
    out.emplace_back(s != nullptr ? s : "");
    H5free_memory(s);
  }
  return out;
}

bool Result::has_attribute(const std::string& object, const std::string& name) const {
  if (object != "/" && !has(object))
    return false;
  return H5Aexists_by_name(as_hid(file_), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

double Result::number(const std::string& object, const std::string& name) const {
  if (!has_attribute(object, name))
    throw error(path_, "no attribute " + name + " on " + object);
  h5::Handle a = h5::attribute_handle(
      H5Aopen_by_name(as_hid(file_), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw error(path_, "attribute " + name + " on " + object + " is not a number");
  return v;
}

double Result::number_or(const std::string& object, const std::string& name,
                         double fallback) const {
  return has_attribute(object, name) ? number(object, name) : fallback;
}

std::string Result::text(const std::string& object, const std::string& name) const {
  if (!has_attribute(object, name))
    throw error(path_, "no attribute " + name + " on " + object);
  h5::Handle a = h5::attribute_handle(
      H5Aopen_by_name(as_hid(file_), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  try {
    return h5::read_string_attribute(a.get());
  } catch (const std::exception& e) {
    throw error(path_, "attribute " + name + " on " + object + ": " + e.what());
  }
}

std::size_t Result::count(const std::string& prefix) const {
  std::size_t k = 0;
  while (has(prefix + std::to_string(k)))
    ++k;
  return k;
}

// ---------------------------------------------------------------------------------------------
// Trajectories

std::string file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

State read_state(const std::string& path) {
  const reader::Trajectory t(path);
  State s;
  s.path = path;
  s.name = file_name(path);
  s.box_mm = t.box_length();
  s.rods = t.rods();
  s.beads = t.beads();
  s.frames = t.frames();
  if (s.rods > 0)
    s.rod_length_mm = t.rod_geometry().length;
  const auto& scene = t.scene();
  if (scene.contains("rod") && scene["rod"].contains("length"))
    s.rod_length_mm = scene["rod"]["length"].get<double>();
  s.box_L = s.box_mm / s.rod_length_mm;
  s.phi_r = t.rod_area_fraction();
  s.phi_b = t.bead_area_fraction();
  const auto nominal = [&](const char* species) -> std::optional<double> {
    if (!scene.contains(species))
      return std::nullopt;
    const auto& g = scene[species];
    if (g.contains("count") && !g["count"].is_null())
      return std::nullopt;
    if (g.contains("area_fraction") && g["area_fraction"].is_number())
      return g["area_fraction"].get<double>();
    return std::nullopt;
  };
  s.nominal_phi_r = nominal("rods");
  s.nominal_phi_b = nominal("beads");
  if (s.rods == 0)
    s.nominal_phi_r = 0.0;
  if (s.beads == 0)
    s.nominal_phi_b = 0.0;
  const auto& times = t.times();
  if (!times.empty())
    s.duration = times.back() - times.front();
  if (scene.contains("noise") && scene["noise"].contains("eps"))
    s.eps = scene["noise"]["eps"].get<double>();
  if (scene.contains("boundary")) {
    const auto& b = scene["boundary"];
    if (b.contains("type") && b["type"].is_string())
      s.boundary = b["type"].get<std::string>();
    if (b.contains("outer_diameter") && b["outer_diameter"].is_number())
      s.outer_diameter = b["outer_diameter"].get<double>();
    if (b.contains("inner_diameter") && b["inner_diameter"].is_number())
      s.inner_diameter = b["inner_diameter"].get<double>();
  }
  if (s.outer_diameter <= 0)
    s.outer_diameter = s.box_mm;
  if (scene.contains("initial") && scene["initial"].contains("type"))
    s.initial = scene["initial"]["type"].get<std::string>();
  s.seed = t.seed();
  s.final_polar_order = std::nan("");
  if (s.rods > 0 && s.frames > 0) {
    double x = 0, y = 0;
    for (const auto& axis : t.read_rods(s.frames - 1, reader::kOrientation).orientation) {
      const auto n = reader::in_plane_direction(axis);
      x += n[0];
      y += n[1];
    }
    s.final_polar_order = std::hypot(x, y) / static_cast<double>(s.rods);
  }
  return s;
}

std::vector<const Result*> Inputs::of(const std::string& analysis) const {
  std::vector<const Result*> out;
  for (const auto& r : results)
    if (r->analysis() == analysis)
      out.push_back(r.get());
  return out;
}

const State* Inputs::state(const std::string& recorded) const {
  const std::string name = file_name(recorded);
  for (const auto& s : trajectories)
    if (s.name == name)
      return &s;
  return nullptr;
}

const State* Inputs::state_of(const Result& r, std::size_t k) const {
  return k < r.inputs().size() ? state(r.inputs()[k]) : nullptr;
}

Inputs open_inputs(const std::vector<std::string>& paths) {
  h5::silence_hdf5_errors();
  Inputs in;
  std::vector<std::string> seen;
  for (const auto& path : paths) {
    // One stored file can reach a figure through two inputs (two stage instances with one
    // cache key, e.g. a state point in two sweeps): use it once.
    if (std::find(seen.begin(), seen.end(), file_name(path)) != seen.end())
      continue;
    seen.push_back(file_name(path));
    bool is_result = false;
    {
      const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      if (f < 0)
        throw error(path, "cannot open as HDF5");
      is_result = H5Aexists_by_name(f, "/", "schema", H5P_DEFAULT) > 0;
      H5Fclose(f);
    }
    if (is_result)
      in.results.push_back(std::make_unique<Result>(path));
    else
      in.trajectories.push_back(read_state(path));
  }
  return in;
}

// ---------------------------------------------------------------------------------------------
// Text helpers

namespace {

std::string format(const char* fmt, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
}

} // namespace

std::string gp(double v) {
  return std::isfinite(v) ? format("%.9g", v) : "NaN";
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    out += c;
    if (c == '\'')
      out += '\'';
  }
  return out + "'";
}

std::string datablock(const std::string& name, const std::vector<std::vector<double>>& columns) {
  std::string out = "$" + name + " << EOD\n";
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (const auto& c : columns)
    if (c.size() != rows)
      throw std::logic_error("datablock " + name + ": columns of different lengths");
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      if (j > 0)
        out += ' ';
      out += gp(columns[j][i]);
    }
    out += '\n';
  }
  return out + "EOD\n";
}

std::string sig(double v, int digits) {
  if (!std::isfinite(v))
    return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string with_error(double v, double e) {
  if (!std::isfinite(v))
    return "n/a";
  if (!std::isfinite(e) || e <= 0)
    return sig(v, 4);
  // Two significant digits of the error, the value to the same decimal place.
  const int place = static_cast<int>(std::floor(std::log10(e))) - 1;
  const int decimals = std::max(0, -place);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.*f ± %.*f", decimals, v, decimals, e);
  return buffer;
}

std::string Summary::markdown() const {
  std::string out = "| quantity | value |\n|---|---|\n";
  for (const auto& [q, v] : rows)
    out += "| " + q + " | " + v + " |\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// gnuplot

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A temporary folder, removed with everything in it when the object dies.
struct TempDir {
  std::string path;
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "rb-figure-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot create a temporary folder in " +
                               std::filesystem::temp_directory_path().string());
    path = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

} // namespace

std::string render_gnuplot(const std::string& body, int width, int height,
                           const std::string& program, std::string* script) {
  const std::string full = "# rb-figure: run `gnuplot THIS_FILE` to redraw figure.png\n"
                           "set encoding utf8\n"
                           "set terminal pngcairo enhanced size " +
                           std::to_string(width) + "," + std::to_string(height) +
                           " font 'DejaVu Sans,11' linewidth 1.5\n"
                           "set output 'figure.png'\n" +
                           body + "unset multiplot\nunset output\n";
  if (script != nullptr)
    *script = full;
  const TempDir dir;
  {
    std::ofstream out(dir.path + "/figure.gp", std::ios::binary);
    out << full;
    if (!out)
      throw std::runtime_error("cannot write the gnuplot script in " + dir.path);
  }
  const pid_t child = fork();
  if (child < 0)
    throw std::runtime_error("cannot start " + program);
  if (child == 0) {
    if (chdir(dir.path.c_str()) != 0)
      _exit(126);
    if (std::freopen("gnuplot.err", "w", stderr) == nullptr ||
        std::freopen("/dev/null", "w", stdout) == nullptr)
      _exit(126);
    execlp(program.c_str(), program.c_str(), "figure.gp", static_cast<char*>(nullptr));
    std::fprintf(stderr, "cannot execute %s\n", program.c_str());
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0)
    if (errno != EINTR)
      throw std::runtime_error("waiting for " + program + " failed");
  const std::string err = read_file(dir.path + "/gnuplot.err");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string tail = err.size() > 1500 ? err.substr(err.size() - 1500) : err;
    throw std::runtime_error(
        program + " failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
        (WEXITSTATUS(status) == 127 ? "; is gnuplot installed?" : "") + "): " + tail);
  }
  std::string png = read_file(dir.path + "/figure.png");
  if (png.size() < 8 || png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0)
    throw std::runtime_error(program + " wrote no PNG: " + err);
  return png;
}

// ---------------------------------------------------------------------------------------------
// The command

namespace {

std::vector<double> pair_option(const reader::CommandLine& cl, const std::string& name,
                                const std::vector<double>& fallback) {
  if (!cl.has(name))
    return fallback;
  const std::string text = cl.text(name);
  const auto comma = text.find(',');
  char* end = nullptr;
  std::vector<double> out;
  if (comma != std::string::npos) {
    const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
    const double x = std::strtod(a.c_str(), &end);
    if (!a.empty() && *end == '\0') {
      const double y = std::strtod(b.c_str(), &end);
      if (!b.empty() && *end == '\0')
        out = {x, y};
    }
  }
  if (out.size() != 2)
    throw std::invalid_argument("option " + name + ": '" + text + "' is not PHI_R,PHI_B");
  return out;
}

void write_bytes(hid_t file, const std::string& path, const std::string& bytes) {
  const hsize_t n = bytes.size();
  h5::Handle space = h5::space_handle(H5Screate_simple(1, &n, nullptr));
  h5::Handle dcpl = h5::untracked_dataset_plist();
  h5::Handle d = h5::dataset_handle(H5Dcreate2(file, path.c_str(), H5T_NATIVE_UINT8, space.get(),
                                               H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!d.valid() || (n > 0 && H5Dwrite(d.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                       bytes.data()) < 0))
    throw std::runtime_error("cannot write dataset " + path);
}

} // namespace

void run_command(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--figure"},
                                {"--in", true},
                                {"--out"},
                                {"--title"},
                                {"--width"},
                                {"--height"},
                                {"--pixels"},
                                {"--columns"},
                                {"--first-letter"},
                                {"--series"},
                                {"--panel-a"},
                                {"--panel-b"},
                                {"--band-total"},
                                {"--band-rods"},
                                {"--k"},
                                {"--gnuplot"}});
  Options o;
  o.recipe = cl.text("--figure");
  const auto names = recipe_names();
  if (std::find(names.begin(), names.end(), o.recipe) == names.end())
    throw std::invalid_argument("unknown figure '" + o.recipe + "' (see --help)");
  const auto& inputs = cl.all("--in");
  if (inputs.empty())
    throw std::invalid_argument("at least one --in is required (see --help)");
  const std::string out_path = cl.text("--out");
  o.title = cl.text("--title", "");
  o.width = static_cast<int>(cl.integer("--width", 0));
  o.height = static_cast<int>(cl.integer("--height", 0));
  o.pixels = static_cast<int>(cl.integer("--pixels", o.pixels));
  o.columns = static_cast<int>(cl.integer("--columns", 0));
  o.first_letter = cl.text("--first-letter", o.first_letter);
  o.series = cl.text("--series", o.series);
  o.panel_a = pair_option(cl, "--panel-a", o.panel_a);
  o.panel_b = pair_option(cl, "--panel-b", o.panel_b);
  o.band_total = cl.number("--band-total", o.band_total);
  o.band_rods = cl.number("--band-rods", o.band_rods);
  o.k = cl.number("--k", 0);
  o.gnuplot = cl.text("--gnuplot", o.gnuplot);
  if (o.width < 0 || o.height < 0 || o.width > 20000 || o.height > 20000 || o.pixels < 16 ||
      o.pixels > 8000 || o.columns < 0 || o.k < 0)
    throw std::invalid_argument("an image size, --columns or --k is out of range");
  if (o.first_letter.size() != 1 || o.first_letter[0] < 'a' || o.first_letter[0] > 'z')
    throw std::invalid_argument("--first-letter must be one letter a-z");
  if (o.series != "phi_r" && o.series != "L")
    throw std::invalid_argument("--series must be phi_r or L");

  const Inputs in = open_inputs(inputs);
  const Figure fig = make_figure(o, in);

  const std::string part = out_path + ".part-" + std::to_string(getpid());
  try {
    {
      ResultWriter w(part, "figure", build_info(), inputs);
      w.parameter("figure", o.recipe);
      w.parameter("caption", fig.caption);
      w.parameter("title", o.title);
      w.parameter("options", nlohmann::json{{"width", o.width},
                                            {"height", o.height},
                                            {"pixels", o.pixels},
                                            {"columns", o.columns},
                                            {"first_letter", o.first_letter},
                                            {"series", o.series},
                                            {"panel_a", o.panel_a},
                                            {"panel_b", o.panel_b},
                                            {"band_total", o.band_total},
                                            {"band_rods", o.band_rods},
                                            {"k", o.k},
                                            {"gnuplot", o.gnuplot}}
                                 .dump());
      w.commit();
    }
    {
      h5::Handle f = h5::file_handle(H5Fopen(part.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
      if (!f.valid())
        throw std::runtime_error(part + ": cannot reopen");
      h5::ensure_groups(f.get(), "/figure");
      write_bytes(f.get(), "/figure/png", fig.png);
      write_bytes(f.get(), "/figure/script", fig.script);
      write_bytes(f.get(), "/figure/summary", fig.summary.markdown());
      write_bytes(f.get(), "/figure/summary_json", fig.summary.values.dump(1) + "\n");
      if (H5Fflush(f.get(), H5F_SCOPE_GLOBAL) < 0)
        throw std::runtime_error(part + ": cannot flush");
    }
    std::filesystem::rename(part, out_path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(part, ignored);
    throw;
  }
}

} // namespace rodbead::analyses::figure
