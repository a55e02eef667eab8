// The figure recipes of rb-figure (see figure.hpp and --help): each reads the datasets the
// analyses document (docs/analyses.md), writes them as inline gnuplot data blocks with the plot
// commands, and fills the summary with the numbers the report quotes.
#include <cairo.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include "figure.hpp"
#include "snapshot.hpp"
#include "trajectory.hpp"

namespace rodbead::analyses::figure {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using json = nlohmann::json;

std::invalid_argument bad(const std::string& recipe, const std::string& what) {
  return std::invalid_argument("figure " + recipe + ": " + what);
}

const Result& single(const Inputs& in, const std::string& analysis, const std::string& recipe) {
  const auto rs = in.of(analysis);
  if (rs.size() != 1)
    throw bad(recipe,
              "needs exactly one rb-" + analysis + " result, got " + std::to_string(rs.size()));
  return *rs.front();
}

// Every result of an analysis; at least one is required.
std::vector<const Result*> some(const Inputs& in, const std::string& analysis,
                                const std::string& recipe) {
  auto rs = in.of(analysis);
  if (rs.empty())
    throw bad(recipe, "needs rb-" + analysis + " results");
  return rs;
}

std::string title_line(const Options& o) {
  return o.title.empty() ? "" : "set multiplot title " + quoted(o.title) + " font ',14'\n";
}

std::string multiplot(const Options& o, int rows, int columns) {
  std::string s = "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns);
  if (!o.title.empty())
    s += " title " + quoted(o.title) + " font ',14'";
  return s + "\n";
}

int size_or(int value, int fallback) {
  return value > 0 ? value : fallback;
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v))
    return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

// "Φ_r = 0.15, Φ_b = 0.25" from a state's nominal (or measured) fractions; `md` picks the
// markdown form (Phi_r) rather than gnuplot's enhanced text.
std::string state_label(double phi_r, double phi_b, bool md = false) {
  return std::string(md ? "Phi_r = " : "Φ_r = ") + fixed(phi_r, 3) +
         (md ? ", Phi_b = " : ", Φ_b = ") + fixed(phi_b, 3);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  std::size_t n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  return n ? s / n : kNaN;
}

std::vector<double> column(const std::vector<double>& interleaved, std::size_t c,
                           std::size_t stride) {
  std::vector<double> out;
  for (std::size_t i = c; i < interleaved.size(); i += stride)
    out.push_back(interleaved[i]);
  return out;
}

std::vector<double> scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out(v);
  for (double& x : out)
    x *= factor;
  return out;
}

// gnuplot stops the whole script when a panel has no plottable point ("x range is invalid", "all
// points y value undefined"), which a short run or an empty family can cause. Every panel
// therefore also plots one invisible anchor point: the first plottable point of its own data (so
// autoscaling is unchanged) or (1, 1) when there is none.
struct Anchor {
  std::string block, clause;
};
using Series = std::pair<std::vector<double>, std::vector<double>>;

Anchor anchor(const std::vector<Series>& series, bool logx = false, bool logy = false) {
  static int count = 0;
  const std::string name = "Z" + std::to_string(count++);
  double ax = 1, ay = 1;
  bool found = false;
  for (const auto& [x, y] : series) {
    for (std::size_t i = 0; i < x.size() && i < y.size() && !found; ++i)
      if (std::isfinite(x[i]) && std::isfinite(y[i]) && (!logx || x[i] > 0) &&
          (!logy || y[i] > 0)) {
        ax = x[i];
        ay = y[i];
        found = true;
      }
    if (found)
      break;
  }
  return {datablock(name, {{ax}, {ay}}),
          ", $" + name + " u 1:2 w p pt 7 ps 0 lc rgb '#ff000000' notitle"};
}

// The phase label of each trajectory named in rb-phase results, by file name.
std::map<std::string, std::string> phase_labels(const Inputs& in) {
  std::map<std::string, std::string> out;
  for (const Result* r : in.of("phase")) {
    const auto phases = r->strings("/phase");
    for (std::size_t i = 0; i < phases.size() && i < r->inputs().size(); ++i)
      out[file_name(r->inputs()[i])] = phases[i];
  }
  return out;
}

std::string render(const Options& o, const std::string& body, int width, int height, Figure& fig) {
  return render_gnuplot(body, size_or(o.width, width), size_or(o.height, height), o.gnuplot,
                        &fig.script);
}

// ---------------------------------------------------------------------------------------------
// Fig. 1c-d: single-rod orientation autocorrelation and tau(eps)

Figure orientation(const Options& o, const Inputs& in) {
  const Result& r = single(in, "orientation-autocorr", "orientation");
  const std::size_t runs = r.count("/runs/");
  if (runs == 0)
    throw bad("orientation", r.path() + ": no /runs");
  struct Group {
    std::vector<double> lag, c, tau, tau_error, amplitude;
    std::size_t runs = 0;
  };
  std::map<double, Group> by_eps;
  for (std::size_t k = 0; k < runs; ++k) {
    const std::string g = "/runs/" + std::to_string(k);
    Group& e = by_eps[r.number(g, "eps")];
    const auto lag = r.doubles(g + "/lag"), c = r.doubles(g + "/C");
    if (e.runs == 0) {
      e.lag = lag;
      e.c = c;
    } else if (lag.size() == e.lag.size()) {
      for (std::size_t i = 0; i < c.size(); ++i)
        e.c[i] += c[i];
    }
    if (e.runs == 0 || lag.size() == e.lag.size())
      ++e.runs;
    e.tau.push_back(r.number(g, "tau"));
    e.tau_error.push_back(r.number(g, "tau_error"));
    e.amplitude.push_back(r.number(g, "amplitude"));
  }
  Figure fig;
  std::string body, plot_c = "plot ", data;
  std::vector<double> eps, tau, tau_error;
  std::vector<Series> curves;
  int i = 0;
  for (auto& [epsilon, e] : by_eps) {
    for (double& c : e.c)
      c /= static_cast<double>(e.runs);
    const double t = mean(e.tau), a = mean(e.amplitude);
    double err2 = 0;
    for (double x : e.tau_error)
      err2 += x * x;
    const double err = std::sqrt(err2) / e.tau_error.size();
    eps.push_back(epsilon);
    tau.push_back(t);
    tau_error.push_back(err);
    const std::string name = "C" + std::to_string(i);
    data += datablock(name, {e.lag, e.c});
    curves.emplace_back(e.lag, e.c);
    const std::string lt = std::to_string(i + 1);
    plot_c += std::string(i ? ", " : "") + "$" + name + " u 1:2 w p pt 7 ps 0.5 lt " + lt +
              " title " + quoted("ε = " + sig(epsilon, 3) + " mm^{-1}") + ", " + gp(a) +
              "*exp(-x/" + gp(t) + ") w l dt 2 lt " + lt + " notitle";
    fig.summary.add("tau at eps = " + sig(epsilon, 3) + " mm^-1 (" + std::to_string(e.runs) +
                        " run" + (e.runs > 1 ? "s" : "") + ")",
                    with_error(t, err) + " s");
    ++i;
  }
  data += datablock("T", {eps, tau, tau_error});
  const Anchor zc = anchor(curves, false, true), zd = anchor({{eps, tau}}, true, true);
  plot_c += zc.clause;
  body += data + zc.block + zd.block + multiplot(o, 1, 2);
  body += "set title '(c) single rod: C(t) = <n(t_0+t)·n(t_0)>, dashed: A exp(-t/τ)'\n"
          "set xlabel 't (s)'\nset ylabel 'C(t)'\nset logscale y\nset yrange [0.01:1.2]\n"
          "set key bottom left\n" +
          plot_c + "\n";
  body += "unset logscale\nset yrange [*:*]\nset logscale xy\nset offsets graph 0.1, graph 0.1, "
          "graph 0.1, graph 0.1\n"
          "set title '(d) τ vs ε'\nset xlabel 'ε (mm^{-1})'\nset ylabel 'τ (s)'\n";
  std::string plot_d = "plot $T u 1:2:3 w yerrorbars pt 7 lt 1 title 'τ (fit of C(t))'";
  fig.summary.values["tau_vs_eps"] = {{"eps", eps}, {"tau", tau}, {"tau_error", tau_error}};
  if (r.has("/tau_vs_eps") && r.has_attribute("/tau_vs_eps", "exponent")) {
    const double b = r.number("/tau_vs_eps", "exponent"),
                 be = r.number("/tau_vs_eps", "exponent_error"),
                 a = r.number("/tau_vs_eps", "prefactor");
    plot_d += ", " + gp(a) + "*x**(" + gp(b) + ") w l lt 2 title " +
              quoted("τ = A ε^b, b = " + with_error(b, be) + " (paper: −2)");
    fig.summary.add("exponent b of tau = A eps^b (paper: -2)", with_error(b, be));
    fig.summary.values["exponent"] = b;
    fig.summary.values["exponent_error"] = be;
  } else {
    fig.summary.add("exponent b of tau = A eps^b (paper: -2)", "not fitted (fewer than two eps)");
  }
  body += "set key bottom left\n" + plot_d + zd.clause + "\n";
  fig.caption = "Fig. 1c-d: single-rod orientation autocorrelation C(t) for " +
                std::to_string(by_eps.size()) + " values of eps, and tau versus eps";
  fig.png = render(o, body, 1400, 560, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 2a: phase diagram

struct PhaseStyle {
  const char* phase;
  const char* label;
  const char* style;
};
const PhaseStyle kPhaseStyles[] = {
    {"phase_separated", "bead-rod phase separation", "pt 11 ps 2.2 lc rgb '#1f3fd0'"},
    {"homogeneous_ordered", "ordered flock", "pt 9 ps 2.2 lc rgb '#20a020'"},
    {"disordered", "disordered", "pt 5 ps 2.0 lc rgb '#000000'"},
    {"banded", "band", "pt 7 ps 2.2 lc rgb '#e02020'"},
    {"swarm", "swarm", "pt 13 ps 2.2 lc rgb '#0a1f6a'"},
};

Figure phase_diagram(const Options& o, const Inputs& in) {
  const auto rs = some(in, "phase", "phase-diagram");
  std::map<std::string, std::vector<std::vector<double>>> points; // phase -> {phi_b, phi_r}
  Figure fig;
  json rows = json::array();
  std::map<std::string, int> counts;
  std::set<std::string> seen; // a run given to rb-phase twice (one key, two instances) counts once
  for (const Result* r : rs) {
    const auto phase = r->strings("/phase");
    const auto phi_r = r->doubles("/phi_r"), phi_b = r->doubles("/phi_b"),
               p = r->doubles("/polar_order");
    for (std::size_t i = 0; i < phase.size(); ++i) {
      if (i < r->inputs().size() && !seen.insert(file_name(r->inputs()[i])).second)
        continue;
      auto& pts = points[phase[i]];
      if (pts.empty())
        pts.resize(2);
      pts[0].push_back(phi_b[i]);
      pts[1].push_back(phi_r[i]);
      const State* s = i < r->inputs().size() ? in.state(r->inputs()[i]) : nullptr;
      const double tr = s ? s->target_phi_r() : phi_r[i], tb = s ? s->target_phi_b() : phi_b[i];
      fig.summary.add(state_label(tr, tb, true), phase[i] + " (P = " + sig(p[i], 2) + ")");
      rows.push_back({{"phi_r", phi_r[i]},
                      {"phi_b", phi_b[i]},
                      {"phase", phase[i]},
                      {"P", p[i]},
                      {"nominal_phi_r", tr},
                      {"nominal_phi_b", tb}});
      ++counts[phase[i]];
    }
  }
  std::string data, plot = "plot ";
  bool first = true;
  for (const auto& st : kPhaseStyles) {
    const auto it = points.find(st.phase);
    if (it == points.end())
      continue;
    data += datablock(st.phase, it->second);
    plot += std::string(first ? "" : ", ") + "$" + st.phase + " u 1:2 w p " + st.style + " title " +
            quoted(st.label);
    first = false;
  }
  for (const auto& [phase, pts] : points) {
    const bool known = std::any_of(std::begin(kPhaseStyles), std::end(kPhaseStyles),
                                   [&](const PhaseStyle& s) { return phase == s.phase; });
    if (!known) {
      data += datablock("other", pts);
      plot += std::string(first ? "" : ", ") + "$other u 1:2 w p pt 3 title " + quoted(phase);
      first = false;
    }
  }
  std::string count_text;
  for (const auto& [phase, n] : counts)
    count_text += (count_text.empty() ? "" : ", ") + phase + " " + std::to_string(n);
  fig.summary.add("runs per phase", count_text);
  fig.summary.values["runs"] = rows;
  std::string body = data + title_line(o) +
                     "set title '(a) phase diagram (rb-phase rules, docs/analyses.md)'\n"
                     "set xlabel 'Φ_b'\nset ylabel 'Φ_r'\nset key outside right\n"
                     "set xrange [-0.03:0.88]\nset yrange [-0.01:*]\nset grid\n" +
                     plot + "\n";
  fig.caption = "Fig. 2a: phase of " + std::to_string(rows.size()) +
                " runs in the (Phi_b, Phi_r) plane, computed by rb-phase";
  fig.png = render(o, body, 900, 620, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 2b-f, 5, 8b, 17: snapshots (Cairo)

struct Surface {
  cairo_surface_t* s = nullptr;
  explicit Surface(cairo_surface_t* p) : s(p) {}
  ~Surface() {
    if (s)
      cairo_surface_destroy(s);
  }
};

Figure snapshots(const Options& o, const Inputs& in) {
  if (in.trajectories.empty())
    throw bad("snapshots", "needs trajectories");
  const auto phases = phase_labels(in);
  const int n = static_cast<int>(in.trajectories.size());
  const int columns = o.columns > 0 ? o.columns : std::min(n, 3);
  const int rows = (n + columns - 1) / columns;
  const int side = o.pixels, label = std::max(28, side / 12), title = o.title.empty() ? 0 : 44;
  const int width = columns * side + (columns + 1) * 10;
  const int height = title + rows * (side + label) + (rows + 1) * 10;
  Surface canvas(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  cairo_t* cr = cairo_create(canvas.s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  if (title > 0) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 22);
    cairo_move_to(cr, 12, 30);
    cairo_show_text(cr, o.title.c_str());
  }
  Figure fig;
  json panels = json::array();
  const std::filesystem::path temp = std::filesystem::temp_directory_path();
  for (int i = 0; i < n; ++i) {
    const State& s = in.trajectories[i];
    const reader::Trajectory t(s.path);
    if (t.frames() == 0)
      throw bad("snapshots", s.path + ": no frames");
    const std::size_t frame = t.frames() - 1;
    const std::string png =
        (temp / ("rb-figure-" + std::to_string(getpid()) + "-" + std::to_string(i) + ".png"))
            .string();
    snapshot::render_png(snapshot::read_view(t, frame), side, png, "rb-figure panel");
    Surface image(cairo_image_surface_create_from_png(png.c_str()));
    std::filesystem::remove(png);
    if (cairo_surface_status(image.s) != CAIRO_STATUS_SUCCESS)
      throw bad("snapshots", "cannot read back the rendered panel of " + s.path);
    const int col = i % columns, row = i / columns;
    const double x0 = 10 + col * (side + 10), y0 = title + 10 + row * (side + label + 10);
    const char letter = static_cast<char>(o.first_letter[0] + i);
    const auto phase = phases.find(s.name);
    std::string text = std::string("(") + letter + ") Φr = " + fixed(s.target_phi_r(), 2) +
                       ", Φb = " + fixed(s.target_phi_b(), 2);
    if (phase != phases.end())
      text += "  [" + phase->second + "]";
    std::string line2 = "L = " + sig(s.box_L, 3) + " l, " + std::to_string(s.rods) + " rods, " +
                        std::to_string(s.beads) + " beads, t = " + sig(t.times()[frame], 3) +
                        " s, P = " + sig(s.final_polar_order, 2);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, label * 0.42);
    cairo_move_to(cr, x0 + 2, y0 + label * 0.45);
    cairo_show_text(cr, text.c_str());
    cairo_set_font_size(cr, label * 0.32);
    cairo_move_to(cr, x0 + 2, y0 + label * 0.88);
    cairo_show_text(cr, line2.c_str());
    cairo_set_source_surface(cr, image.s, x0, y0 + label);
    cairo_paint(cr);
    if (s.boundary == "circle" || s.boundary == "annulus") {
      const double scale = side / s.box_mm, cx = x0 + side / 2.0, cy = y0 + label + side / 2.0;
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_set_line_width(cr, 2);
      cairo_new_sub_path(cr);
      cairo_arc(cr, cx, cy, 0.5 * s.outer_diameter * scale, 0, 2 * std::numbers::pi);
      cairo_stroke(cr);
      if (s.boundary == "annulus") {
        cairo_new_sub_path(cr);
        cairo_arc(cr, cx, cy, 0.5 * s.inner_diameter * scale, 0, 2 * std::numbers::pi);
        cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
        cairo_stroke(cr);
      }
    }
    const std::string key =
        std::string("(") + letter + ") " + state_label(s.target_phi_r(), s.target_phi_b(), true) +
        ", L = " + sig(s.box_L, 3) + (s.boundary != "none" ? ", " + s.boundary : "");
    fig.summary.add(key, std::to_string(s.rods) + " rods, " + std::to_string(s.beads) +
                             " beads, t = " + sig(t.times()[frame], 3) +
                             " s, P = " + sig(s.final_polar_order, 2) +
                             (phase != phases.end() ? ", rb-phase: " + phase->second : ""));
    panels.push_back({{"letter", std::string(1, letter)},
                      {"phi_r", s.phi_r},
                      {"phi_b", s.phi_b},
                      {"L", s.box_L},
                      {"rods", s.rods},
                      {"beads", s.beads},
                      {"time", t.times()[frame]},
                      {"P", s.final_polar_order},
                      {"phase", phase != phases.end() ? phase->second : ""}});
  }
  cairo_destroy(cr);
  fig.summary.values["panels"] = panels;
  std::string bytes;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  if (cairo_surface_write_to_png_stream(canvas.s, append, &bytes) != CAIRO_STATUS_SUCCESS)
    throw bad("snapshots", "cairo could not encode the PNG");
  fig.png = bytes;
  fig.caption = "top views of the last frame of " + std::to_string(n) +
                " runs (rods coloured by heading, beads grey)";
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 3a-b: P vs Phi_b

Figure order_vs_beads(const Options& o, const Inputs& in) {
  const auto rs = some(in, "order", "order-vs-beads");
  struct Curve {
    double key = 0;
    std::string label;
    std::vector<double> phi_b, p, error;
  };
  std::vector<Curve> curves;
  for (const Result* r : rs) {
    const State* s = r->count("/runs/") > 0 ? in.state(r->text("/runs/0", "input")) : nullptr;
    const auto phi_b = r->doubles("/order_vs_phi_b/phi_b"),
               phi_r = r->doubles("/order_vs_phi_b/phi_r"),
               p = r->doubles("/order_vs_phi_b/P_mean"), e = r->doubles("/order_vs_phi_b/P_error");
    Curve c;
    if (o.series == "L") {
      if (s == nullptr)
        throw bad("order-vs-beads", "--series L needs the trajectories of " + r->path());
      c.key = s->box_L;
      c.label = "L = " + sig(s->box_L, 3) + " l";
    } else {
      c.key = s ? s->target_phi_r() : mean(phi_r);
      c.label = "Φ_r = " + fixed(c.key, 3);
    }
    // Seeds of one state have equal Phi_b (equal counts): average them.
    for (std::size_t i = 0; i < phi_b.size();) {
      std::size_t j = i;
      double sp = 0, se = 0;
      while (j < phi_b.size() && std::abs(phi_b[j] - phi_b[i]) < 1e-9) {
        sp += p[j];
        se += e[j] * e[j];
        ++j;
      }
      const double m = static_cast<double>(j - i);
      c.phi_b.push_back(phi_b[i]);
      c.p.push_back(sp / m);
      c.error.push_back(std::sqrt(se) / m);
      i = j;
    }
    curves.push_back(std::move(c));
  }
  std::sort(curves.begin(), curves.end(),
            [](const Curve& a, const Curve& b) { return a.key < b.key; });
  Figure fig;
  std::string data, plot = "plot ";
  json values = json::array();
  std::vector<Series> all;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    all.emplace_back(c.phi_b, c.p);
    data += datablock("P" + std::to_string(i), {c.phi_b, c.p, c.error});
    plot += std::string(i ? ", " : "") + "$P" + std::to_string(i) +
            " u 1:2:3 w yerrorlines pt 7 lt " + std::to_string(i + 1) + " title " + quoted(c.label);
    std::string v;
    for (std::size_t k = 0; k < c.phi_b.size(); ++k)
      v += (k ? "; " : "") + with_error(c.p[k], c.error[k]) + " at " + fixed(c.phi_b[k], 3);
    const std::string md =
        o.series == "L" ? "L = " + sig(c.key, 3) + " l" : "Phi_r = " + fixed(c.key, 3);
    fig.summary.add("P vs Phi_b, " + md, v);
    values.push_back(
        {{"label", md}, {"key", c.key}, {"phi_b", c.phi_b}, {"P", c.p}, {"P_error", c.error}});
  }
  fig.summary.values["curves"] = values;
  const Anchor z = anchor(all);
  data += z.block;
  plot += z.clause;
  const std::string panel = o.series == "L" ? "(b)" : "(a)";
  std::string body = data + title_line(o) + "set title " +
                     quoted(panel + " polar order P = |<n_i>| vs Φ_b") +
                     "\nset xlabel 'Φ_b'\nset ylabel 'P'\nset yrange [0:1.05]\n"
                     "set key top left\nset grid\n" +
                     plot + "\n";
  fig.caption = std::string(o.series == "L" ? "Fig. 3b" : "Fig. 3a") +
                ": steady-state P versus Phi_b, " + std::to_string(curves.size()) + " curves";
  fig.png = render(o, body, 820, 600, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 3c: G(r)

Figure polar_correlation(const Options& o, const Inputs& in) {
  const auto rs = some(in, "polar-correlation", "polar-correlation");
  struct Curve {
    double phi_r = 0, phi_b = 0, length = 0;
    std::vector<double> r, g, e;
    int runs = 0;
  };
  std::vector<Curve> curves;
  for (const Result* res : rs)
    for (std::size_t k = 0; k < res->count("/runs/"); ++k) {
      const std::string grp = "/runs/" + std::to_string(k);
      const State* s = in.state(res->text(grp, "input"));
      const double pr = s ? s->target_phi_r() : res->number(grp, "phi_r"),
                   pb = s ? s->target_phi_b() : res->number(grp, "phi_b");
      const auto r = res->doubles(grp + "/r"), g = res->doubles(grp + "/G"),
                 e = res->doubles(grp + "/G_error");
      auto it = std::find_if(curves.begin(), curves.end(), [&](const Curve& c) {
        return std::abs(c.phi_r - pr) < 1e-9 && std::abs(c.phi_b - pb) < 1e-9 &&
               c.r.size() == r.size();
      });
      if (it == curves.end()) {
        curves.push_back({pr, pb, s ? s->rod_length_mm : 0, r, g, e, 1});
        for (double& x : curves.back().e)
          x *= x;
      } else {
        for (std::size_t i = 0; i < g.size(); ++i) {
          it->g[i] += g[i];
          it->e[i] += e[i] * e[i];
        }
        ++it->runs;
      }
    }
  std::sort(curves.begin(), curves.end(), [](const Curve& a, const Curve& b) {
    return a.phi_r != b.phi_r ? a.phi_r < b.phi_r : a.phi_b < b.phi_b;
  });
  Figure fig;
  std::string data, plot = "plot ";
  const bool in_l =
      std::all_of(curves.begin(), curves.end(), [](const Curve& c) { return c.length > 0; });
  json values = json::array();
  std::vector<Series> all;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    auto& c = curves[i];
    for (std::size_t j = 0; j < c.g.size(); ++j) {
      c.g[j] /= c.runs;
      c.e[j] = std::sqrt(c.e[j]) / c.runs;
    }
    const auto x = in_l ? scaled(c.r, 1.0 / c.length) : c.r;
    data += datablock("G" + std::to_string(i), {x, c.g, c.e});
    all.emplace_back(x, c.g);
    plot += std::string(i ? ", " : "") + "$G" + std::to_string(i) + " u 1:2 w lp pt 7 ps 0.6 lt " +
            std::to_string(i + 1) + " title " + quoted(state_label(c.phi_r, c.phi_b));
    // The plateau: the mean of G over the outer quarter of the range.
    std::vector<double> tail(c.g.begin() + static_cast<long>(3 * c.g.size() / 4), c.g.end());
    const double plateau = mean(tail);
    fig.summary.add("G(r) plateau (outer quarter of r), " + state_label(c.phi_r, c.phi_b, true),
                    sig(plateau, 3) + (c.runs > 1 ? " (" + std::to_string(c.runs) + " runs)" : ""));
    values.push_back({{"phi_r", c.phi_r}, {"phi_b", c.phi_b}, {"plateau", plateau}});
  }
  fig.summary.values["curves"] = values;
  const Anchor z = anchor(all);
  data += z.block;
  plot += z.clause;
  std::string body = data + title_line(o) +
                     "set title '(c) polar correlation G(r) = <n_i·n_j>_r'\n"
                     "set xlabel " +
                     quoted(in_l ? "r / l" : "r (mm)") +
                     "\nset ylabel 'G(r)'\nset key top right\nset grid\n" + plot + "\n";
  fig.caption = "Fig. 3c: G(r) for " + std::to_string(curves.size()) + " states";
  fig.png = render(o, body, 820, 600, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 4a-g: bands

struct Band {
  const State* state = nullptr;
  std::vector<double> x, phi_r, phi_r_scaled, phi_b_scaled, p_par, p_perp, v_par, v_perp;
  double v_band = 0, v_band_error = 0, v_r = 0, v_r_error = 0, width = 0, mode_ratio = 0;
  std::string axis;
};

Figure bands(const Options& o, const Inputs& in) {
  const auto rs = some(in, "band-profile", "bands");
  std::vector<Band> all;
  for (const Result* r : rs) {
    Band b;
    b.state = in.state_of(*r);
    if (b.state == nullptr)
      throw bad("bands", "the trajectory of " + r->path() + " is not among the inputs");
    const double l = b.state->rod_length_mm;
    b.x = scaled(r->doubles("/x"), 1.0 / l);
    b.phi_r = r->doubles("/phi_r");
    b.phi_r_scaled = r->doubles("/phi_r_scaled");
    b.phi_b_scaled = r->doubles("/phi_b_scaled");
    const auto p = r->doubles("/P"), v = r->doubles("/V");
    b.p_par = column(p, 0, 2);
    b.p_perp = column(p, 1, 2);
    b.v_par = column(v, 0, 2);
    b.v_perp = column(v, 1, 2);
    b.v_band = r->number("/", "v_band");
    b.v_band_error = r->number("/", "v_band_error");
    b.v_r = r->number("/", "v_r");
    b.v_r_error = r->number("/", "v_r_error");
    b.width = r->number("/", "band_width") / l;
    b.mode_ratio = r->number("/", "mode_power_ratio");
    b.axis = r->text("/", "band_axis");
    all.push_back(std::move(b));
  }
  const auto nearest = [&](const std::vector<double>& target) -> const Band& {
    return *std::min_element(all.begin(), all.end(), [&](const Band& a, const Band& b) {
      const auto d = [&](const Band& x) {
        return std::hypot(x.state->target_phi_r() - target[0], x.state->target_phi_b() - target[1]);
      };
      return d(a) < d(b);
    });
  };
  const Band& a = nearest(o.panel_a);
  const Band& bc = nearest(o.panel_b);
  constexpr double kTol = 0.011;
  std::vector<const Band*> total, rods;
  for (const Band& b : all) {
    if (std::abs(b.state->target_phi_r() + b.state->target_phi_b() - o.band_total) < kTol)
      total.push_back(&b);
    if (std::abs(b.state->target_phi_r() - o.band_rods) < kTol)
      rods.push_back(&b);
  }
  std::sort(total.begin(), total.end(), [](const Band* x, const Band* y) {
    return x->state->target_phi_r() < y->state->target_phi_r();
  });
  std::sort(rods.begin(), rods.end(), [](const Band* x, const Band* y) {
    return x->state->target_phi_b() < y->state->target_phi_b();
  });
  Figure fig;
  std::string data;
  data += datablock("A", {a.x, a.phi_r_scaled, a.p_par, a.p_perp});
  data += datablock(
      "B", {bc.x, bc.phi_r_scaled, bc.phi_b_scaled, bc.p_par, bc.p_perp, bc.v_par, bc.v_perp});
  const auto family = [&](const std::vector<const Band*>& f, const std::string& prefix,
                          bool by_rods, std::string& profiles, std::string& speeds) {
    std::vector<double> key, vb, vbe, vr, vre;
    std::vector<Series> shown;
    profiles = "plot ";
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Band& b = *f[i];
      const std::string name = prefix + std::to_string(i);
      data += datablock(name, {b.x, b.phi_r});
      shown.emplace_back(b.x, b.phi_r);
      const double k = by_rods ? b.state->target_phi_r() : b.state->target_phi_b();
      profiles += std::string(i ? ", " : "") + "$" + name + " u 1:2 w l lt " +
                  std::to_string(i + 1) + " title " +
                  quoted(std::string(by_rods ? "Φ_r = " : "Φ_b = ") + fixed(k, 3));
      key.push_back(k);
      vb.push_back(b.v_band);
      vbe.push_back(b.v_band_error);
      vr.push_back(b.v_r);
      vre.push_back(b.v_r_error);
    }
    if (f.empty())
      profiles += "NaN notitle";
    const Anchor zp = anchor(shown), zs = anchor({{key, vb}, {key, vr}});
    profiles += zp.clause;
    data += zp.block + zs.block + datablock(prefix + "V", {key, vb, vbe, vr, vre});
    speeds = "plot $" + prefix + "V u 1:2:3 w yerrorlines pt 7 title 'v_{band}', $" + prefix +
             "V u 1:4:5 w yerrorlines pt 5 title 'v_r'" + zs.clause;
  };
  std::string d_plot, e_plot, f_plot, g_plot;
  family(total, "T", true, d_plot, e_plot);
  family(rods, "R", false, f_plot, g_plot);
  const std::string xl = "set xlabel 'x / l (band centre at 0, moving to +x)'\n";
  const Anchor za = anchor({{a.x, a.phi_r_scaled}, {a.x, a.p_par}}),
               zb = anchor({{bc.x, bc.phi_r_scaled}, {bc.x, bc.phi_b_scaled}}),
               zc = anchor({{bc.x, bc.p_par}, {bc.x, bc.v_par}});
  data += za.block + zb.block + zc.block;
  std::string body = data + multiplot(o, 2, 4) + "set grid\nset key top left font ',9'\n" + xl;
  body += "set title " +
          quoted("(a) " + state_label(a.state->target_phi_r(), a.state->target_phi_b())) +
          "\nset ylabel 'φ_r / max, P'\n"
          "plot $A u 1:2 w l lw 2 title 'φ_r/max', $A u 1:3 w l title 'P_x', $A u 1:4 w l "
          "title 'P_y'" +
          za.clause + "\n";
  body += "set title " +
          quoted("(b) " + state_label(bc.state->target_phi_r(), bc.state->target_phi_b())) +
          "\nset ylabel 'φ / max'\n"
          "plot $B u 1:2 w l lw 2 title 'φ_r/max', $B u 1:3 w l lw 2 title 'φ_b/max'" +
          zb.clause + "\n";
  body += "set title '(c) rods P and beads V (as in b)'\nset ylabel 'P, V'\n"
          "plot $B u 1:4 w l title 'P_x', $B u 1:5 w l title 'P_y', $B u 1:6 w l dt 2 title "
          "'V_x', $B u 1:7 w l dt 2 title 'V_y'" +
          zc.clause + "\n";
  body += "set title " + quoted("(d) φ_r(x) at Φ_r + Φ_b = " + fixed(o.band_total, 2)) +
          "\nset ylabel 'φ_r(x)'\n" + d_plot + "\n";
  body += "set xlabel 'Φ_r'\nset ylabel 'speed (mm/s)'\nset title " +
          quoted("(e) speeds at Φ_r + Φ_b = " + fixed(o.band_total, 2)) + "\n" + e_plot + "\n";
  body += xl + "set ylabel 'φ_r(x)'\nset title " +
          quoted("(f) φ_r(x) at Φ_r = " + fixed(o.band_rods, 2)) + "\n" + f_plot + "\n";
  body += "set xlabel 'Φ_b'\nset ylabel 'speed (mm/s)'\nset title " +
          quoted("(g) speeds at Φ_r = " + fixed(o.band_rods, 2)) + "\n" + g_plot + "\n";
  json values = json::array();
  for (const Band& b : all) {
    fig.summary.add("band, " + state_label(b.state->target_phi_r(), b.state->target_phi_b(), true),
                    "v_band = " + with_error(b.v_band, b.v_band_error) + " mm/s, v_r = " +
                        with_error(b.v_r, b.v_r_error) + " mm/s, width = " + sig(b.width, 3) +
                        " l, axis " + b.axis + ", mode ratio " + sig(b.mode_ratio, 3) +
                        (b.mode_ratio < 2 ? " (weak: no clear band)" : ""));
    values.push_back({{"phi_r", b.state->phi_r},
                      {"phi_b", b.state->phi_b},
                      {"v_band", b.v_band},
                      {"v_band_error", b.v_band_error},
                      {"v_r", b.v_r},
                      {"v_r_error", b.v_r_error},
                      {"width_l", b.width},
                      {"mode_power_ratio", b.mode_ratio}});
  }
  fig.summary.values["bands"] = values;
  fig.caption = "Fig. 4a-g: band profiles and speeds of " + std::to_string(all.size()) + " runs";
  fig.png = render(o, body, 1900, 900, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Figs. 6 and 7: orientation structure factors

struct Direction {
  double theta = 0;
  std::vector<double> k, q, s0, s0_error, s, fw_omega, bw_omega, fw_width, bw_width;
  std::size_t nomega = 0;
  double alpha = kNaN, alpha_error = kNaN, beta_f = kNaN, beta_f_error = kNaN, beta_b = kNaN,
         beta_b_error = kNaN;
};

std::vector<Direction> directions(const Result& r) {
  std::vector<Direction> out;
  const std::size_t n = r.count("/direction_");
  for (std::size_t d = 0; d < n; ++d) {
    const std::string g = "/direction_" + std::to_string(d);
    Direction x;
    x.theta = r.number(g, "theta");
    const auto m = r.doubles(g + "/m"), nn = r.doubles(g + "/n");
    for (std::size_t i = 0; i < m.size(); ++i)
      x.k.push_back(std::hypot(m[i], nn[i]));
    x.q = r.doubles(g + "/q");
    x.s0 = r.doubles(g + "/S0");
    x.s0_error = r.doubles(g + "/S0_error");
    x.s = r.doubles(g + "/S");
    const auto dims = r.dims(g + "/S");
    x.nomega = dims.size() == 2 ? dims[1] : 0;
    x.fw_omega = r.doubles(g + "/forward_omega");
    x.bw_omega = r.doubles(g + "/backward_omega");
    x.fw_width = r.doubles(g + "/forward_width");
    x.bw_width = r.doubles(g + "/backward_width");
    x.alpha = r.number_or(g, "alpha", kNaN);
    x.alpha_error = r.number_or(g, "alpha_error", kNaN);
    x.beta_f = r.number_or(g, "beta_forward", kNaN);
    x.beta_f_error = r.number_or(g, "beta_forward_error", kNaN);
    x.beta_b = r.number_or(g, "beta_backward", kNaN);
    x.beta_b_error = r.number_or(g, "beta_backward_error", kNaN);
    out.push_back(std::move(x));
  }
  if (out.empty())
    throw bad("sound", r.path() + ": no /direction_<d> groups");
  return out;
}

// theta in radians (rb-structure-factor stores the angles to the flock in radians).
std::string theta_text(double theta) {
  return "θ = " + sig(theta * 180 / std::numbers::pi, 3) + "°";
}

void flock_summary(const Result& r, Figure& fig) {
  const auto p = r.doubles("/runs/polar_order"), rods = r.doubles("/runs/rods");
  fig.summary.add("runs averaged, their P and rod count", std::to_string(p.size()) +
                                                              " run(s), P = " + sig(mean(p), 3) +
                                                              ", " + sig(mean(rods), 4) + " rods");
}

Figure sound_spectra(const Options& o, const Inputs& in) {
  const Result& r = single(in, "structure-factor", "sound-spectra");
  const auto dirs = directions(r);
  const auto omega = r.doubles("/omega");
  const double target = o.k > 0 ? o.k : r.number_or("/", "polar_k", 1);
  Figure fig;
  std::string data, plot_a = "plot ", plot_c = "plot ";
  json values = json::array();
  std::vector<Series> spectra, statics;
  std::vector<bool> heat_finite;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const Direction& x = dirs[d];
    if (x.k.empty() || x.nomega != omega.size())
      throw bad("sound-spectra",
                r.path() + ": direction " + std::to_string(d) + " has no spectra matching /omega");
    std::size_t j = 0;
    for (std::size_t i = 1; i < x.k.size(); ++i)
      if (std::abs(x.k[i] - target) < std::abs(x.k[j] - target))
        j = i;
    const std::vector<double> sj(x.s.begin() + j * x.nomega, x.s.begin() + (j + 1) * x.nomega);
    data += datablock("S" + std::to_string(d), {omega, sj});
    spectra.emplace_back(omega, sj);
    statics.emplace_back(x.q, x.s0);
    heat_finite.push_back(std::any_of(x.s.begin(), x.s.end(), [](double v) { return v > 0; }));
    const std::string lt = std::to_string(d + 1);
    plot_a += std::string(d ? ", " : "") + "$S" + std::to_string(d) + " u 1:2 w l lt " + lt +
              " title " + quoted(theta_text(x.theta) + ", k = " + sig(x.k[j], 3));
    data += datablock("Q" + std::to_string(d), {x.q, x.s0, x.s0_error});
    plot_c += std::string(d ? ", " : "") + "$Q" + std::to_string(d) +
              " u 1:2:3 w yerrorbars pt 7 lt " + lt + " title " +
              quoted(theta_text(x.theta) + ": α = " + with_error(x.alpha, x.alpha_error));
    // Heat map rows: omega, k index, log10 S.
    std::string heat = "$H" + std::to_string(d) + " << EOD\n";
    for (std::size_t i = 0; i < x.k.size(); ++i) {
      for (std::size_t w = 0; w < omega.size(); ++w) {
        const double v = x.s[i * x.nomega + w];
        heat += gp(omega[w]) + " " + std::to_string(i + 1) + " " +
                gp(v > 0 ? std::log10(v) : kNaN) + "\n";
      }
      heat += "\n";
    }
    data += heat + "EOD\n";
    fig.summary.add("alpha (S0 ~ q^-alpha), " + theta_text(x.theta) +
                        " (paper: 2 at 0°, 1.25 at 90°)",
                    with_error(x.alpha, x.alpha_error));
    values.push_back({{"theta", x.theta},
                      {"alpha", x.alpha},
                      {"alpha_error", x.alpha_error},
                      {"k_panel_a", x.k[j]}});
  }
  flock_summary(r, fig);
  fig.summary.values["directions"] = values;
  const Anchor za = anchor(spectra, false, true), zc = anchor(statics, true, true);
  data += za.block + zc.block;
  plot_a += za.clause;
  plot_c += zc.clause;
  std::string map;
  bool map_finite = false;
  if (r.has("/map/S0")) {
    const auto s0 = r.doubles("/map/S0");
    map_finite = std::any_of(s0.begin(), s0.end(), [](double v) { return v > 0; });
    const int m = static_cast<int>(r.number("/map", "k_max")), side = 2 * m + 1;
    map = "$M << EOD\n";
    for (int row = 0; row < side; ++row) {
      for (int c = 0; c < side; ++c) {
        const double v = s0[row * side + c];
        map += std::to_string(c - m) + " " + std::to_string(row - m) + " " +
               gp(v > 0 ? std::log10(v) : kNaN) + "\n";
      }
      map += "\n";
    }
    data += map + "EOD\n";
  }
  std::string body = data + multiplot(o, 2, 3) + "set grid\n";
  body += "set title '(a) S(q, ω) at one k per angle θ to the flock'\nset xlabel 'ω (rad/s)'\n"
          "set ylabel 'S(q, ω)'\nset logscale y\nset key top right font ',9'\n" +
          plot_a + "\nunset logscale\n";
  body += "set title '(c) S_0(q)'\nset xlabel 'q (mm^{-1})'\nset ylabel 'S_0(q)'\n"
          "set logscale xy\nset key bottom left font ',9'\n" +
          plot_c + "\nunset logscale\nunset grid\n";
  // An image whose values are all undefined has no colour range: pin one.
  const auto cb = [](bool finite) { return std::string(finite ? "" : "set cbrange [0:1]\n"); };
  if (!map.empty())
    body += "set title '(b) log_{10} S_0(q), lab frame'\nset xlabel 'm (q_x L / 2π)'\n"
            "set ylabel 'n (q_y L / 2π)'\nset size ratio -1\nset palette rgb 33,13,10\n" +
            cb(map_finite) +
            "plot $M u 1:2:3 w image notitle\nset size noratio\nset cbrange [*:*]\n";
  else
    body += "set multiplot next\n";
  body += "set palette rgb 33,13,10\n";
  for (std::size_t d = 0; d < dirs.size() && d < 3; ++d)
    body += "set title " + quoted("(b) log_{10} S(q, ω), " + theta_text(dirs[d].theta)) +
            "\nset xlabel 'ω (rad/s)'\nset ylabel 'k (q ≈ k 2π/L)'\n" + cb(heat_finite[d]) +
            "plot $H" + std::to_string(d) + " u 1:2:3 w image notitle\nset cbrange [*:*]\n";
  fig.caption = "Fig. 6: transverse orientation structure factors S(q, omega) and S0(q)";
  fig.png = render(o, body, 1700, 1000, fig);
  return fig;
}

Figure sound_dispersion(const Options& o, const Inputs& in) {
  const Result& r = single(in, "structure-factor", "sound-dispersion");
  const auto dirs = directions(r);
  Figure fig;
  std::string data, body;
  json values = json::array();
  const std::size_t nd = std::min<std::size_t>(dirs.size(), 3);
  std::vector<Anchor> z_omega, z_width;
  for (std::size_t d = 0; d < nd; ++d) {
    const Direction& x = dirs[d];
    data += datablock("W" + std::to_string(d),
                      {x.q, x.fw_omega, scaled(x.bw_omega, -1.0), x.fw_width, x.bw_width});
    z_omega.push_back(anchor({{x.q, x.fw_omega}, {x.q, scaled(x.bw_omega, -1.0)}}));
    z_width.push_back(anchor({{x.q, x.fw_width}, {x.q, x.bw_width}}, true, true));
    data += z_omega.back().block + z_width.back().block;
    fig.summary.add("beta (width ~ q^beta), " + theta_text(x.theta) +
                        ", along +q / along -q (paper: 1.6 at 0°; 0.6, 0.9 at 60°; 0.6 at 90°)",
                    with_error(x.beta_f, x.beta_f_error) + " / " +
                        with_error(x.beta_b, x.beta_b_error));
    values.push_back({{"theta", x.theta},
                      {"beta_forward", x.beta_f},
                      {"beta_forward_error", x.beta_f_error},
                      {"beta_backward", x.beta_b},
                      {"beta_backward_error", x.beta_b_error}});
  }
  std::string polar;
  if (r.has("/polar/forward_speed")) {
    const auto angle = r.doubles("/polar/angle_to_flock"), fw = r.doubles("/polar/forward_speed"),
               bw = r.doubles("/polar/backward_speed");
    std::vector<double> theta, speed;
    for (std::size_t i = 0; i < angle.size(); ++i) {
      theta.push_back(angle[i]);
      speed.push_back(std::abs(fw[i]));
      theta.push_back(angle[i] + std::numbers::pi);
      speed.push_back(std::abs(bw[i]));
    }
    const Anchor zv = anchor({{theta, speed}});
    data += datablock("V", {theta, speed}) + zv.block;
    polar = "set title '(d) v_s(θ) = ω_p/q at the polar k (mm/s)'\nunset xlabel\nunset ylabel\n"
            "set polar\nset angles radians\nset size square\nunset xtics\nunset ytics\n"
            "set border 0\nset raxis\nset rtics\nset grid polar\n"
            "plot $V u 1:2 w p pt 7 title 'v_s'" +
            zv.clause +
            "\nunset polar\nset size nosquare\nset border\n"
            "set xtics\nset ytics\nunset raxis\nunset rtics\nset grid nopolar\n";
    const auto at = [&](double target) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < theta.size(); ++i)
        if (std::abs(std::remainder(theta[i] - target, 2 * std::numbers::pi)) <
            std::abs(std::remainder(theta[best] - target, 2 * std::numbers::pi)))
          best = i;
      return std::make_pair(theta[best], speed[best]);
    };
    for (double deg : {0.0, 60.0, 90.0, 180.0}) {
      const auto [t, v] = at(deg * std::numbers::pi / 180);
      fig.summary.add("sound speed v_s near θ = " + sig(deg, 3) + "° (at " +
                          sig(t * 180 / std::numbers::pi, 3) + "°)",
                      sig(v, 3) + " mm/s");
    }
    fig.summary.values["polar"] = {{"theta", theta}, {"speed", speed}};
  }
  fig.summary.values["directions"] = values;
  flock_summary(r, fig);
  body = data + multiplot(o, 2, 4) + "set grid\nset key top left font ',9'\n";
  for (std::size_t d = 0; d < nd; ++d)
    body += "set title " +
            quoted("(" + std::string(1, static_cast<char>('a' + d)) + ") ω_p, " +
                   theta_text(dirs[d].theta)) +
            "\nset xlabel 'q (mm^{-1})'\nset ylabel 'ω_p (rad/s)'\nplot $W" + std::to_string(d) +
            " u 1:2 w lp pt 7 title 'along +q', $W" + std::to_string(d) +
            " u 1:3 w lp pt 5 title 'along −q'" + z_omega[d].clause + "\n";
  for (std::size_t d = nd; d < 3; ++d)
    body += "set multiplot next\n";
  body += polar.empty() ? "set multiplot next\n" : polar;
  body += "set key bottom right font ',9'\n";
  for (std::size_t d = 0; d < nd; ++d) {
    const Direction& x = dirs[d];
    body += "set title " + quoted("peak widths Δω, " + theta_text(x.theta)) +
            "\nset logscale xy\nset xlabel 'q (mm^{-1})'\nset ylabel 'Δω (rad/s)'\nplot $W" +
            std::to_string(d) + " u 1:4 w p pt 7 title " +
            quoted("+q: β = " + with_error(x.beta_f, x.beta_f_error)) + ", $W" + std::to_string(d) +
            " u 1:5 w p pt 5 title " + quoted("−q: β = " + with_error(x.beta_b, x.beta_b_error)) +
            z_width[d].clause + "\nunset logscale\n";
  }
  fig.caption = "Fig. 7: peak positions omega_p(q), widths and the polar plot of v_s(theta)";
  fig.png = render(o, body, 1900, 900, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 8a: giant number fluctuations

Figure number_fluctuations(const Options& o, const Inputs& in) {
  const auto rs = some(in, "number-fluctuations", "number-fluctuations");
  const auto phases = phase_labels(in);
  Figure fig;
  std::string data, plot = "plot ";
  json values = json::array();
  std::vector<Series> all;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const Result& r = *rs[i];
    const State* s = in.state_of(r);
    const auto n = r.doubles("/mean_N"), y = r.doubles("/delta_N_over_sqrt_mean_N"),
               e = r.doubles("/delta_N_error");
    std::vector<double> ye;
    for (std::size_t k = 0; k < n.size(); ++k)
      ye.push_back(n[k] > 0 ? e[k] / std::sqrt(n[k]) : kNaN);
    const double a = r.number("/", "exponent"), ae = r.number("/", "exponent_error");
    std::string label = s ? state_label(s->target_phi_r(), s->target_phi_b()) : file_name(r.path());
    std::string md = s ? state_label(s->target_phi_r(), s->target_phi_b(), true) : label;
    std::string tag;
    if (s != nullptr && phases.count(s->name)) {
      const std::string& p = phases.at(s->name);
      tag = p == "homogeneous_ordered" || p == "banded" ? "O" : p == "disordered" ? "D" : "";
      label += " (" + (tag.empty() ? p : tag) + ")";
      md += " (" + (tag.empty() ? "" : tag + ", ") + "rb-phase: " + p + ")";
    }
    data += datablock("N" + std::to_string(i), {n, y, ye});
    all.emplace_back(n, y);
    plot += std::string(i ? ", " : "") + "$N" + std::to_string(i) +
            " u 1:2:3 w yerrorlines pt 7 lt " + std::to_string(i + 1) + " title " +
            quoted(label + ": a = " + with_error(a, ae));
    fig.summary.add("exponent a of Delta N ~ <N>^a, " + md + " (Poisson 0.5; paper ~0.6 ordered)",
                    with_error(a, ae) + " (" + sig(r.number("/", "frames"), 4) + " frames)");
    values.push_back({{"label", md}, {"exponent", a}, {"exponent_error", ae}, {"tag", tag}});
  }
  fig.summary.values["states"] = values;
  const Anchor z = anchor(all, true, true);
  data += z.block;
  plot += z.clause;
  std::string body = data + title_line(o) +
                     "set title '(a) number fluctuations of the rods in centred sub-boxes'\n"
                     "set xlabel '<N>'\nset ylabel 'ΔN / <N>^{1/2}'\nset logscale xy\n"
                     "set key top left font ',9'\nset grid\n" +
                     plot + "\n";
  fig.caption =
      "Fig. 8a: Delta N / sqrt(<N>) versus <N> for " + std::to_string(rs.size()) + " states";
  fig.png = render(o, body, 900, 640, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 9: density autocorrelation

Figure density_autocorr(const Options& o, const Inputs& in) {
  const Result& r = single(in, "density-autocorr", "density-autocorr");
  const auto lag = r.doubles("/lag"), c = r.doubles("/C_normalised");
  struct Model {
    const char* name;
    const char* label;
    std::vector<const char*> params;
  };
  const Model models[] = {
      {"exponential", "A e^{-t/τ}", {"amplitude", "tau"}},
      {"double_exponential",
       "A_1 e^{-t/τ_1} + A_2 e^{-t/τ_2}",
       {"amplitude_1", "tau_1", "amplitude_2", "tau_2"}},
      {"logarithmic", "a − b ln t", {"a", "b"}},
      {"power_two_thirds", "A t^{−2/3}", {"amplitude"}},
  };
  Figure fig;
  std::vector<std::vector<double>> columns{lag, c};
  std::string curves;
  std::string best;
  double best_aic = std::numeric_limits<double>::infinity();
  json values = json::object();
  int col = 3;
  for (const auto& m : models) {
    const std::string g = std::string("/fits/") + m.name;
    if (!r.has(g) || r.number(g, "ok") == 0) {
      fig.summary.add(std::string("fit ") + m.name,
                      "failed: " + (r.has_attribute(g, "failure") ? r.text(g, "failure")
                                                                  : std::string("absent")));
      continue;
    }
    auto curve = r.doubles(g + "/curve");
    curve.resize(lag.size(), kNaN);
    columns.push_back(curve);
    const double aic = r.number(g, "aic"), r2 = r.number(g, "r_squared");
    std::string params;
    json jp = json::object();
    for (const char* p : m.params) {
      const double v = r.number(g, p), e = r.number_or(g, std::string(p) + "_error", kNaN);
      params += std::string(params.empty() ? "" : ", ") + p + " = " + with_error(v, e);
      jp[p] = v;
    }
    fig.summary.add(std::string("fit ") + m.name + " (AIC, R^2)",
                    params + "; AIC = " + sig(aic, 4) + ", R^2 = " + sig(r2, 3));
    values[m.name] = {{"params", jp}, {"aic", aic}, {"r_squared", r2}};
    curves += ", $C u 1:" + std::to_string(col) + " w l lw 2 title " +
              quoted(std::string(m.label) + " (AIC " + sig(aic, 3) + ")");
    ++col;
    if (aic < best_aic) {
      best_aic = aic;
      best = m.name;
    }
  }
  fig.summary.add("best fit by AIC (paper: two exponentials)", best.empty() ? "none" : best);
  values["best"] = best;
  fig.summary.values["fits"] = values;
  const Anchor zl = anchor({{lag, c}}), zs = anchor({{lag, c}}, false, true);
  std::string body = datablock("C", columns) + zl.block + zs.block + multiplot(o, 1, 2) +
                     "set grid\n" +
                     "set xlabel 't (s)'\nset ylabel 'C_σ(t) / C_σ(0)'\nset key top right "
                     "font ',9'\nset title 'C_σ(t) / C_σ(0), linear'\nplot $C u 1:2 w p pt 7 ps "
                     "0.6 title 'data'" +
                     curves + zl.clause +
                     "\nset logscale y\nset title 'semi-log'\nset yrange [1e-3:1.2]\n"
                     "plot $C u 1:2 w p pt 7 ps 0.6 title 'data'" +
                     curves + zs.clause + "\n";
  fig.caption = "Fig. 9: rod-density autocorrelation C_sigma(t)/C_sigma(0) with four fits";
  fig.png = render(o, body, 1400, 560, fig);
  return fig;
}

// ---------------------------------------------------------------------------------------------
// Fig. 12: P(t) from the aligned start

Figure order_time(const Options& o, const Inputs& in) {
  const auto rs = some(in, "order", "order-time");
  Figure fig;
  std::string data, plot = "plot ";
  json values = json::array();
  std::vector<Series> all;
  int i = 0;
  for (const Result* r : rs)
    for (std::size_t k = 0; k < r->count("/runs/"); ++k, ++i) {
      const std::string g = "/runs/" + std::to_string(k);
      const auto t = r->doubles(g + "/time"), p = r->doubles(g + "/polar_order");
      if (t.empty())
        continue;
      const State* s = in.state(r->text(g, "input"));
      const std::string label = (s ? state_label(s->target_phi_r(), s->target_phi_b()) + ", seed " +
                                         std::to_string(s->seed)
                                   : "run " + std::to_string(i));
      const std::string md =
          s ? state_label(s->target_phi_r(), s->target_phi_b(), true) + ", seed " +
                  std::to_string(s->seed) +
                  (s->initial != "random" ? std::string(", ") + s->initial : std::string())
            : label;
      data += datablock(std::string("P") + std::to_string(i), {t, p});
      all.emplace_back(t, p);
      plot += std::string(i ? ", " : "") + "$P" + std::to_string(i) + " u 1:2 w l lt " +
              std::to_string(i + 1) + " title " + quoted(label);
      const auto lowest = std::min_element(p.begin(), p.end()) - p.begin();
      fig.summary.add("P(t), " + md,
                      "P(0) = " + sig(p.front(), 3) + ", minimum " + sig(p[lowest], 3) +
                          " at t = " + sig(t[lowest] - t.front(), 3) + " s, final " +
                          sig(p.back(), 3) + " at t = " + sig(t.back() - t.front(), 3) +
                          " s, steady mean " +
                          with_error(r->number(g, "P_mean"), r->number(g, "P_error")));
      values.push_back({{"label", md},
                        {"P0", p.front()},
                        {"P_min", p[lowest]},
                        {"t_min", t[lowest] - t.front()},
                        {"P_final", p.back()}});
    }
  fig.summary.values["runs"] = values;
  const Anchor z = anchor(all);
  data += z.block;
  plot += z.clause;
  std::string body = data + title_line(o) +
                     "set title 'P(t) from all rods aligned along +x, everything at rest'\n"
                     "set xlabel 't (s)'\nset ylabel 'P(t)'\nset yrange [*:1.01]\n"
                     "set key bottom right\nset grid\n" +
                     plot + "\n";
  fig.caption = "Fig. 12: polar order P(t) from the aligned start at rest";
  fig.png = render(o, body, 820, 560, fig);
  return fig;
}

using Recipe = std::function<Figure(const Options&, const Inputs&)>;

const std::vector<std::pair<std::string, Recipe>>& recipes() {
  static const std::vector<std::pair<std::string, Recipe>> table = {
      {"orientation", orientation},
      {"phase-diagram", phase_diagram},
      {"snapshots", snapshots},
      {"order-vs-beads", order_vs_beads},
      {"polar-correlation", polar_correlation},
      {"bands", bands},
      {"sound-spectra", sound_spectra},
      {"sound-dispersion", sound_dispersion},
      {"number-fluctuations", number_fluctuations},
      {"density-autocorr", density_autocorr},
      {"order-time", order_time},
  };
  return table;
}

} // namespace

std::vector<std::string> recipe_names() {
  std::vector<std::string> out;
  for (const auto& [name, recipe] : recipes())
    out.push_back(name);
  return out;
}

Figure make_figure(const Options& options, const Inputs& inputs) {
  for (const auto& [name, recipe] : recipes())
    if (name == options.recipe)
      return recipe(options, inputs);
  throw std::invalid_argument("unknown figure '" + options.recipe + "' (see --help)");
}

} // namespace rodbead::analyses::figure
