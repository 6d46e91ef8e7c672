// Joint-state logs: a recording of measured states over time, replayed one monitor cycle per
// video frame. Formats (docs/overlay.md):
//   CSV: a header `time,<joint>,<joint>.velocity,...` and one row per sample; planar joints as
//        `<joint>.x,<joint>.y,<joint>.yaw` (+ `<joint>.v,<joint>.omega`), floating joints as
//        `<joint>.x,.y,.z,.roll,.pitch,.yaw`. Blank lines and lines starting with '#' are skipped.
//   JSON lines: one object a line, {"time": t, "positions": {...}, "velocities": {...}}; a
//        1-DOF joint maps to a number, a planar joint to [x, y, yaw] (velocity [v, omega]), a
//        floating joint to [x, y, z, roll, pitch, yaw].
// Units: seconds, metres, radians. Joints absent from the log stay at 0, with no motion.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep::viz {

/// Samples in strictly increasing time. Each state is what a STATE.json with the sample's
/// positions and velocities would give (PositionVelocity for 1-DOF joints, Pose otherwise).
struct StateLog {
  std::vector<double> times;   ///< [s]
  std::vector<State> states;   ///< one per time

  /// Index of the latest sample at or before time t; -1 when t precedes the first sample.
  int latest_at(double t) const;
};

/// Parse a log; `source` (e.g. the file name) starts every error message, followed by the line.
/// Throws Error on unknown joints or columns, non-numbers, NaN or infinite values, rows of the
/// wrong width, times that do not increase strictly, and logs without samples.
StateLog parse_state_log_csv(std::istream& in, const Model& model, const std::string& source);
StateLog parse_state_log_jsonl(std::istream& in, const Model& model, const std::string& source);

/// Reads a log file: JSON lines for .jsonl, .ndjson and .json, CSV for .csv, otherwise by its
/// first character ('{': JSON lines). Errors name the file and line.
StateLog load_state_log(const std::string& path, const Model& model);

}  // namespace kinsweep::viz
