#pragma once
// rb-figure: turns analysis results (and, where a figure shows particles or needs a run's state
// point, trajectories) into one of the paper's figures. The recipe (--figure NAME) knows which
// datasets of which analyses it plots; the plot is rendered by gnuplot (pngcairo), or by Cairo
// for the snapshot panels, and the result file holds everything needed to see and check it:
// /figure/png (the PNG bytes), /figure/script (the complete gnuplot script with the plotted data
// inline, so `gnuplot script.gp` redraws it), /figure/summary (a two-column markdown table of the
// measured numbers: exponents, speeds, phase labels) and /figure/summary_json (the same numbers,
// machine-readable), all as uint8 datasets so `h5dump -b` exports them verbatim.
//
// Inputs are recognised by content, not by order: an analysis result carries the root attribute
// schema = "rodbead-analysis" and its analysis name; anything else must be an engine trajectory.
// A result is matched to the trajectories it was computed from by file name (its `inputs` root
// attribute or `/runs/<k>` `input` attribute against the names of the trajectories given), since
// the pipeline's store names every file by its unique cache key.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace rodbead::analyses::figure {

extern const char* const kHelp;
std::string build_info();

// An analysis result opened read-only.
class Result {
public:
  explicit Result(const std::string& path); // throws reader::Error if it is not a result
  ~Result();
  Result(const Result&) = delete;
  Result& operator=(const Result&) = delete;

  const std::string& path() const { return path_; }
  const std::string& analysis() const { return analysis_; }
  const std::vector<std::string>& inputs() const { return inputs_; } // as recorded
  bool has(const std::string& object) const;
  std::vector<double> doubles(const std::string& dataset) const; // integers converted
  std::vector<std::uint64_t> dims(const std::string& dataset) const;
  std::vector<std::string> strings(const std::string& dataset) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  double number(const std::string& object, const std::string& name) const; // throws if absent
  double number_or(const std::string& object, const std::string& name, double fallback) const;
  std::string text(const std::string& object, const std::string& name) const;
  // Number of groups prefix0, prefix1, ... (e.g. "/runs/").
  std::size_t count(const std::string& prefix) const;

private:
  std::string path_, analysis_;
  std::vector<std::string> inputs_;
  long long file_ = -1; // hid_t
};

// What a figure needs to know about one trajectory, without reading its frames.
struct State {
  std::string path, name; // name: the file name (the store's cache key)
  double box_mm = 0, rod_length_mm = 4.5, box_L = 0; // box_L = box_mm / rod length
  double phi_r = 0, phi_b = 0;                        // from the particle counts
  std::optional<double> nominal_phi_r, nominal_phi_b; // the scene's area_fraction, when given
  std::size_t rods = 0, beads = 0, frames = 0;
  double duration = 0, eps = 0;
  std::string boundary = "none", initial = "random";
  double outer_diameter = 0, inner_diameter = 0;
  std::uint64_t seed = 0;
  double final_polar_order = 0; // P at the last frame (NaN without rods)
  double target_phi_r() const { return nominal_phi_r.value_or(phi_r); }
  double target_phi_b() const { return nominal_phi_b.value_or(phi_b); }
};
State read_state(const std::string& path);

// File name of a path ("/a/b/c.h5" -> "c.h5").
std::string file_name(const std::string& path);

struct Inputs {
  std::vector<State> trajectories;
  std::vector<std::unique_ptr<Result>> results;
  std::vector<const Result*> of(const std::string& analysis) const;
  // The trajectory whose file name equals that of `recorded` (a path a result recorded).
  const State* state(const std::string& recorded) const;
  // The trajectory of input k of a result (its `inputs` root attribute).
  const State* state_of(const Result& r, std::size_t k = 0) const;
};
Inputs open_inputs(const std::vector<std::string>& paths);

// Text helpers for the gnuplot scripts and the summaries.
std::string gp(double v);                   // a data value: %.9g, "NaN" when not finite
std::string quoted(const std::string& text); // a gnuplot single-quoted string
std::string datablock(const std::string& name, const std::vector<std::vector<double>>& columns);
std::string sig(double v, int digits = 3);  // %.{digits}g, "n/a" when not finite
std::string with_error(double v, double e); // "0.123 ± 0.004" (error to 2 significant digits)

struct Summary {
  std::vector<std::pair<std::string, std::string>> rows; // quantity, value
  nlohmann::json values = nlohmann::json::object();
  void add(const std::string& quantity, const std::string& value) {
    rows.emplace_back(quantity, value);
  }
  std::string markdown() const; // | quantity | value | table
};

struct Options {
  std::string recipe, title, gnuplot = "gnuplot";
  int width = 0, height = 0; // 0: the recipe's default
  int pixels = 480;          // side of one snapshot panel
  int columns = 0;           // snapshot panels per row (0: up to 3)
  std::string first_letter = "a";
  std::string series = "phi_r"; // order-vs-beads: curves labelled by phi_r or L
  std::vector<double> panel_a{0.15, 0.25}, panel_b{0.15, 0.10}; // bands: state points (a), (b-c)
  double band_total = 0.40, band_rods = 0.15; // bands: the families of (d-e) and (f-g)
  double k = 0; // sound-spectra: the k of panel (a) (0: the result's polar_k)
};

struct Figure {
  std::string script; // complete gnuplot script (empty for Cairo-drawn figures)
  std::string png;
  std::string caption;
  Summary summary;
};

// gnuplot header (terminal, output) + body; runs `program` on it in a temporary folder and
// returns the PNG. Throws with gnuplot's stderr when it fails. *script receives the full script.
std::string render_gnuplot(const std::string& body, int width, int height,
                           const std::string& program, std::string* script);

// The recipes; throws std::invalid_argument when the inputs do not fit the recipe.
std::vector<std::string> recipe_names();
Figure make_figure(const Options& options, const Inputs& inputs);

// The command: rb-figure --figure NAME --in FILE [--in ...] --out FIGURE.h5 [options].
void run_command(int argc, const char* const* argv);

} // namespace rodbead::analyses::figure
