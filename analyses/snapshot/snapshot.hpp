#pragma once
// rb-snapshot: a top view of one frame to scale, in the style of the paper's Fig. 2b-f: each rod
// drawn as the outlines of its 13 spheres (centres at x + s_k a, with a the 3D axis, so a tilted
// rod shows its projected length), coloured by its in-plane heading angle atan2(n_y, n_x) on the
// hue circle (0 red, 2pi/3 green, 4pi/3 blue), beads as grey discs, the periodic box as the
// frame; particles crossing an edge are drawn on both sides. With --movie, frames are rendered
// and assembled by ffmpeg (only when asked, and only when ffmpeg is on the PATH). The PNG carries
// the parameters, the input file and the build info in a tEXt chunk "rodbead".
#include <array>
#include <string>
#include <vector>

#include "trajectory.hpp"

namespace rodbead::analyses::snapshot {

extern const char* const kHelp;
std::string build_info();

using Rgb = std::array<double, 3>;

// Fully saturated hue for a heading angle (radians, any range).
Rgb heading_colour(double angle);

struct FrameView {
  double box_length = 0;
  reader::RodGeometry rod;
  std::vector<reader::Vec3> rod_position, rod_axis;
  std::vector<reader::Vec3> bead_position;
  std::vector<double> bead_radius;
};

FrameView read_view(const reader::Trajectory& t, std::size_t frame);

// Renders to a PNG file of pixels x pixels with a tEXt chunk "rodbead" holding `provenance`.
void render_png(const FrameView& view, int pixels, const std::string& path,
                const std::string& provenance);

// The command: rb-snapshot --in TRAJ.h5 --out IMAGE.png | MOVIE.mp4 --movie [options].
void run_command(int argc, const char* const* argv);

} // namespace rodbead::analyses::snapshot
