// rb-structure-factor: static and dynamic structure factors of the transverse orientation field
// (paper section 3.1.4, Figs. 6 and 7): S0(q), S(q, omega), peak positions and widths, sound
// speeds and the exponents alpha and beta, along chosen angles to the flock, plus a polar plot of
// v_s(theta) at one |q| and a map of S0(qx, qy). Definitions in structure_factor.hpp.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "grid.hpp"
#include "result_writer.hpp"
#include "structure_factor.hpp"
#include "trajectory.hpp"

namespace {

using namespace rodbead;
using namespace rodbead::analyses;
namespace sf = rodbead::analyses::structure_factor;

const char* kHelp = R"(rb-structure-factor --in TRAJ.h5 [--in ...] --out RESULT.h5 [options]

Transverse orientation structure factors of an ordered (flocking) run, as in the paper's section
3.1.4: dp(q,t) = sum_i n_perp_i exp(-i q.R_i), S0(q) = <|dp|^2>_t / N and S(q,omega) =
<|dp(q,omega)|^2> / N (Hann-windowed Welch transform, int S d omega/2pi = S0), with n_perp the
heading component normal to the run's time-averaged flock direction. q runs over the lattice
vectors (2 pi/L)(m,n) nearest to k (2 pi/L) along each angle to the flock, k = 1..k_max. Peaks:
the highest at omega > 0 (wave along +q) and at omega < 0 (along -q), their full widths at half
maximum, v_s = omega_p / q; fits S0 ~ q^-alpha and width ~ q^beta over k in [fit-kmin, fit-kmax].
Several --in are averaged (same frame spacing; q matched by angle to the flock and k).

Options:
  --in FILE            trajectory (repeatable)
  --out FILE           result (HDF5), written atomically
  --angles LIST        angles to the flock in degrees, comma-separated (default 0,60,90)
  --k-max K            largest k (default round(L / 2 l): q up to pi / l, l the rod length)
  --fit-kmin K, --fit-kmax K   k range of the alpha and beta fits (default 1 and k-max)
  --polar-k K          k of the polar plot v_s(theta) (default round(2.5 L / (2 pi l)),
                       the paper's q = 2.5 / l; 0 for none)
  --polar-angles P     angles in [0, 180) degrees for the polar plot (default 12; each gives
                       theta and theta + 180 from its two peaks)
  --map-k M            S0 map over |m|, |n| <= M (default 16; 0 for none), lab frame
  --window W           Welch window in frames (default a quarter of the frames used)
  --padding P          zero padding factor (default 4)
  --peak-threshold F   a peak must reach F times the spectrum's maximum (default 0.1)
  --blocks B           blocks for the error of S0 (default 10)
  --first F, --stride S   frames used: F, F+S, ... (default 0 and 1)
  --help, --build-info

Cost: O(N (Q + 4 k_max)) per frame for Q wavevectors in the series and the map; memory 16 Q T
bytes for the time series of Q wavevectors over T frames.
)";

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

struct Options {
  std::vector<std::string> inputs;
  std::string out;
  std::vector<double> angles; // rad, to the flock
  long k_max = 0, fit_kmin = 1, fit_kmax = 0, polar_k = 0, polar_angles = 12, map_k = 16;
  long window = 0, padding = 4, blocks = 10, first = 0, stride = 1;
  double peak_threshold = 0.1;
};

std::vector<double> parse_angles(const std::string& list) {
  std::vector<double> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const double deg = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0')
      throw std::invalid_argument("--angles: '" + item + "' is not a number of degrees");
    out.push_back(deg * kPi / 180);
  }
  if (out.empty())
    throw std::invalid_argument("--angles: empty list");
  return out;
}

Options parse(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in", true},
                                {"--out"},
                                {"--angles"},
                                {"--k-max"},
                                {"--fit-kmin"},
                                {"--fit-kmax"},
                                {"--polar-k"},
                                {"--polar-angles"},
                                {"--map-k"},
                                {"--window"},
                                {"--padding"},
                                {"--peak-threshold"},
                                {"--blocks"},
                                {"--first"},
                                {"--stride"}});
  Options o;
  o.inputs = cl.all("--in");
  if (o.inputs.empty())
    throw std::invalid_argument("option --in is required (see --help)");
  o.out = cl.text("--out");
  o.angles = parse_angles(cl.text("--angles", "0,60,90"));
  const reader::Trajectory first(o.inputs.front());
  if (first.rods() == 0)
    throw std::invalid_argument(first.path() + ": no rods");
  const double L = first.box_length(), l = first.rod_geometry().length;
  o.k_max = cl.integer("--k-max", std::lround(L / (2 * l)));
  o.fit_kmin = cl.integer("--fit-kmin", 1);
  o.fit_kmax = cl.integer("--fit-kmax", o.k_max);
  o.polar_k = cl.integer("--polar-k", std::lround(2.5 * L / (2 * kPi * l)));
  o.polar_angles = cl.integer("--polar-angles", 12);
  o.map_k = cl.integer("--map-k", 16);
  o.window = cl.integer("--window", 0);
  o.padding = cl.integer("--padding", 4);
  o.peak_threshold = cl.number("--peak-threshold", 0.1);
  o.blocks = cl.integer("--blocks", 10);
  o.first = cl.integer("--first", 0);
  o.stride = cl.integer("--stride", 1);
  if (o.k_max < 1 || o.fit_kmin < 1 || o.fit_kmax < o.fit_kmin || o.polar_k < 0 ||
      o.polar_angles < 1 || o.map_k < 0 || o.window < 0 || o.padding < 1 || o.blocks < 2 ||
      o.first < 0 || o.stride < 1 || !(o.peak_threshold > 0 && o.peak_threshold < 1))
    throw std::invalid_argument("an option is out of range (see --help)");
  return o;
}

// The wavevector sets of one run, built around its flock direction.
struct QSets {
  std::vector<std::vector<Wavevector>> directions; // one list per requested angle
  std::vector<Wavevector> polar;                   // one per polar angle
  std::vector<Wavevector> map;                     // |m|, |n| <= map_k, q != 0
  std::vector<Wavevector> series() const {         // directions then polar, in order
    std::vector<Wavevector> all;
    for (const auto& d : directions)
      all.insert(all.end(), d.begin(), d.end());
    all.insert(all.end(), polar.begin(), polar.end());
    return all;
  }
};

QSets build_qsets(const Options& o, const Vec2& flock, double L) {
  const double base = std::atan2(flock[1], flock[0]);
  QSets s;
  for (double theta : o.angles) {
    s.directions.push_back(lattice_wavevectors_along(base + theta, static_cast<int>(o.k_max), L));
  }
  for (long a = 0; o.polar_k > 0 && a < o.polar_angles; ++a) {
    const double theta = base + kPi * static_cast<double>(a) / static_cast<double>(o.polar_angles);
    const double k = static_cast<double>(o.polar_k);
    s.polar.push_back(lattice_wavevector(static_cast<int>(std::lround(k * std::cos(theta))),
                                         static_cast<int>(std::lround(k * std::sin(theta))), L));
  }
  for (int n = -static_cast<int>(o.map_k); n <= o.map_k; ++n)
    for (int m = -static_cast<int>(o.map_k); m <= o.map_k; ++m)
      s.map.push_back(lattice_wavevector(m, n, L)); // q = 0 included: its n_perp sum, for shape
  return s;
}

// Everything measured on one run.
struct Run {
  Vec2 flock{};
  double polar_order = 0, dt = 0;
  std::size_t rods = 0, frames = 0;
  double box_length = 0;
  QSets q;
  std::vector<Wavevector> series_q;         // q.series()
  std::vector<std::vector<Complex>> series; // [q][t], in the order of series_q
  std::vector<double> map_s0;               // <|dp|^2>/N on the map
};

std::vector<std::size_t> selected_frames(const Options& o, const reader::Trajectory& traj) {
  std::vector<std::size_t> frames;
  for (std::size_t t = o.first; t < traj.frames(); t += o.stride)
    frames.push_back(t);
  if (frames.size() < 8)
    throw std::invalid_argument(traj.path() + ": " + std::to_string(frames.size()) +
                                " frames selected, at least 8 are needed");
  return frames;
}

double frame_spacing(const reader::Trajectory& traj, const std::vector<std::size_t>& frames) {
  const auto& time = traj.times();
  const double dt = (time[frames.back()] - time[frames.front()]) / (frames.size() - 1);
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (std::abs(time[frames[i]] - time[frames[i - 1]] - dt) > 1e-6 * dt)
      throw std::invalid_argument(traj.path() + ": frames are not evenly spaced in time");
  return dt;
}

Run measure(const Options& o, const std::string& path) {
  const reader::Trajectory traj(path);
  if (traj.rods() == 0)
    throw std::invalid_argument(path + ": no rods");
  const auto frames = selected_frames(o, traj);
  Run run;
  run.rods = traj.rods();
  run.frames = frames.size();
  run.dt = frame_spacing(traj, frames);
  Vec2 sum{0, 0};
  for (std::size_t t : frames)
    for (const Vec2& n : in_plane_headings(traj.read_rods(t, reader::kOrientation).orientation)) {
      sum[0] += n[0];
      sum[1] += n[1];
    }
  run.flock = sf::flock_direction(sum);
  run.polar_order = std::hypot(sum[0], sum[1]) / static_cast<double>(run.rods * run.frames);
  run.box_length = traj.box_length();
  run.q = build_qsets(o, run.flock, traj.box_length());
  run.series_q = run.q.series();
  run.series.assign(run.series_q.size(), {});
  run.map_s0.assign(run.q.map.size(), 0.0);
  for (std::size_t t : frames) {
    const auto rods = traj.read_rods(t, reader::kPosition | reader::kOrientation);
    const auto headings = in_plane_headings(rods.orientation);
    const auto dp =
        sf::transverse_modes(run.series_q, rods.position, headings, run.flock, traj.box_length());
    for (std::size_t j = 0; j < dp.size(); ++j)
      run.series[j].push_back(dp[j]);
    const auto dm =
        sf::transverse_modes(run.q.map, rods.position, headings, run.flock, traj.box_length());
    for (std::size_t j = 0; j < dm.size(); ++j)
      run.map_s0[j] += std::norm(dm[j]) / static_cast<double>(run.rods * run.frames);
  }
  return run;
}

// Spectra and S0 of one q index averaged over the runs.
struct Averaged {
  double q = 0, angle = 0, s0 = 0, s0_error = 0;
  Spectrum spectrum;
  sf::ModePeaks peaks;
};

Averaged average_mode(const Options& o, const std::vector<Run>& runs, std::size_t index,
                      double& window_width) {
  Averaged a;
  double err2 = 0;
  for (const Run& run : runs) {
    const Wavevector& q = run.series_q[index];
    a.q += q.magnitude / runs.size();
    a.angle += sf::angle_to_flock(q, run.flock) / runs.size();
    const auto& series = run.series[index];
    const auto st = sf::static_factor(series, run.rods, static_cast<std::size_t>(o.blocks));
    a.s0 += st.s0 / runs.size();
    err2 += st.error * st.error;
    const std::size_t W = o.window > 0 ? o.window : std::max<std::size_t>(8, run.frames / 4);
    const WelchEstimator welch(run.frames, W, o.padding, run.dt);
    window_width = welch.window_width();
    Spectrum s = welch(series);
    for (double& p : s.power)
      p /= static_cast<double>(run.rods);
    if (a.spectrum.power.empty()) {
      a.spectrum = s;
      for (double& p : a.spectrum.power)
        p /= runs.size();
    } else {
      if (s.omega.size() != a.spectrum.omega.size())
        throw std::invalid_argument("runs differ in frame spacing or window; cannot average");
      for (std::size_t k = 0; k < s.power.size(); ++k)
        a.spectrum.power[k] += s.power[k] / runs.size();
      a.spectrum.segments += s.segments;
    }
  }
  a.s0_error = std::sqrt(err2) / runs.size();
  a.peaks = sf::mode_peaks(a.spectrum, o.peak_threshold);
  return a;
}

// One propagation sense of one q: omega_p and Delta omega from the Lorentzian fit (the half-height
// values where the fit failed), with the half-height values kept beside them.
struct Branch {
  std::vector<double> omega, width, width_error, height, speed, halfheight_omega, halfheight_width;
  void add(bool has, const Peak& p, const LorentzianFit& fit, double q) {
    const bool fitted = has && fit.ok;
    omega.push_back(!has ? kNaN : fitted ? fit.omega : p.omega);
    width.push_back(!has ? kNaN : fitted ? fit.width : p.width);
    width_error.push_back(fitted ? fit.width_error : kNaN);
    height.push_back(!has ? kNaN : fitted ? fit.height : p.height);
    speed.push_back(omega.back() / q);
    halfheight_omega.push_back(has ? p.omega : kNaN);
    halfheight_width.push_back(has ? p.width : kNaN);
  }
  void write(ResultWriter& w, const std::string& prefix) const {
    w.dataset(prefix + "_omega", omega, "rad s-1");
    w.dataset(prefix + "_width", width, "rad s-1");
    w.dataset(prefix + "_width_error", width_error, "rad s-1");
    w.dataset(prefix + "_height", height, "s");
    w.dataset(prefix + "_speed", speed, "mm s-1");
    w.dataset(prefix + "_halfheight_omega", halfheight_omega, "rad s-1");
    w.dataset(prefix + "_halfheight_width", halfheight_width, "rad s-1");
  }
};

void write_exponent(ResultWriter& w, const std::string& group, const std::string& name,
                    const sf::Exponent& e) {
  w.attribute(group, name, e.value);
  w.attribute(group, name + "_error", e.error);
  w.attribute(group, name + "_points", static_cast<std::int64_t>(e.points));
  w.attribute(group, name + "_reduced_chi2", e.reduced_chi2);
  w.attribute(group, name + "_p_value", e.p_value);
}

struct Columns {
  std::vector<double> q, angle, s0, s0_error, power;
  Branch forward, backward;
  void add(const Averaged& a) {
    q.push_back(a.q);
    angle.push_back(a.angle);
    s0.push_back(a.s0);
    s0_error.push_back(a.s0_error);
    power.insert(power.end(), a.spectrum.power.begin(), a.spectrum.power.end());
    const auto& p = a.peaks;
    forward.add(p.has_forward, p.forward, p.forward_fit, a.q);
    backward.add(p.has_backward, p.backward, p.backward_fit, a.q);
  }
  void write(ResultWriter& w, const std::string& g, bool with_spectra, std::size_t nomega) const {
    const std::uint64_t K = q.size();
    w.dataset(g + "/q", q, "mm-1");
    w.dataset(g + "/angle_to_flock", angle, "rad");
    w.dataset(g + "/S0", s0, "1");
    w.dataset(g + "/S0_error", s0_error, "1");
    if (with_spectra)
      w.dataset(g + "/S", power, "s", {K, nomega});
    forward.write(w, g + "/forward");
    backward.write(w, g + "/backward");
  }
};

// The entries of v whose |q| lies in the fit range (2 pi / L)[fit_kmin - 1/2, fit_kmax + 1/2].
std::vector<double> fit_slice(const std::vector<double>& v, const std::vector<double>& q,
                              const Options& o, double L) {
  std::vector<double> out;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double k = q[i] * L / (2 * kPi);
    if (k >= o.fit_kmin - 0.5 && k <= o.fit_kmax + 0.5)
      out.push_back(v[i]);
  }
  return out;
}

void write_results(const Options& o, const std::vector<Run>& runs) {
  ResultWriter w(o.out, "structure-factor", analysis_build_info("structure-factor"), o.inputs);
  double window_width = 0;
  std::vector<double> omega;
  std::size_t index = 0;
  for (std::size_t d = 0; d < o.angles.size(); ++d) {
    Columns c;
    std::vector<std::int64_t> m, n;
    for (std::size_t j = 0; j < runs.front().q.directions[d].size(); ++j, ++index) {
      const Averaged a = average_mode(o, runs, index, window_width);
      omega = a.spectrum.omega;
      c.add(a);
      const Wavevector& q0 = runs.front().series_q[index];
      m.push_back(q0.m);
      n.push_back(q0.n);
    }
    const std::string g = "/direction_" + std::to_string(d);
    w.attribute(g, "theta", o.angles[d]);
    w.dataset(g + "/m", m);
    w.dataset(g + "/n", n);
    c.write(w, g, true, omega.size());
    const double L = runs.front().box_length;
    const auto fit_q = fit_slice(c.q, c.q, o, L);
    write_exponent(
        w, g, "alpha",
        sf::fit_alpha(fit_q, fit_slice(c.s0, c.q, o, L), fit_slice(c.s0_error, c.q, o, L)));
    write_exponent(w, g, "beta_forward",
                   sf::fit_beta(fit_q, fit_slice(c.forward.width, c.q, o, L), 1.5 * window_width));
    write_exponent(w, g, "beta_backward",
                   sf::fit_beta(fit_q, fit_slice(c.backward.width, c.q, o, L), 1.5 * window_width));
  }
  w.dataset("/omega", omega, "rad s-1");
  if (!runs.front().q.polar.empty()) {
    Columns c;
    for (std::size_t a = 0; a < runs.front().q.polar.size(); ++a, ++index)
      c.add(average_mode(o, runs, index, window_width));
    c.write(w, "/polar", false, omega.size());
  }
  if (o.map_k > 0) {
    std::vector<double> map(runs.front().map_s0.size(), 0.0);
    for (const Run& r : runs)
      for (std::size_t j = 0; j < map.size(); ++j)
        map[j] += r.map_s0[j] / runs.size();
    const auto side = static_cast<std::uint64_t>(2 * o.map_k + 1);
    w.dataset("/map/S0", map, "1", {side, side}); // [n + M][m + M], lab-frame (m, n)
    w.attribute("/map", "k_max", static_cast<std::int64_t>(o.map_k));
  }
  std::vector<double> flock_angle, order, frames, rods;
  for (const Run& r : runs) {
    flock_angle.push_back(std::atan2(r.flock[1], r.flock[0]));
    order.push_back(r.polar_order);
    frames.push_back(static_cast<double>(r.frames));
    rods.push_back(static_cast<double>(r.rods));
  }
  w.dataset("/runs/flock_angle", flock_angle, "rad");
  w.dataset("/runs/polar_order", order, "1");
  w.dataset("/runs/frames", frames);
  w.dataset("/runs/rods", rods);
  w.parameter("k_max", static_cast<std::int64_t>(o.k_max));
  w.parameter("fit_kmin", static_cast<std::int64_t>(o.fit_kmin));
  w.parameter("fit_kmax", static_cast<std::int64_t>(o.fit_kmax));
  w.parameter("polar_k", static_cast<std::int64_t>(o.polar_k));
  w.parameter("window_frames",
              static_cast<std::int64_t>(
                  o.window > 0 ? o.window : std::max<std::size_t>(8, runs[0].frames / 4)));
  w.parameter("padding", static_cast<std::int64_t>(o.padding));
  w.parameter("window_width", window_width);
  w.parameter("peak_threshold", o.peak_threshold);
  w.parameter("blocks", static_cast<std::int64_t>(o.blocks));
  w.parameter("first", static_cast<std::int64_t>(o.first));
  w.parameter("stride", static_cast<std::int64_t>(o.stride));
  w.parameter("frame_spacing", runs.front().dt);
  w.commit();
}

void run(int argc, const char* const* argv) {
  const Options o = parse(argc, argv);
  std::vector<Run> runs;
  for (const std::string& in : o.inputs) {
    runs.push_back(measure(o, in));
    for (std::size_t d = 0; d < o.angles.size(); ++d)
      if (runs.back().q.directions[d].size() != runs.front().q.directions[d].size())
        throw std::invalid_argument(in +
                                    ": its flock direction gives a different number of "
                                    "distinct lattice vectors than " +
                                    o.inputs.front() + "; analyse the runs separately");
    if (std::abs(runs.back().dt - runs.front().dt) > 1e-6 * runs.front().dt)
      throw std::invalid_argument(in + ": frame spacing differs from " + o.inputs.front());
    if (runs.back().box_length != runs.front().box_length)
      throw std::invalid_argument(in + ": box length differs from " + o.inputs.front());
  }
  write_results(o, runs);
}

} // namespace

int main(int argc, char** argv) {
  return rodbead::analyses::analysis_main(argc, argv, "structure-factor", kHelp, run);
}
