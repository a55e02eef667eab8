// rb-fields and its library (analyses/fields) against analytic answers: aligned rods give p = n
// exactly, beads moving together give v = V, a lattice of particles gives the analytic density
// (all to 1e-12: these are exact sums), a cell occupied in one frame of two gets p from that frame
// only and half the time-averaged density; and the executable writes nothing and exits non-zero
// on a file that is not a trajectory, a missing dataset, or an unknown option.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fields.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
using analyses::CellGrid;
using analyses::Vec2;
using analyses::Vec3;

namespace {

using synthetic::read_dataset;
using synthetic::run_tool;

// 10 x 10 rods on a lattice (one per 4.5 mm cell of a 45 mm box), all heading at `angle`, and
// 400 beads (four per cell) moving with (3, -1) mm/s; two frames.
std::string aligned_file(double angle) {
  const std::string path = synthetic::temp_path("fields.h5");
  synthetic::SyntheticHeader h;
  h.box_length = 45.0;
  h.rods = 100;
  h.beads = 400;
  synthetic::SyntheticWriter w(path, h);
  for (int frame = 0; frame < 2; ++frame) {
    reader::SpeciesFrame rods, beads;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) {
        rods.position.push_back({4.5 * i + 2.25 + 45.0 * frame, 4.5 * j + 2.25, 0.5});
        rods.orientation.push_back({std::cos(angle), std::sin(angle), 0.0});
      }
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j) {
        beads.position.push_back({2.25 * i + 1.0, 2.25 * j + 1.0, 0.4});
        beads.velocity.push_back({3.0, -1.0, 0.0});
      }
    w.add_frame(frame, 0.1 * frame, rods, beads);
  }
  w.close();
  return path;
}

} // namespace

TEST(FrameFields, AlignedRodsAndCoMovingBeadsGiveTheirHeadingAndVelocity) {
  const CellGrid grid(10.0, 2.5);
  std::vector<Vec3> r, b;
  std::vector<Vec2> n, v;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      r.push_back({1.25 * i + 0.6, 1.25 * j + 0.6, 0});
      n.push_back({0.6, -0.8});
      b.push_back({1.25 * i + 0.3, 1.25 * j + 0.3, 0});
      v.push_back({-2.0, 5.0});
    }
  const auto f = analyses::fields::frame_fields(grid, r, n, b, v);
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    EXPECT_NEAR(f.rods.density[c], 4.0 / 6.25, 1e-12);
    EXPECT_NEAR(f.beads.density[c], 4.0 / 6.25, 1e-12);
    EXPECT_NEAR(f.rods.mean[c][0], 0.6, 1e-12);
    EXPECT_NEAR(f.rods.mean[c][1], -0.8, 1e-12);
    EXPECT_NEAR(f.beads.mean[c][0], -2.0, 1e-12);
    EXPECT_NEAR(f.beads.mean[c][1], 5.0, 1e-12);
  }
}

TEST(TimeAverage, PolarisationIsAveragedOverOccupiedFramesOnly) {
  const CellGrid grid(2.0, 1.0); // 4 cells
  analyses::fields::TimeAverage avg(grid.cells());
  const std::vector<Vec3> none;
  const std::vector<Vec2> no_vectors;
  std::vector<Vec3> r = {{0.5, 0.5, 0}};
  std::vector<Vec2> n = {{1.0, 0.0}};
  avg.add(analyses::fields::frame_fields(grid, r, n, none, no_vectors));
  r = {{1.5, 0.5, 0}};
  n = {{0.0, 1.0}};
  avg.add(analyses::fields::frame_fields(grid, r, n, none, no_vectors));
  EXPECT_DOUBLE_EQ(avg.sigma()[0], 0.5);
  EXPECT_DOUBLE_EQ(avg.p()[0][0], 1.0); // not 0.5: the empty frame is left out
  EXPECT_DOUBLE_EQ(avg.p()[1][1], 1.0);
  EXPECT_TRUE(std::isnan(avg.p()[2][0]));
  EXPECT_TRUE(std::isnan(avg.v()[0][0])); // no beads at all
}

TEST(RbFields, WritesTheAnalyticFieldsOfAnAlignedLattice) {
  const double angle = 2.0;
  const std::string in = aligned_file(angle), out = synthetic::temp_path("fields-out.h5");
  ASSERT_EQ(run_tool("rb-fields", "--in " + in + " --out " + out), 0);
  const auto sigma = read_dataset(out, "/sigma"), p = read_dataset(out, "/p");
  const auto rho = read_dataset(out, "/mean/rho"), v = read_dataset(out, "/mean/v");
  ASSERT_EQ(sigma.size(), 200u); // 2 frames x 10 x 10 (default cell: the 4.5 mm rod length)
  for (double s : sigma)
    EXPECT_NEAR(s, 1.0 / (4.5 * 4.5), 1e-12); // frame 1 shifted by L
  for (std::size_t c = 0; c < p.size(); c += 2) {
    EXPECT_NEAR(p[c], std::cos(angle), 1e-12);
    EXPECT_NEAR(p[c + 1], std::sin(angle), 1e-12);
  }
  for (double d : rho)
    EXPECT_NEAR(d, 4.0 / (4.5 * 4.5), 1e-12);
  for (std::size_t c = 0; c < v.size(); c += 2) {
    EXPECT_NEAR(v[c], 3.0, 1e-12);
    EXPECT_NEAR(v[c + 1], -1.0, 1e-12);
  }
  std::filesystem::remove(in);
  std::filesystem::remove(out);
}

TEST(RbFields, BadInputsWriteNothing) {
  const std::string out = synthetic::temp_path("fields-bad.h5");
  const std::string text = synthetic::temp_path("not-h5md.h5");
  std::ofstream(text) << "not an HDF5 file\n";
  EXPECT_EQ(run_tool("rb-fields", "--in " + text + " --out " + out), 1);
  EXPECT_FALSE(std::filesystem::exists(out));

  const std::string broken = aligned_file(0.0);
  synthetic::remove_object(broken, "/particles/rods/orientation");
  EXPECT_EQ(run_tool("rb-fields", "--in " + broken + " --out " + out), 1);
  EXPECT_FALSE(std::filesystem::exists(out));

  const std::string good = aligned_file(0.0);
  EXPECT_EQ(run_tool("rb-fields", "--in " + good + " --out " + out + " --cel 3"), 1);
  EXPECT_EQ(run_tool("rb-fields", "--in " + good + " --out " + out + " --first 2"), 1);
  EXPECT_EQ(run_tool("rb-fields", "--in " + good + " --in " + good + " --out " + out), 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run_tool("rb-fields", "--help"), 0);
  for (const auto& f : {text, broken, good})
    std::filesystem::remove(f);
}
