// PCD files: any byte string is either a PointCloud or a kinsweep::Error, never an
// out-of-bounds read (ASan) or an allocation the data cannot back. A returned cloud
// keeps its contract: width·height points.
#include <cstdlib>

#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/sensor_io/cloud_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = kinsweep::fuzz::write_input(data, size, "input.pcd");
  try {
    const kinsweep::PointCloud c = kinsweep::read_pcd(path);
    if (c.width * c.height != c.points.size()) std::abort();
  } catch (const kinsweep::Error&) {
  }
  return 0;
}
