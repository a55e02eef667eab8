// rb-snapshot: the hue of a heading, rods drawn in their heading's colour at the right place
// (y up, to scale), beads grey, empty space white, a bead across the periodic edge drawn on the
// far side too, provenance in a tEXt chunk, and --movie refused with a clear error (and nothing
// written) when ffmpeg is not on the PATH.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include "snapshot.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
namespace sn = rodbead::analyses::snapshot;

namespace {

constexpr double kL = 20;    // mm
constexpr int kPixels = 400; // 20 px per mm

struct Image {
  cairo_surface_t* surface;
  explicit Image(const std::string& path)
      : surface(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Image() { cairo_surface_destroy(surface); }
  // Colour at world point (x, y) in mm (y up).
  std::array<int, 3> at(double x, double y) const {
    const int col = static_cast<int>(x / kL * kPixels),
              row = static_cast<int>((kL - y) / kL * kPixels);
    const auto* data = cairo_image_surface_get_data(surface);
    const auto pixel = *reinterpret_cast<const std::uint32_t*>(
        data + row * cairo_image_surface_get_stride(surface) + 4 * col);
    return {int(pixel >> 16 & 255), int(pixel >> 8 & 255), int(pixel & 255)};
  }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

} // namespace

TEST(Snapshot, HeadingHues) {
  EXPECT_EQ(sn::heading_colour(0), (sn::Rgb{1, 0, 0}));
  const auto green = sn::heading_colour(2 * std::numbers::pi / 3);
  EXPECT_NEAR(green[0], 0, 1e-12);
  EXPECT_NEAR(green[1], 1, 1e-12);
  const auto blue = sn::heading_colour(-2 * std::numbers::pi / 3); // = 4 pi / 3
  EXPECT_NEAR(blue[2], 1, 1e-12);
  EXPECT_NEAR(blue[0], 0, 1e-12);
}

TEST(Snapshot, DrawsRodsBeadsAndPeriodicImagesToScale) {
  sn::FrameView v;
  v.box_length = kL;
  v.rod = synthetic::paper_rod_geometry();
  v.rod_position = {{10, 12, 0.5}};
  v.rod_axis = {{0, 1, 0}}; // heading +y: hue pi/2 = (0.5, 1, 0), yellow-green
  v.bead_position = {{5, 5, 0.4}, {0.1, 15, 0.4}};
  v.bead_radius = {0.4, 0.4};
  const std::string path = synthetic::temp_path("snap.png");
  sn::render_png(v, kPixels, path, "{\"test\":1}");
  const Image image(path);
  ASSERT_EQ(cairo_surface_status(image.surface), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image.surface), kPixels);
  EXPECT_EQ(image.at(5, 5), (std::array<int, 3>{153, 153, 153}));     // bead centre, grey 0.6
  EXPECT_EQ(image.at(19.8, 15), (std::array<int, 3>{153, 153, 153})); // its periodic image
  EXPECT_EQ(image.at(3, 17), (std::array<int, 3>{255, 255, 255}));    // empty
  // The outline of the middle sphere (offset s_8, radius 0.44) crosses x = 10 + 0.44 at y = 12 +
  // s_8.
  const double s = v.rod.sphere_offset[8];
  int best_green = 0, best_blue = 255;
  for (double dx = -0.05; dx <= 0.05; dx += 0.025) {
    const auto c = image.at(10 + v.rod.sphere_radius[8] + dx, 12 + s);
    if (c[1] - c[2] > best_green - best_blue) {
      best_green = c[1];
      best_blue = c[2];
    }
  }
  EXPECT_GT(best_green - best_blue, 120) << "no green-yellow outline where the rod should be";
  const std::string bytes = slurp(path);
  EXPECT_NE(bytes.find(std::string("tEXtrodbead\0{\"test\":1}", 22)), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Snapshot, CommandWritesAPngAndRefusesAMovieWithoutFfmpeg) {
  synthetic::SyntheticHeader header;
  header.box_length = kL;
  header.rods = 3;
  header.beads = 10;
  const std::string traj = synthetic::temp_path("snap.h5"), png = synthetic::temp_path("snap.png");
  {
    synthetic::SyntheticWriter writer(traj, header);
    for (int f = 0; f < 3; ++f)
      writer.add_frame(f, f, {}, {});
  }
  synthetic::call_command(sn::run_command, {"--in", traj, "--out", png, "--pixels", "64"});
  const std::string bytes = slurp(png);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_NE(bytes.find("rb-snapshot"), std::string::npos); // the build info
  EXPECT_THROW(
      synthetic::call_command(sn::run_command, {"--in", traj, "--out", png + "2", "--frame", "3"}),
      reader::Error);
  const std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent", 1);
  const std::string movie = synthetic::temp_path("movie.mp4");
  try {
    synthetic::call_command(sn::run_command, {"--in", traj, "--out", movie, "--movie"});
    ADD_FAILURE() << "--movie without ffmpeg must fail";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos);
  }
  setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(std::filesystem::exists(movie));
  EXPECT_FALSE(std::filesystem::exists(png + "2"));
  for (const auto& f : {traj, png})
    std::filesystem::remove(f);
}

TEST(Snapshot, MovieFromFramesWhenFfmpegIsThere) {
  // ffmpeg is optional (not among the packages `make test` installs): skip without it.
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no ffmpeg";
  synthetic::SyntheticHeader header;
  header.box_length = kL;
  header.rods = 3;
  header.beads = 10;
  const std::string traj = synthetic::temp_path("movie_src.h5");
  const std::string movie = synthetic::temp_path("movie_out.mp4");
  {
    synthetic::SyntheticWriter writer(traj, header);
    for (int f = 0; f < 4; ++f)
      writer.add_frame(f, f, {}, {});
  }
  synthetic::call_command(
      sn::run_command, {"--in", traj, "--out", movie, "--movie", "--pixels", "65", "--fps", "5"});
  // An MP4 file starts with a box whose type is "ftyp"; no frame directory is left behind.
  const std::string bytes = slurp(movie);
  ASSERT_GT(bytes.size(), 12u);
  EXPECT_EQ(bytes.substr(4, 4), "ftyp");
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(movie).parent_path()))
    EXPECT_EQ(entry.path().string().find(movie + ".frames-"), std::string::npos);
  for (const auto& f : {traj, movie})
    std::filesystem::remove(f);
}
