// Coarse-grained fields on periodic cells (analyses/common/grid.hpp) against hand-computed
// answers: uniform lattices give the analytic density, aligned rods give p = n exactly, empty
// cells give NaN, and a particle at x = L - epsilon or x = -epsilon lands in its periodic cell.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "grid.hpp"

using namespace rodbead::analyses;

TEST(CellGrid, AdjustsTheSideSoThatCellsTileTheBox) {
  const CellGrid grid(252.0, 4.5); // L = 56 rod lengths
  EXPECT_EQ(grid.per_side(), 56);
  EXPECT_DOUBLE_EQ(grid.side(), 4.5);
  const CellGrid odd(10.0, 3.0); // round(10/3) = 3 cells of 10/3
  EXPECT_EQ(odd.per_side(), 3);
  EXPECT_DOUBLE_EQ(odd.side(), 10.0 / 3.0);
  EXPECT_EQ(CellGrid(10.0, 50.0).per_side(), 1);
}

TEST(CellGrid, RejectsNonPositiveSizes) {
  EXPECT_THROW(CellGrid(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CellGrid(10.0, 0.0), std::invalid_argument);
  EXPECT_THROW(CellGrid(10.0, -1.0), std::invalid_argument);
}

TEST(CellGrid, WrapsPeriodicImagesIntoTheBox) {
  const CellGrid grid(10.0, 1.0);
  EXPECT_EQ(grid.cell_of(9.999999, 0.5), 9u);
  EXPECT_EQ(grid.cell_of(-1e-9, 0.5), 9u);              // just left of 0 is the last column
  EXPECT_EQ(grid.cell_of(10.0, 10.0), 0u);              // x = L is x = 0
  EXPECT_EQ(grid.cell_of(0.5 + 30.0, 2.5 - 20.0), 20u); // three boxes right, two down
  EXPECT_DOUBLE_EQ(grid.centre(21)[0], 1.5);
  EXPECT_DOUBLE_EQ(grid.centre(21)[1], 2.5);
}

TEST(CoarseGrain, UniformLatticeGivesTheAnalyticDensity) {
  // Four particles per cell on a 2 x 2 sub-lattice: sigma = 4 / l^2 in every cell.
  const double L = 12.0, l = 3.0;
  std::vector<Vec3> r;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      r.push_back({0.75 + 1.5 * i, 0.75 + 1.5 * j, 0.3});
  const CoarseField f = coarse_grain(CellGrid(L, l), r);
  ASSERT_EQ(f.density.size(), 16u);
  for (double d : f.density)
    EXPECT_DOUBLE_EQ(d, 4.0 / (l * l));
  double total = 0;
  for (auto c : f.count)
    total += c;
  EXPECT_EQ(total, 64.0);
}

TEST(CoarseGrain, AlignedRodsGivePolarisationEqualToTheirHeading) {
  // Tilted axes (z component) still have the unit in-plane heading; p = n in every occupied cell.
  const double angle = 0.7;
  std::vector<Vec3> r, axis;
  for (int i = 0; i < 40; ++i) {
    r.push_back({0.25 * i, 0.5 + 0.1 * i, 0.5});
    axis.push_back({0.9 * std::cos(angle), 0.9 * std::sin(angle), 0.1});
  }
  const CoarseField f = coarse_grain(CellGrid(10.0, 2.0), r, in_plane_headings(axis));
  int occupied = 0;
  for (std::size_t c = 0; c < f.count.size(); ++c) {
    if (f.count[c] == 0) {
      EXPECT_TRUE(std::isnan(f.mean[c][0]));
      continue;
    }
    ++occupied;
    EXPECT_NEAR(f.mean[c][0], std::cos(angle), 1e-14);
    EXPECT_NEAR(f.mean[c][1], std::sin(angle), 1e-14);
  }
  EXPECT_GT(occupied, 3);
}

TEST(CoarseGrain, OpposedPairAcrossTheBoundaryCancelsInOneCell) {
  // One particle at x = 0.1, its partner at x = -0.1 (image at 9.9): different cells; a pair at
  // 9.95 and -0.05 + 10 = 9.95 share the last cell, and opposite velocities average to zero there.
  std::vector<Vec3> r = {{9.95, 5.0, 0}, {-0.05, 5.2, 0}};
  std::vector<Vec2> v = {{2.0, 1.0}, {-2.0, -1.0}};
  const CellGrid grid(10.0, 1.0);
  const CoarseField f = coarse_grain(grid, r, v);
  const std::size_t c = grid.cell_of(9.95, 5.0);
  EXPECT_EQ(f.count[c], 2u);
  EXPECT_DOUBLE_EQ(f.mean[c][0], 0.0);
  EXPECT_DOUBLE_EQ(f.mean[c][1], 0.0);
}

TEST(CoarseGrain, MismatchedVectorsAreAnError) {
  std::vector<Vec3> r = {{1, 1, 0}};
  std::vector<Vec2> v;
  EXPECT_THROW(coarse_grain(CellGrid(10.0, 1.0), r, v), std::invalid_argument);
}
