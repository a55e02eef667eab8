// Cairo rendering of a frame (see snapshot.hpp), the PNG provenance chunk, and the movie path.
#include "snapshot.hpp"

#include <cairo.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "geometry.hpp"

namespace rodbead::analyses::snapshot {

const char* const kHelp =
    R"(rb-snapshot: top-view PNG of a frame (rods coloured by heading, beads grey)

usage: rb-snapshot --in TRAJ.h5 --out IMAGE.png [options]
       rb-snapshot --in TRAJ.h5 --out MOVIE.mp4 --movie [options]

  --in FILE        trajectory (docs/h5md.md)
  --out FILE       PNG (or, with --movie, the movie), written atomically
  --frame K        frame to draw (default: the last)
  --pixels W       image side in pixels (default 1600)
  --movie          render every --every-th frame and assemble them with ffmpeg (must be on PATH)
  --every K        frame stride of the movie (default 1)
  --fps F          movie frame rate (default 25)
  --help, --build-info
)";

std::string build_info() {
  return analysis_build_info("snapshot");
}

Rgb heading_colour(double angle) {
  const double h = reader::wrap(angle, 2 * std::numbers::pi) / (std::numbers::pi / 3);
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  switch (static_cast<int>(h) % 6) {
  case 0:
    return {1, x, 0};
  case 1:
    return {x, 1, 0};
  case 2:
    return {0, 1, x};
  case 3:
    return {0, x, 1};
  case 4:
    return {x, 0, 1};
  default:
    return {1, 0, x};
  }
}

FrameView read_view(const reader::Trajectory& t, std::size_t frame) {
  FrameView v;
  v.box_length = t.box_length();
  if (t.rods() > 0) {
    v.rod = t.rod_geometry();
    auto rods = t.read_rods(frame, reader::kPosition | reader::kOrientation);
    v.rod_position = std::move(rods.position);
    v.rod_axis = std::move(rods.orientation);
  }
  if (t.beads() > 0) {
    v.bead_position = t.read_beads(frame, reader::kPosition).position;
    v.bead_radius = t.bead_radii();
  }
  return v;
}

namespace {

std::uint32_t crc32(const unsigned char* data, std::size_t size, std::uint32_t crc = 0xffffffffu) {
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k)
      crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc;
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out += static_cast<char>((v >> shift) & 0xff);
}

// Inserts a tEXt chunk (keyword, NUL, text) right after the 8-byte signature and the IHDR chunk.
std::string with_text_chunk(const std::string& png, const std::string& keyword,
                            const std::string& text) {
  std::string body = "tEXt" + keyword + '\0' + text;
  std::string chunk;
  put_u32(chunk, static_cast<std::uint32_t>(body.size() - 4));
  chunk += body;
  put_u32(chunk,
          crc32(reinterpret_cast<const unsigned char*>(body.data()), body.size()) ^ 0xffffffffu);
  const std::size_t after_ihdr = 8 + 4 + 4 + 13 + 4;
  return png.substr(0, after_ihdr) + chunk + png.substr(after_ihdr);
}

// Calls draw(x, y) at each periodic image of (x, y) whose disc of radius `reach` meets the box.
template <typename Draw> void at_images(double x, double y, double reach, double L, Draw&& draw) {
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      const double xi = x + i * L, yj = y + j * L;
      if (xi + reach < 0 || xi - reach > L || yj + reach < 0 || yj - reach > L)
        continue;
      draw(xi, yj);
    }
}

void draw_beads(cairo_t* cr, const FrameView& v) {
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  for (std::size_t i = 0; i < v.bead_position.size(); ++i) {
    const double r = v.bead_radius[i];
    at_images(reader::wrap(v.bead_position[i][0], v.box_length),
              reader::wrap(v.bead_position[i][1], v.box_length), r, v.box_length,
              [&](double x, double y) {
                cairo_new_sub_path(cr);
                cairo_arc(cr, x, y, r, 0, 2 * std::numbers::pi);
              });
  }
  cairo_fill(cr);
}

void draw_rods(cairo_t* cr, const FrameView& v, double line_width) {
  cairo_set_line_width(cr, line_width);
  const double reach = v.rod.length;
  for (std::size_t i = 0; i < v.rod_position.size(); ++i) {
    const auto& a = v.rod_axis[i];
    const auto c = heading_colour(std::atan2(a[1], a[0]));
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    at_images(reader::wrap(v.rod_position[i][0], v.box_length),
              reader::wrap(v.rod_position[i][1], v.box_length), reach, v.box_length,
              [&](double x, double y) {
                for (std::size_t k = 0; k < v.rod.sphere_offset.size(); ++k) {
                  const double s = v.rod.sphere_offset[k];
                  cairo_new_sub_path(cr);
                  cairo_arc(cr, x + s * a[0], y + s * a[1], v.rod.sphere_radius[k], 0,
                            2 * std::numbers::pi);
                }
              });
    cairo_stroke(cr);
  }
}

std::string png_bytes(const FrameView& v, int pixels) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pixels, pixels);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double scale = pixels / v.box_length;
  // World coordinates in mm with y up, the box [0, L)^2 filling the image.
  cairo_translate(cr, 0, pixels);
  cairo_scale(cr, scale, -scale);
  cairo_rectangle(cr, 0, 0, v.box_length, v.box_length);
  cairo_clip(cr);
  draw_beads(cr, v);
  draw_rods(cr, v, std::max(1.0 / scale, 0.06));
  cairo_reset_clip(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0 / scale);
  cairo_rectangle(cr, 0, 0, v.box_length, v.box_length);
  cairo_stroke(cr);
  std::string png;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  const auto status = cairo_surface_write_to_png_stream(surface, append, &png);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cairo could not encode the PNG");
  return png;
}

void write_atomically(const std::string& path, const std::string& bytes) {
  const std::string temp = path + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream out(temp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::filesystem::remove(temp);
      throw std::runtime_error(path + ": cannot write");
    }
  }
  std::filesystem::rename(temp, path);
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr)
    return false;
  const std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const auto candidate = std::filesystem::path(dirs.substr(start, end - start)) / program;
    if (access(candidate.c_str(), X_OK) == 0)
      return true;
    start = end + 1;
  }
  return false;
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void make_movie(const reader::Trajectory& t, const reader::CommandLine& cl, int pixels,
                const std::string& out_path, const std::string& provenance) {
  if (!on_path("ffmpeg"))
    throw std::runtime_error("--movie needs ffmpeg, which is not on the PATH; nothing written");
  const long every = cl.integer("--every", 1);
  const double fps = cl.number("--fps", 25);
  if (every < 1 || !(fps > 0))
    throw std::invalid_argument("need --every >= 1 and --fps > 0");
  const auto dir = std::filesystem::path(out_path + ".frames-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  int index = 0;
  for (std::size_t f = 0; f < t.frames(); f += every) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", index++);
    write_atomically((dir / name).string(),
                     with_text_chunk(png_bytes(read_view(t, f), pixels), "rodbead", provenance));
  }
  const std::string temp = out_path + ".tmp-" + std::to_string(getpid()) + ".mp4";
  const std::string command = "ffmpeg -loglevel error -y -framerate " + std::to_string(fps) +
                              " -i " + quoted((dir / "frame_%06d.png").string()) +
                              " -pix_fmt yuv420p -vf " + quoted("pad=ceil(iw/2)*2:ceil(ih/2)*2") +
                              " " + quoted(temp);
  const int status = std::system(command.c_str());
  std::filesystem::remove_all(dir);
  if (status != 0) {
    std::filesystem::remove(temp);
    throw std::runtime_error("ffmpeg failed (status " + std::to_string(status) + ")");
  }
  std::filesystem::rename(temp, out_path);
}

} // namespace

void render_png(const FrameView& view, int pixels, const std::string& path,
                const std::string& provenance) {
  write_atomically(path, with_text_chunk(png_bytes(view, pixels), "rodbead", provenance));
}

void run_command(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in"},
                                {"--out"},
                                {"--frame"},
                                {"--pixels"},
                                {"--movie", false, true},
                                {"--every"},
                                {"--fps"}});
  const reader::Trajectory t(cl.text("--in"));
  const std::string out_path = cl.text("--out");
  const long pixels = cl.integer("--pixels", 1600);
  if (pixels < 16 || pixels > 16384)
    throw std::invalid_argument("--pixels must be 16..16384");
  if (t.frames() == 0)
    throw reader::Error(t.path() + ": no frames");
  const long frame = cl.integer("--frame", static_cast<long>(t.frames()) - 1);
  if (frame < 0 || static_cast<std::size_t>(frame) >= t.frames())
    throw reader::Error(t.path() + ": --frame " + std::to_string(frame) + " out of range (" +
                        std::to_string(t.frames()) + " frames)");
  nlohmann::ordered_json provenance;
  provenance["input"] = t.path();
  provenance["frame"] = cl.has("--movie") ? -1 : frame;
  provenance["time_s"] = t.times()[frame];
  provenance["pixels"] = pixels;
  provenance["every"] = cl.integer("--every", 1);
  provenance["build_info"] = nlohmann::json::parse(build_info());
  if (cl.has("--movie"))
    make_movie(t, cl, static_cast<int>(pixels), out_path, provenance.dump());
  else
    render_png(read_view(t, frame), static_cast<int>(pixels), out_path, provenance.dump());
}

} // namespace rodbead::analyses::snapshot
