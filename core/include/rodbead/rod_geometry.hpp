#pragma once
// A rod is a rigid body made of spheres whose centres lie on one axis. Because every cross-section
// of a union of spheres on one axis is a disk (the largest of the spheres' disks at that
// abscissa), the union's volume, centre of mass, inertia and projected area reduce to
// one-dimensional integrals of r(x) = max_k sqrt(R_k^2 - (x - c_k)^2):
//   V = int pi r^2 dx,  x_c = int x pi r^2 dx / V,
//   I_axis = rho int (pi/2) r^4 dx,
//   I_perp = rho int [ (pi/4) r^4 + pi r^2 (x - x_c)^2 ] dx   (about the centre of mass),
//   A_proj = int 2 r dx   (the top-view shadow of a horizontal rod).
// They are evaluated by composite Simpson quadrature between the kinks of r(x).
#include <vector>

namespace rodbead {

struct RodSpheres {
  double length = 0;          // mm, tail end to head end
  std::vector<double> radius; // mm, listed from the tail to the head
};

struct RodGeometry {
  double length = 0;
  std::vector<double> offset; // mm, sphere centre along the axis from the centre of mass (tail < 0)
  std::vector<double> radius; // mm
  double volume = 0, mass = 0;                               // mm^3, mg
  double inertia_axis = 0, inertia_perp = 0;                 // mg mm^2, about the centre of mass
  double inverse_inertia_axis = 0, inverse_inertia_perp = 0; // their reciprocals
  double projected_area = 0;                                 // mm^2
  double tail_to_com = 0; // mm, from the tail end to the centre of mass
};

// Spheres spaced uniformly so that the first and last are tangent to the rod's ends.
RodGeometry make_rod_geometry(const RodSpheres& spheres, double density);

} // namespace rodbead
