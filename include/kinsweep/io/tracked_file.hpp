// TRACKED.json: the objects a people tracker reports, in the root frame. Format:
//   {"age": 0.05,                                  // s since capture (default 0)
//    "objects": [{"name": "person",
//                 "points": [[x, y, z], ...], "radius": 0.2,    // the SSCH at capture
//                 "velocity": [vx, vy, vz],                     // estimate (default 0)
//                 "velocity_error": 1.6}]}                      // bound on its error [m/s]
#pragma once

#include <string>
#include <vector>

#include "kinsweep/sensing/tracked_object.hpp"

namespace kinsweep {

struct TrackedFile {
  std::vector<TrackedObject> objects;
  double age = 0.0;
};

/// Reads TRACKED.json. Throws Error naming the file and the field for a missing or
/// malformed field, a NaN or infinite number, a negative age or error, or no points.
TrackedFile load_tracked_file(const std::string& path);

}  // namespace kinsweep
