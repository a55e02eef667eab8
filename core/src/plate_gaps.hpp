#pragma once
// A sphere's surface gaps to the plates, the one formula every plate test uses (the narrow
// phase's, contacts.cpp; the rods' redone steps, rod_plate_motion.hpp), so that the same sphere
// has the same gap wherever it is tested.
#include <limits>

#include "rodbead/model.hpp"

namespace rodbead {

struct PlateGaps {
  double below, above;
};

// Surface gaps (mm) of a sphere with centre height z and radius r to the base at base_z and to
// the lid at lid_z (infinite without a lid), negative when overlapping.
inline PlateGaps plate_gaps(const Model& m, double base_z, double lid_z, double z, double r) {
  return {z - r - base_z, m.lid ? lid_z - z - r : std::numeric_limits<double>::infinity()};
}

} // namespace rodbead
