// OctoMap files (.bt, .ot): any byte string is either the centres of occupied leaves or
// a kinsweep::Error, never an out-of-bounds read or an unbounded expansion.
#include <cmath>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/sensor_io/cloud_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* name = size > 0 && (data[0] & 1) ? "input.ot" : "input.bt";
  const std::string path = kinsweep::fuzz::write_input(size > 0 ? data + 1 : data, size > 0 ? size - 1 : 0, name);
  try {
    double leaf = 0.0;
    const kinsweep::PointCloud c = kinsweep::read_octomap(path, &leaf);
    if (!c.points.empty() && !(std::isfinite(leaf) && leaf > 0.0)) std::abort();
  } catch (const kinsweep::Error&) {
  }
  return 0;
}
