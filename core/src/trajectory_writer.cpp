// H5MD trajectory writer; the layout is docs/h5md.md.
#include "rodbead/trajectory_writer.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include "build_info_json.hpp"
#include "hdf5_util.hpp"

namespace rodbead {

double polar_order(const RodState& rods, double* mean_x, double* mean_y) {
  double sx = 0, sy = 0;
  for (const Vec3& a : rods.axis) {
    const double norm = std::hypot(a.x(), a.y());
    if (norm > 0)
      sx += a.x() / norm, sy += a.y() / norm;
  }
  const double n = rods.size() ? double(rods.size()) : 1.0;
  if (mean_x)
    *mean_x = sx / n;
  if (mean_y)
    *mean_y = sy / n;
  return std::hypot(sx, sy) / n;
}

namespace {

constexpr int kCompression = 1; // deflate level: fast, and most of the gain
const char* kDiagnostics[] = {"max_overlap_over_diameter",
                              "unresolved_contacts",
                              "solver_iterations",
                              "contacts",
                              "energy_clamps",
                              "kinetic_energy_rods",
                              "kinetic_energy_beads",
                              "rotational_energy_rods",
                              "rotational_energy_beads",
                              "nan_count"};

using h5::Handle;
using h5::Series;

// The per-frame series of one species group.
struct SpeciesSeries {
  Series step, time, position, image, velocity, orientation, angular_velocity, edges;
  std::vector<double> vec_buffer;
  std::vector<std::int32_t> image_buffer;
};

void link(hid_t file, const std::string& target, const std::string& where) {
  if (H5Lcreate_hard(file, target.c_str(), file, where.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
    throw h5::Error("cannot link " + where);
}

// position/{step,time,value}; the other elements' step and time are hard links to these.
void create_species(hid_t file, const std::string& group, std::size_t n, bool rods, bool periodic,
                    SpeciesSeries& s) {
  Handle g = h5::create_group(file, group);
  Handle box = h5::create_group(g, "box");
  h5::write_attribute(box, "dimension", std::int64_t(3));
  const std::string side = periodic ? "periodic" : "none"; // none inside a lateral wall
  h5::write_attribute(box, "boundary", std::vector<std::string>{side, side, "none"});
  h5::create_group(g, "position");
  s.step = Series::create<std::int64_t>(file, group + "/position/step", {}, "", kCompression);
  s.time = Series::create<double>(file, group + "/position/time", {}, "s", kCompression);
  const hsize_t N = n;
  s.position = Series::create<double>(file, group + "/position/value", {N, 3}, "mm", kCompression);
  auto timed = [&](const std::string& name, auto tag, std::vector<hsize_t> row,
                   const std::string& unit) {
    h5::create_group(g, name);
    link(file, group + "/position/step", group + "/" + name + "/step");
    link(file, group + "/position/time", group + "/" + name + "/time");
    return Series::create<decltype(tag)>(file, group + "/" + name + "/value", row, unit,
                                         kCompression);
  };
  s.image = timed("image", std::int32_t{}, {N, 3}, "");
  s.velocity = timed("velocity", double{}, {N, 3}, "mm s-1");
  if (rods)
    s.orientation = timed("orientation", double{}, {N, 3}, "1");
  s.angular_velocity = timed("angular_velocity", double{}, {N, 3}, "rad s-1");
  s.edges = timed("box/edges", double{}, {3}, "mm");
}

void open_species(hid_t file, const std::string& group, bool rods, SpeciesSeries& s) {
  s.step = Series::open<std::int64_t>(file, group + "/position/step");
  s.time = Series::open<double>(file, group + "/position/time");
  s.position = Series::open<double>(file, group + "/position/value");
  s.image = Series::open<std::int32_t>(file, group + "/image/value");
  s.velocity = Series::open<double>(file, group + "/velocity/value");
  if (rods)
    s.orientation = Series::open<double>(file, group + "/orientation/value");
  s.angular_velocity = Series::open<double>(file, group + "/angular_velocity/value");
  s.edges = Series::open<double>(file, group + "/box/edges/value");
}

} // namespace

struct TrajectoryWriter::Impl {
  const Model& model;
  Handle file;
  bool has_rods, has_beads;
  SpeciesSeries rods, beads;
  Series obs_step, obs_time, plate_height, polar_order, polar_vector;
  std::map<std::string, Series> diagnostics;
  std::int64_t frames = 0;
  explicit Impl(const Model& m)
      : model(m), has_rods(m.rod_count > 0), has_beads(m.bead_count > 0) {}
};

namespace {

void write_header(hid_t file, const Model& m) {
  Handle h5md = h5::create_group(file, "h5md");
  h5::write_attribute(h5md, "version", std::vector<int>{1, 1});
  Handle author = h5::create_group(h5md, "author");
  h5::write_attribute(author, "name", std::string("rodbead"));
  Handle creator = h5::create_group(h5md, "creator");
  h5::write_attribute(creator, "name", std::string("rodbead"));
  h5::write_attribute(creator, "version", std::string(build_info_json("rodbead", {"core"})));
  Handle params = h5::create_group(file, "parameters");
  h5::write_attribute(params, "scene", m.scene.dump());
  h5::write_attribute(params, "seed", std::int64_t(m.seed));
  h5::write_attribute(params, "build_info", build_info_json("rodbead", {"core"}));
  h5::write_attribute(params, "gamma", m.gamma());
  h5::write_attribute(params, "rod_length_mm", m.rod.length);
  h5::write_attribute(params, "box_mm", m.box_length);
  Handle geometry = h5::create_group(params, "rod_geometry");
  h5::write_array(geometry, "sphere_offset_mm", m.rod.offset, "mm");
  h5::write_array(geometry, "sphere_radius_mm", m.rod.radius, "mm");
  h5::write_attribute(geometry, "mass_mg", m.rod.mass);
  h5::write_attribute(geometry, "inertia_axis", m.rod.inertia_axis);
  h5::write_attribute(geometry, "inertia_perp", m.rod.inertia_perp);
  h5::write_attribute(geometry, "projected_area_mm2", m.rod.projected_area);
  h5::write_attribute(geometry, "length_mm", m.rod.length);
}

void write_static_species(hid_t file, const std::string& group, std::int64_t first_id,
                          std::size_t n, std::int32_t species, double mass, double radius) {
  Handle g = h5::open_group(file, group);
  std::vector<std::int64_t> ids(n);
  for (std::size_t i = 0; i < n; ++i)
    ids[i] = first_id + std::int64_t(i);
  h5::write_array(g, "id", ids);
  h5::write_array(g, "species", std::vector<std::int32_t>(n, species));
  h5::write_array(g, "mass", std::vector<double>(n, mass), "mg");
  if (radius > 0)
    h5::write_array(g, "radius", std::vector<double>(n, radius), "mm");
}

void create_observables(hid_t file, TrajectoryWriter::Impl& w) {
  Handle obs = h5::create_group(file, "observables");
  h5::create_group(obs, "plate_height");
  w.obs_step =
      Series::create<std::int64_t>(file, "observables/plate_height/step", {}, "", kCompression);
  w.obs_time = Series::create<double>(file, "observables/plate_height/time", {}, "s", kCompression);
  w.plate_height =
      Series::create<double>(file, "observables/plate_height/value", {}, "mm", kCompression);
  auto element = [&](const std::string& name, std::vector<hsize_t> row, const std::string& unit) {
    h5::create_group(file, "observables/" + name);
    link(file, "observables/plate_height/step", "observables/" + name + "/step");
    link(file, "observables/plate_height/time", "observables/" + name + "/time");
    return Series::create<double>(file, "observables/" + name + "/value", row, unit, kCompression);
  };
  if (w.has_rods) {
    w.polar_order = element("polar_order", {}, "1");
    w.polar_vector = element("polar_vector", {2}, "1");
  }
  h5::create_group(obs, "diagnostics");
  for (const char* name : kDiagnostics)
    w.diagnostics[name] = element(std::string("diagnostics/") + name, {}, "");
}

void open_observables(hid_t file, TrajectoryWriter::Impl& w) {
  w.obs_step = Series::open<std::int64_t>(file, "observables/plate_height/step");
  w.obs_time = Series::open<double>(file, "observables/plate_height/time");
  w.plate_height = Series::open<double>(file, "observables/plate_height/value");
  if (w.has_rods) {
    w.polar_order = Series::open<double>(file, "observables/polar_order/value");
    w.polar_vector = Series::open<double>(file, "observables/polar_vector/value");
  }
  for (const char* name : kDiagnostics)
    w.diagnostics[name] =
        Series::open<double>(file, std::string("observables/diagnostics/") + name + "/value");
}

void append_species(const Model& m, const State& s, const std::vector<Vec3>& position,
                    const std::vector<Vec3>& velocity, const std::vector<Vec3>* orientation,
                    const std::vector<Vec3>& angular_velocity, SpeciesSeries& out) {
  const std::size_t n = position.size();
  const double box = m.box_length;
  out.vec_buffer.resize(3 * n);
  out.image_buffer.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      const bool wrap = m.periodic() && d < 2;
      const double image = wrap ? std::floor(position[i][d] / box) : 0.0;
      out.vec_buffer[3 * i + d] = position[i][d] - image * box;
      out.image_buffer[3 * i + d] = std::int32_t(image);
    }
  }
  out.step.append(&s.step);
  out.time.append(&s.time);
  out.position.append(out.vec_buffer.data());
  out.image.append(out.image_buffer.data());
  auto put = [&](const std::vector<Vec3>& v, Series& series) {
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d)
        out.vec_buffer[3 * i + d] = v[i][d];
    series.append(out.vec_buffer.data());
  };
  put(velocity, out.velocity);
  if (orientation)
    put(*orientation, out.orientation);
  put(angular_velocity, out.angular_velocity);
  const double edges[3] = {box, box, m.gap};
  out.edges.append(edges);
}

struct Energies {
  double translational = 0, rotational = 0;
};

Energies rod_energies(const Model& m, const RodState& r) {
  Energies e;
  for (std::size_t i = 0; i < r.size(); ++i) {
    e.translational += 0.5 * m.rod.mass * r.velocity[i].squaredNorm();
    const Vec3& w = r.angular_velocity[i];
    const double along = w.dot(r.axis[i]);
    e.rotational += 0.5 * (m.rod.inertia_perp * (w.squaredNorm() - along * along) +
                           m.rod.inertia_axis * along * along);
  }
  return e;
}

Energies bead_energies(const Model& m, const BeadState& b) {
  Energies e;
  for (std::size_t i = 0; i < b.size(); ++i) {
    e.translational += 0.5 * m.bead_mass * b.velocity[i].squaredNorm();
    e.rotational += 0.5 * m.bead_inertia * b.angular_velocity[i].squaredNorm();
  }
  return e;
}

template <class V> std::size_t count_nonfinite(const std::vector<V>& values) {
  std::size_t bad = 0;
  for (const auto& v : values)
    bad += !v.allFinite();
  return bad;
}

std::map<std::string, double> diagnostics_of(const Model& m, const State& s) {
  const Diagnostics& d = s.diagnostics;
  const Energies rods = rod_energies(m, s.rods), beads = bead_energies(m, s.beads);
  const double nan =
      double(count_nonfinite(s.rods.position) + count_nonfinite(s.rods.velocity) +
             count_nonfinite(s.rods.angular_velocity) + count_nonfinite(s.rods.axis) +
             count_nonfinite(s.beads.position) + count_nonfinite(s.beads.velocity) +
             count_nonfinite(s.beads.angular_velocity));
  return {{"max_overlap_over_diameter", d.max_overlap_over_diameter},
          {"unresolved_contacts", double(d.unresolved_contacts)},
          {"solver_iterations", double(d.max_solver_sweeps)},
          {"contacts", d.steps ? double(d.contact_steps) / double(d.steps) : 0.0},
          {"energy_clamps", double(d.energy_clamps)},
          {"kinetic_energy_rods", rods.translational},
          {"kinetic_energy_beads", beads.translational},
          {"rotational_energy_rods", rods.rotational},
          {"rotational_energy_beads", beads.rotational},
          {"nan_count", nan}};
}

} // namespace

TrajectoryWriter::TrajectoryWriter(const std::string& path, const Model& m)
    : impl_(std::make_unique<Impl>(m)) {
  impl_->file = h5::create_file(path);
  const hid_t f = impl_->file;
  write_header(f, m);
  Handle particles = h5::create_group(f, "particles");
  if (impl_->has_rods) {
    create_species(f, "particles/rods", m.rod_count, true, m.periodic(), impl_->rods);
    write_static_species(f, "particles/rods", 0, m.rod_count, 0, m.rod.mass, 0);
  }
  if (impl_->has_beads) {
    create_species(f, "particles/beads", m.bead_count, false, m.periodic(), impl_->beads);
    write_static_species(f, "particles/beads", std::int64_t(m.rod_count), m.bead_count, 1,
                         m.bead_mass, m.bead_radius);
  }
  create_observables(f, *impl_);
}

TrajectoryWriter::TrajectoryWriter(const std::string& path, const Model& m, std::int64_t frames)
    : impl_(std::make_unique<Impl>(m)) {
  impl_->file = h5::open_file(path, true);
  const hid_t f = impl_->file;
  if (impl_->has_rods)
    open_species(f, "particles/rods", true, impl_->rods);
  if (impl_->has_beads)
    open_species(f, "particles/beads", false, impl_->beads);
  open_observables(f, *impl_);
  if (std::int64_t(impl_->obs_step.frames()) < frames)
    throw h5::Error(path + " has fewer frames than its checkpoint");
  for (SpeciesSeries* s : {&impl_->rods, &impl_->beads}) {
    if ((s == &impl_->rods && !impl_->has_rods) || (s == &impl_->beads && !impl_->has_beads))
      continue;
    for (Series* series : {&s->step, &s->time, &s->position, &s->image, &s->velocity,
                           &s->angular_velocity, &s->edges})
      series->truncate(hsize_t(frames));
    if (s == &impl_->rods)
      s->orientation.truncate(hsize_t(frames));
  }
  for (Series* series : {&impl_->obs_step, &impl_->obs_time, &impl_->plate_height})
    series->truncate(hsize_t(frames));
  if (impl_->has_rods) {
    impl_->polar_order.truncate(hsize_t(frames));
    impl_->polar_vector.truncate(hsize_t(frames));
  }
  for (auto& [name, series] : impl_->diagnostics)
    series.truncate(hsize_t(frames));
  impl_->frames = frames;
}

TrajectoryWriter::~TrajectoryWriter() = default;

void TrajectoryWriter::append(const State& s) {
  Impl& w = *impl_;
  const Model& m = w.model;
  if (w.has_rods)
    append_species(m, s, s.rods.position, s.rods.velocity, &s.rods.axis, s.rods.angular_velocity,
                   w.rods);
  if (w.has_beads)
    append_species(m, s, s.beads.position, s.beads.velocity, nullptr, s.beads.angular_velocity,
                   w.beads);
  w.obs_step.append(&s.step);
  w.obs_time.append(&s.time);
  const double base = m.base_height(s.time);
  w.plate_height.append(&base);
  if (w.has_rods) {
    double mean[2];
    const double p = polar_order(s.rods, &mean[0], &mean[1]);
    w.polar_order.append(&p);
    w.polar_vector.append(mean);
  }
  for (const auto& [name, value] : diagnostics_of(m, s))
    w.diagnostics.at(name).append(&value);
  ++w.frames;
}

std::int64_t TrajectoryWriter::frames() const {
  return impl_->frames;
}

void TrajectoryWriter::flush() {
  H5Fflush(impl_->file, H5F_SCOPE_GLOBAL);
}

} // namespace rodbead
