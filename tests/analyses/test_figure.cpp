// rb-figure against planted inputs: analysis results written with the analyses' own ResultWriter
// (so the layout is the documented one) and synthetic trajectories. A figure must carry a real PNG,
// the gnuplot script with the plotted data, and a summary quoting the planted numbers; results are
// tied to their trajectories by file name; a stored file reaching the figure twice counts once;
// bad inputs and a failing gnuplot leave nothing behind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "figure.hpp"
#include "hdf5_handle.hpp"
#include "result_writer.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
using namespace rodbead::analyses;
namespace fs = std::filesystem;

namespace {

bool have_gnuplot() {
  static const bool ok = std::system("gnuplot --version > /dev/null 2>&1") == 0;
  return ok;
}

#define REQUIRE_GNUPLOT()                                                                          \
  if (!have_gnuplot())                                                                             \
  GTEST_SKIP() << "gnuplot is not installed (make deps installs gnuplot-nox)"

std::string read_bytes(const std::string& path, const std::string& dataset) {
  h5::Handle file = h5::file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid())
    throw std::runtime_error(path + ": cannot open");
  h5::Handle d = h5::dataset_handle(H5Dopen2(file.get(), dataset.c_str(), H5P_DEFAULT));
  if (!d.valid())
    throw std::runtime_error(path + ": no " + dataset);
  const auto dims = h5::dataset_dims(d.get());
  std::string out(dims.at(0), '\0');
  if (!out.empty())
    H5Dread(d.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  return out;
}

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> png_size(const std::string& png) {
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  return {static_cast<int>(be32(16)), static_cast<int>(be32(20))};
}

bool is_png(const std::string& bytes) {
  return bytes.size() > 24 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// A trajectory with `rods` rods (random positions, headings along +x) and beads, 3 frames.
std::string write_trajectory(std::size_t rods, std::size_t beads, double box, double phi_r_nominal,
                             double phi_b_nominal, const std::string& stem = "fig-traj.h5") {
  synthetic::SyntheticHeader h;
  h.box_length = box;
  h.rods = rods;
  h.beads = beads;
  h.scene = {{"box", {{"L", box / 4.5}}},
             {"rods", {{"area_fraction", phi_r_nominal}}},
             {"beads", {{"area_fraction", phi_b_nominal}}},
             {"rod", {{"length", 4.5}}},
             {"noise", {{"eps", 0.015}}},
             {"boundary", {{"type", "none"}}},
             {"initial", {{"type", "random"}}}};
  const std::string path = synthetic::temp_path(stem);
  synthetic::SyntheticWriter w(path, h);
  for (int f = 0; f < 3; ++f) {
    reader::SpeciesFrame r, b;
    for (std::size_t i = 0; i < rods; ++i) {
      r.position.push_back({std::fmod(7.3 * i + f, box), std::fmod(3.1 * i * i, box), 0.5});
      r.orientation.push_back({1, 0, 0});
    }
    for (std::size_t i = 0; i < beads; ++i)
      b.position.push_back({std::fmod(1.7 * i, box), std::fmod(0.37 * i * i, box), 0.4});
    w.add_frame(f, 0.1 * f, r, b);
  }
  w.close();
  return path;
}

// An rb-order result over `runs` inputs with P = 0.1 + phi_b (two seeds per phi_b).
std::string write_order_result(const std::vector<std::string>& trajectories,
                               const std::vector<double>& phi_b) {
  const std::string path = synthetic::temp_path("fig-order.h5");
  ResultWriter w(path, "order", "{}", trajectories);
  for (std::size_t k = 0; k < trajectories.size(); ++k) {
    const std::string g = "/runs/" + std::to_string(k);
    w.dataset(g + "/time", std::vector<double>{0, 0.1, 0.2}, "s");
    w.dataset(g + "/polar_order", std::vector<double>{1.0, 0.5, 0.1 + phi_b[k]}, "1");
    w.attribute(g, "input", trajectories[k]);
    w.attribute(g, "P_mean", 0.1 + phi_b[k]);
    w.attribute(g, "P_error", 0.01);
  }
  std::vector<double> p, e, r;
  for (double b : phi_b) {
    p.push_back(0.1 + b);
    e.push_back(0.01);
    r.push_back(0.06);
  }
  w.dataset("/order_vs_phi_b/phi_b", phi_b, "1");
  w.dataset("/order_vs_phi_b/phi_r", r, "1");
  w.dataset("/order_vs_phi_b/P_mean", p, "1");
  w.dataset("/order_vs_phi_b/P_error", e, "1");
  w.commit();
  return path;
}

std::string out_path(const std::string& stem) {
  const std::string p = synthetic::temp_path(stem);
  fs::remove(p);
  return p;
}

std::size_t leftovers(const std::string& out) {
  std::size_t n = 0;
  const fs::path dir = fs::path(out).parent_path();
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(fs::path(out).filename().string() + ".", 0) == 0)
      ++n;
  return n;
}

} // namespace

TEST(FigureText, NumbersAndBlocks) {
  EXPECT_EQ(figure::with_error(0.1234, 0.0042), "0.1234 ± 0.0042");
  EXPECT_EQ(figure::with_error(-2.013, 0.051), "-2.013 ± 0.051");
  EXPECT_EQ(figure::with_error(123.4, 17), "123 ± 17");
  EXPECT_EQ(figure::with_error(std::nan(""), 1), "n/a");
  EXPECT_EQ(figure::gp(std::nan("")), "NaN");
  EXPECT_EQ(figure::gp(0.5), "0.5");
  EXPECT_EQ(figure::quoted("it's"), "'it''s'");
  EXPECT_EQ(figure::datablock("D", {{1, 2}, {3, std::nan("")}}), "$D << EOD\n1 3\n2 NaN\nEOD\n");
  EXPECT_THROW(figure::datablock("D", {{1, 2}, {3}}), std::logic_error);
  figure::Summary s;
  s.add("a", "1");
  EXPECT_EQ(s.markdown(), "| quantity | value |\n|---|---|\n| a | 1 |\n");
}

TEST(FigureInputs, ResultsAndTrajectoriesByContentAndFileName) {
  const auto t1 = write_trajectory(10, 50, 40, 0.06, 0.1), t2 = write_trajectory(10, 200, 40, 0.06, 0.4);
  const auto order = write_order_result({t1, t2}, {0.1, 0.4});
  // The same order file twice (two inputs naming one stored artifact) and any order of --in.
  const auto in = figure::open_inputs({t2, order, t1, order});
  ASSERT_EQ(in.results.size(), 1u);
  ASSERT_EQ(in.trajectories.size(), 2u);
  EXPECT_EQ(in.of("order").size(), 1u);
  EXPECT_TRUE(in.of("phase").empty());
  const figure::State* s = in.state_of(*in.results.front(), 1);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->path, t2);
  EXPECT_EQ(s->beads, 200u);
  EXPECT_DOUBLE_EQ(s->target_phi_b(), 0.4); // the scene's nominal fraction
  EXPECT_NEAR(s->phi_b, 200 * std::numbers::pi * 0.16 / 1600, 1e-12);
  EXPECT_NEAR(s->box_L, 40 / 4.5, 1e-12);
  // Matching is by file name, so a result stays tied to its trajectory after the store moves.
  EXPECT_EQ(in.state("/elsewhere/" + figure::file_name(t1)), in.state(t1));
  for (const auto& f : {t1, t2, order})
    fs::remove(f);
}

TEST(FigureCommand, OrderVersusBeadsQuotesThePlantedNumbers) {
  REQUIRE_GNUPLOT();
  std::vector<std::string> traj;
  std::vector<double> phi_b;
  for (double b : {0.1, 0.1, 0.4, 0.4}) { // two seeds per state point
    traj.push_back(write_trajectory(10, static_cast<std::size_t>(b * 500), 40, 0.06, b));
    phi_b.push_back(b);
  }
  const auto order = write_order_result(traj, phi_b);
  const auto out = out_path("fig-out.h5");
  std::vector<std::string> args{"--figure", "order-vs-beads", "--in", order, "--out", out,
                                "--series", "L"};
  for (const auto& t : traj)
    args.insert(args.end(), {"--in", t});
  synthetic::call_command(figure::run_command, args);
  const std::string png = read_bytes(out, "/figure/png");
  ASSERT_TRUE(is_png(png));
  EXPECT_EQ(png_size(png), std::make_pair(820, 600));
  const std::string summary = read_bytes(out, "/figure/summary");
  // Seeds averaged: P = 0.2 and 0.5, errors sqrt(2) 0.01 / 2.
  EXPECT_NE(summary.find("L = 8.89 l"), std::string::npos) << summary;
  EXPECT_NE(summary.find("0.2000 ± 0.0071 at 0.100"), std::string::npos) << summary;
  EXPECT_NE(summary.find("0.5000 ± 0.0071 at 0.400"), std::string::npos) << summary;
  const auto values = nlohmann::json::parse(read_bytes(out, "/figure/summary_json"));
  EXPECT_EQ(values["curves"][0]["P"], (nlohmann::json{0.2, 0.5}));
  const std::string script = read_bytes(out, "/figure/script");
  EXPECT_NE(script.find("set terminal pngcairo"), std::string::npos);
  EXPECT_NE(script.find("$P0 << EOD\n0.1 0.2 "), std::string::npos) << script;
  EXPECT_EQ(synthetic::read_text_attribute(out, "/", "analysis"), "figure");
  EXPECT_EQ(synthetic::read_text_attribute(out, "/", "figure"), "order-vs-beads");
  EXPECT_EQ(leftovers(out), 0u);
  for (const auto& f : traj)
    fs::remove(f);
  fs::remove(order);
  fs::remove(out);
}

TEST(FigureCommand, OrientationGivesTheFittedExponent) {
  REQUIRE_GNUPLOT();
  const std::string res = synthetic::temp_path("fig-oa.h5");
  {
    ResultWriter w(res, "orientation-autocorr", "{}", {"a.h5", "b.h5"});
    const std::vector<double> eps{0.01, 0.02};
    for (std::size_t k = 0; k < 2; ++k) {
      const double tau = 4e-4 / (eps[k] * eps[k]);
      std::vector<double> lag, c;
      for (int i = 0; i < 20; ++i) {
        lag.push_back(0.1 * i);
        c.push_back(std::exp(-0.1 * i / tau));
      }
      const std::string g = "/runs/" + std::to_string(k);
      w.dataset(g + "/lag", lag, "s");
      w.dataset(g + "/C", c, "1");
      w.attribute(g, "eps", eps[k]);
      w.attribute(g, "tau", tau);
      w.attribute(g, "tau_error", 0.1 * tau);
      w.attribute(g, "amplitude", 1.0);
    }
    w.dataset("/tau_vs_eps/eps", eps, "1");
    w.dataset("/tau_vs_eps/tau", std::vector<double>{4, 1}, "s");
    w.dataset("/tau_vs_eps/tau_error", std::vector<double>{0.4, 0.1}, "s");
    w.attribute("/tau_vs_eps", "exponent", -2.0);
    w.attribute("/tau_vs_eps", "exponent_error", 0.05);
    w.attribute("/tau_vs_eps", "prefactor", 4e-4);
    w.commit();
  }
  const auto out = out_path("fig-oa-out.h5");
  synthetic::call_command(figure::run_command,
                          {"--figure", "orientation", "--in", res, "--out", out});
  EXPECT_TRUE(is_png(read_bytes(out, "/figure/png")));
  const std::string summary = read_bytes(out, "/figure/summary");
  EXPECT_NE(summary.find("| exponent b of tau = A eps^b (paper: -2) | -2.000 ± 0.050 |"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("tau at eps = 0.01 mm^-1 (1 run) | 4.00 ± 0.40 s"), std::string::npos)
      << summary;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(read_bytes(out, "/figure/summary_json"))["exponent"],
                   -2.0);
  fs::remove(res);
  fs::remove(out);
}

TEST(FigureCommand, PhaseDiagramLabelsEachRun) {
  REQUIRE_GNUPLOT();
  const auto t = write_trajectory(5, 10, 30, 0.03, 0.57);
  const std::string res = synthetic::temp_path("fig-phase.h5");
  {
    ResultWriter w(res, "phase", "{}", {t, "/somewhere/other.h5"});
    w.strings("/phase", {"disordered", "banded"});
    w.dataset("/phi_r", std::vector<double>{0.031, 0.19}, "1");
    w.dataset("/phi_b", std::vector<double>{0.569, 0.21}, "1");
    w.dataset("/polar_order", std::vector<double>{0.05, 0.4}, "1");
    w.commit();
  }
  const auto out = out_path("fig-phase-out.h5");
  synthetic::call_command(figure::run_command,
                          {"--figure", "phase-diagram", "--in", res, "--in", t, "--out", out});
  const std::string summary = read_bytes(out, "/figure/summary");
  // The first run takes its nominal state point from its trajectory, the second its measured one.
  EXPECT_NE(summary.find("| Phi_r = 0.030, Phi_b = 0.570 | disordered (P = 0.05) |"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("| Phi_r = 0.190, Phi_b = 0.210 | banded (P = 0.4) |"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("banded 1, disordered 1"), std::string::npos) << summary;
  EXPECT_NE(read_bytes(out, "/figure/script").find("$banded << EOD\n0.21 0.19\nEOD"),
            std::string::npos);
  fs::remove(res);
  fs::remove(t);
  fs::remove(out);
}

TEST(FigureCommand, SnapshotPanelsAreTiledToScale) {
  // Cairo only: no gnuplot needed.
  const auto a = write_trajectory(6, 30, 30, 0.05, 0.1), b = write_trajectory(6, 0, 30, 0.05, 0);
  const auto out = out_path("fig-snap.h5");
  synthetic::call_command(figure::run_command,
                          {"--figure", "snapshots", "--in", a, "--in", b, "--out", out,
                           "--pixels", "100", "--first-letter", "b"});
  const std::string png = read_bytes(out, "/figure/png");
  ASSERT_TRUE(is_png(png));
  // Two panels side by side: 2 x 100 px + 3 x 10 px margins; height 10 + (28 label + 100) + 10.
  EXPECT_EQ(png_size(png), std::make_pair(230, 148));
  EXPECT_TRUE(read_bytes(out, "/figure/script").empty());
  const std::string summary = read_bytes(out, "/figure/summary");
  EXPECT_NE(summary.find("(b) Phi_r = 0.050, Phi_b = 0.100"), std::string::npos) << summary;
  EXPECT_NE(summary.find("(c) Phi_r = 0.050, Phi_b = 0.000"), std::string::npos) << summary;
  EXPECT_NE(summary.find("6 rods, 0 beads, t = 0.2 s, P = 1"), std::string::npos) << summary;
  for (const auto& f : {a, b, out})
    fs::remove(f);
}

TEST(FigureCommand, NothingToPlotStillGivesAFigure) {
  // gnuplot aborts a whole script on a panel without a plottable point; a short run gives such
  // panels (no finite Delta N, or none positive on the log axes), so each panel carries an anchor.
  REQUIRE_GNUPLOT();
  const auto t = write_trajectory(4, 0, 30, 0.05, 0);
  const std::string res = synthetic::temp_path("fig-nan.h5");
  {
    const double nan = std::nan("");
    ResultWriter w(res, "number-fluctuations", "{}", {t});
    w.dataset("/mean_N", std::vector<double>{0, 0.5, nan}, "1");
    w.dataset("/delta_N_over_sqrt_mean_N", std::vector<double>{nan, -1, nan}, "1");
    w.dataset("/delta_N_error", std::vector<double>{nan, nan, nan}, "1");
    w.parameter("exponent", nan);
    w.parameter("exponent_error", nan);
    w.parameter("frames", std::int64_t{1});
    w.commit();
  }
  const auto out = out_path("fig-nan-out.h5");
  synthetic::call_command(figure::run_command,
                          {"--figure", "number-fluctuations", "--in", res, "--in", t, "--out", out});
  EXPECT_TRUE(is_png(read_bytes(out, "/figure/png")));
  EXPECT_NE(read_bytes(out, "/figure/summary").find("| n/a (1 frames) |"), std::string::npos);
  for (const auto& f : {t, res, out})
    fs::remove(f);
}

TEST(FigureCommand, BadInputsWriteNothing) {
  const auto t = write_trajectory(4, 0, 30, 0.05, 0);
  const auto out = out_path("fig-bad.h5");
  const auto fails = [&](const std::vector<std::string>& args, const std::string& message) {
    try {
      synthetic::call_command(figure::run_command, args);
      ADD_FAILURE() << "no error; expected: " << message;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(leftovers(out), 0u);
  };
  fails({"--figure", "nope", "--in", t, "--out", out}, "unknown figure 'nope'");
  fails({"--figure", "bands", "--in", t, "--out", out}, "needs rb-band-profile results");
  fails({"--figure", "snapshots", "--out", out}, "at least one --in");
  fails({"--figure", "snapshots", "--in", "/nonexistent.h5", "--out", out}, "/nonexistent.h5");
  fails({"--figure", "order-vs-beads", "--in", t, "--out", out, "--series", "q"},
        "--series must be phi_r or L");
  fails({"--figure", "bands", "--in", t, "--out", out, "--panel-a", "0.1"}, "PHI_R,PHI_B");
  // gnuplot that cannot run: the error says so, nothing is left behind.
  const std::string res = synthetic::temp_path("fig-nf.h5");
  {
    ResultWriter w(res, "number-fluctuations", "{}", {t});
    w.dataset("/mean_N", std::vector<double>{1, 4, 16}, "1");
    w.dataset("/delta_N_over_sqrt_mean_N", std::vector<double>{1, 1, 1}, "1");
    w.dataset("/delta_N_error", std::vector<double>{0.1, 0.2, 0.4}, "1");
    w.parameter("exponent", 0.5);
    w.parameter("exponent_error", 0.01);
    w.parameter("frames", std::int64_t{10});
    w.commit();
  }
  fails({"--figure", "number-fluctuations", "--in", res, "--in", t, "--out", out, "--gnuplot",
         "/nonexistent/gnuplot"},
        "/nonexistent/gnuplot failed");
  fs::remove(res);
  fs::remove(t);
}
