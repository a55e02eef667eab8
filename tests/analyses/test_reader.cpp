// The trajectory reader (analyses/reader) against files of known content written by the synthetic
// writer: every field round-trips, positions unwrap with the image counts, area fractions follow
// their definitions, and broken inputs are rejected with the file and the dataset named. Also the
// shared geometric conventions (minimum image) and the strict command line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "command_line.hpp"
#include "geometry.hpp"
#include "hdf5_handle.hpp"
#include "synthetic_h5md.hpp"
#include "trajectory.hpp"

using namespace rodbead;
using reader::Trajectory;

namespace {

constexpr double kL = 50.0;

// 3 frames, 4 rods, 6 beads; rod positions deliberately outside [0, L) to exercise the images.
std::string write_small(synthetic::SyntheticHeader header = {}) {
  header.box_length = kL;
  header.rods = 4;
  header.beads = 6;
  header.scene = {{"noise", {{"eps", 0.015}}}};
  header.seed = 42;
  const std::string path = synthetic::temp_path("small.h5");
  synthetic::SyntheticWriter writer(path, header);
  for (int f = 0; f < 3; ++f) {
    reader::SpeciesFrame rods, beads;
    for (int i = 0; i < 4; ++i) {
      rods.position.push_back({-1.0 + i * 20.0 + f, 10.0 + i, 0.5});
      rods.orientation.push_back({std::cos(i + f), std::sin(i + f), 0.0});
      rods.velocity.push_back({1.0 * i, 2.0 * f, 0.0});
    }
    for (int i = 0; i < 6; ++i)
      beads.position.push_back({5.0 * i, 7.0, 0.4});
    writer.add_frame(100 * f, 0.5 * f, rods, beads);
  }
  return path;
}

template <typename F> std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(Trajectory, ReadsTheMetadata) {
  const std::string path = write_small();
  const Trajectory t(path);
  EXPECT_EQ(t.frames(), 3u);
  EXPECT_EQ(t.rods(), 4u);
  EXPECT_EQ(t.beads(), 6u);
  EXPECT_DOUBLE_EQ(t.box_length(), kL);
  EXPECT_DOUBLE_EQ(t.gap(), 1.2);
  EXPECT_EQ(t.times(), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(t.seed(), 42u);
  EXPECT_DOUBLE_EQ(t.scene()["noise"]["eps"].get<double>(), 0.015);
  EXPECT_EQ(t.rod_ids(), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(t.bead_ids().front(), 4);
  std::filesystem::remove(path);
}

TEST(Trajectory, RoundTripsFramesAndUnwrapsWithImages) {
  const std::string path = write_small();
  const Trajectory t(path);
  const auto rods = t.read_rods(2);
  EXPECT_EQ(rods.step, 200);
  EXPECT_DOUBLE_EQ(rods.time, 1.0);
  // Rod 0 was written at x = -1 + 2 = 1; rod 3 at x = 59 + 2 = 61 -> wrapped 11, image +1.
  EXPECT_DOUBLE_EQ(rods.position[3][0], 11.0);
  EXPECT_EQ(rods.image[3][0], 1);
  EXPECT_DOUBLE_EQ(rods.unwrapped(kL)[3][0], 61.0);
  const auto first = t.read_rods(0, reader::kPosition | reader::kImage);
  EXPECT_DOUBLE_EQ(first.position[0][0], kL - 1.0); // x = -1 wraps to L - 1
  EXPECT_EQ(first.image[0][0], -1);
  EXPECT_TRUE(first.orientation.empty());
  EXPECT_DOUBLE_EQ(rods.orientation[1][0], std::cos(3.0));
  EXPECT_DOUBLE_EQ(rods.velocity[2][1], 4.0);
  const auto beads = t.read_beads(1, reader::kPosition | reader::kOrientation);
  EXPECT_DOUBLE_EQ(beads.position[5][0], 25.0);
  EXPECT_TRUE(beads.orientation.empty()); // beads have no orientation
  std::filesystem::remove(path);
}

TEST(Trajectory, AreaFractionsFollowTheirDefinitions) {
  const std::string path = write_small();
  const Trajectory t(path);
  const auto g = t.rod_geometry();
  ASSERT_EQ(g.sphere_offset.size(), 13u);
  EXPECT_NEAR(g.length, 4.5, 1e-12);
  // Union of the 13 discs: a bit under 4.5 x 1.1 minus the taper; the notes give 4.12 mm^2.
  EXPECT_NEAR(g.projected_area, 4.12, 0.03);
  EXPECT_DOUBLE_EQ(t.rod_area_fraction(), 4 * g.projected_area / (kL * kL));
  EXPECT_NEAR(t.bead_area_fraction(), 6 * std::numbers::pi * 0.16 / (kL * kL), 1e-15);
  EXPECT_EQ(t.bead_radii().size(), 6u);
  std::filesystem::remove(path);
}

TEST(Trajectory, ReadsObservables) {
  const std::string path = write_small();
  const Trajectory t(path);
  const auto order = t.observable("polar_order");
  ASSERT_EQ(order.size(), 3u);
  const auto rods = t.read_rods(1, reader::kOrientation);
  double sx = 0, sy = 0;
  for (const auto& n : rods.orientation) {
    sx += n[0] / 4;
    sy += n[1] / 4;
  }
  EXPECT_NEAR(order[1], std::hypot(sx, sy), 1e-14);
  EXPECT_EQ(t.observable("time"), t.times());
  std::filesystem::remove(path);
}

TEST(Trajectory, RejectsAFileThatIsNotHdf5) {
  const std::string path = synthetic::temp_path("text.h5");
  std::ofstream(path) << "not hdf5\n";
  const std::string message = error_of([&] { Trajectory t(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not an HDF5 file"), std::string::npos) << message;
  std::filesystem::remove(path);
  EXPECT_NE(error_of([&] { Trajectory t(path); }).find("missing"), std::string::npos);
}

TEST(Trajectory, RejectsAnHdf5FileThatIsNotH5md) {
  const std::string path = write_small();
  synthetic::remove_object(path, "/h5md");
  const std::string message = error_of([&] { Trajectory t(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not an H5MD file"), std::string::npos) << message;
  std::filesystem::remove(path);
}

TEST(Trajectory, RejectsAnotherCreator) {
  synthetic::SyntheticHeader header;
  header.creator = "lammps";
  const std::string path = write_small(header);
  EXPECT_NE(error_of([&] { Trajectory t(path); }).find("not a rodbead trajectory"),
            std::string::npos);
  std::filesystem::remove(path);
}

TEST(Trajectory, NamesTheMissingDataset) {
  const std::string path = write_small();
  synthetic::remove_object(path, "/particles/rods/orientation/value");
  const Trajectory t(path);
  EXPECT_NO_THROW(t.read_rods(0, reader::kPosition));
  const std::string message = error_of([&] { t.read_rods(0, reader::kOrientation); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("missing dataset /particles/rods/orientation/value"), std::string::npos)
      << message;
  EXPECT_NE(error_of([&] { t.read_rods(3, reader::kPosition); }).find("out of range"),
            std::string::npos);
  std::filesystem::remove(path);
}

TEST(Trajectory, NamesAMissingSceneAttribute) {
  const std::string path = write_small();
  synthetic::remove_object(path, "/parameters");
  EXPECT_NE(error_of([&] { Trajectory t(path); }).find("/parameters"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Geometry, APairAcrossTheBoundaryIsAtItsMinimumImageDistance) {
  EXPECT_DOUBLE_EQ(reader::minimum_image(0.5 - (kL - 0.5), kL), 1.0);
  EXPECT_DOUBLE_EQ(reader::minimum_image((kL - 0.5) - 0.5, kL), -1.0);
  EXPECT_DOUBLE_EQ(reader::minimum_image(10.0, kL), 10.0);
  EXPECT_DOUBLE_EQ(reader::minimum_image(3 * kL + 2.0, kL), 2.0);
  EXPECT_DOUBLE_EQ(reader::wrap(-0.5, kL), kL - 0.5);
}

TEST(Geometry, InPlaneDirectionDropsTheTilt) {
  const double tilt = 3.0 * std::numbers::pi / 180;
  const auto n =
      reader::in_plane_direction({std::cos(tilt) * 0.6, std::cos(tilt) * 0.8, std::sin(tilt)});
  EXPECT_NEAR(n[0], 0.6, 1e-15);
  EXPECT_NEAR(n[1], 0.8, 1e-15);
  EXPECT_THROW(reader::in_plane_direction({0, 0, 1}), reader::Error);
}

TEST(CommandLine, IsStrict) {
  const std::vector<reader::OptionSpec> specs{{"--in", true}, {"--out"}, {"--lag"}};
  const char* ok[] = {"rb", "--in", "a", "--in", "b", "--out", "c", "--lag", "2.5"};
  const reader::CommandLine cl(9, ok, specs);
  EXPECT_EQ(cl.all("--in"), (std::vector<std::string>{"a", "b"}));
  EXPECT_DOUBLE_EQ(cl.number("--lag", 0), 2.5);
  EXPECT_THROW(cl.integer("--lag", 0), std::invalid_argument);
  EXPECT_THROW(cl.text("--missing"), std::invalid_argument);
  const char* unknown[] = {"rb", "--bogus", "1"};
  EXPECT_THROW(reader::CommandLine(3, unknown, specs), std::invalid_argument);
  const char* twice[] = {"rb", "--out", "a", "--out", "b"};
  EXPECT_THROW(reader::CommandLine(5, twice, specs), std::invalid_argument);
  const char* dangling[] = {"rb", "--out"};
  EXPECT_THROW(reader::CommandLine(2, dangling, specs), std::invalid_argument);
}

TEST(Hdf5, ReadsAFullLengthNullPaddedStringWhole) {
  // The engine writes "rodbead" as a 7-byte NULLPAD string: no room for a terminator.
  const std::string path = synthetic::temp_path("strpad.h5");
  h5::Handle file =
      h5::file_handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  h5::Handle type = h5::type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), 7);
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  h5::Handle space = h5::space_handle(H5Screate(H5S_SCALAR));
  h5::Handle attribute = h5::attribute_handle(
      H5Acreate2(file.get(), "name", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  H5Awrite(attribute.get(), type.get(), "rodbead");
  EXPECT_EQ(h5::read_string_attribute(attribute.get()), "rodbead");
  attribute.reset();
  file.reset();
  std::filesystem::remove(path);
}

TEST(Hdf5Handle, ReadsUtf8StringAttributesOfEitherLength) {
  // The analyses write UTF-8 attributes; an ASCII memory type has no conversion path to them in
  // HDF5 1.10, so the reader must take the file type's character set. Written, closed, reopened.
  const std::string path = synthetic::temp_path("utf8_attributes.h5");
  {
    h5::Handle file =
        h5::file_handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    h5::Handle space = h5::space_handle(H5Screate(H5S_SCALAR));
    h5::Handle variable = h5::type_handle(H5Tcopy(H5T_C_S1));
    H5Tset_size(variable.get(), H5T_VARIABLE);
    H5Tset_cset(variable.get(), H5T_CSET_UTF8);
    const char* text = "Φ_r = 0.11";
    h5::Handle a = h5::attribute_handle(
        H5Acreate2(file.get(), "variable", variable.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
    H5Awrite(a.get(), variable.get(), &text);
    h5::Handle fixed = h5::type_handle(H5Tcopy(H5T_C_S1));
    H5Tset_size(fixed.get(), std::string(text).size());
    H5Tset_cset(fixed.get(), H5T_CSET_UTF8);
    h5::Handle b = h5::attribute_handle(
        H5Acreate2(file.get(), "fixed", fixed.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
    H5Awrite(b.get(), fixed.get(), text);
  }
  h5::Handle file = h5::file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  for (const char* name : {"variable", "fixed"}) {
    h5::Handle a = h5::attribute_handle(H5Aopen(file.get(), name, H5P_DEFAULT));
    EXPECT_EQ(h5::read_string_attribute(a.get()), "Φ_r = 0.11") << name;
  }
  std::filesystem::remove(path);
}
