// Depth images: any byte string read as a 16-bit PNG or TIFF depth image is either an
// organised cloud of the camera's size or a kinsweep::Error, never an out-of-bounds
// read; a cloud's finite points lie in front of the camera (z > 0).
#include <cstdlib>

#include "fuzz_input.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/sensor_io/depth_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the container, so one corpus reaches both decoders.
  const char* name = size > 0 && (data[0] & 1) ? "input.tiff" : "input.png";
  const std::string path = kinsweep::fuzz::write_input(size > 0 ? data + 1 : data, size > 0 ? size - 1 : 0, name);
  kinsweep::DepthIntrinsics k;
  k.width = 8;
  k.height = 6;
  k.fx = k.fy = 5.0;
  k.cx = 4.0;
  k.cy = 3.0;
  try {
    const kinsweep::PointCloud c = kinsweep::read_depth_image(path, k);
    if (c.width != 8 || c.height != 6 || c.points.size() != 48) std::abort();
    for (const kinsweep::Vec3& p : c.points)
      if (p.allFinite() && !(p.z() > 0.0)) std::abort();
  } catch (const kinsweep::Error&) {
  }
  return 0;
}
