// Internal to the depth-image reader: an image file's format and declared size, read from
// its header before any decoder runs. Decoders allocate what a header declares, so a
// 300-byte file claiming gigapixels would take gigabytes before the size check against
// the intrinsics could refuse it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace kinsweep::sensor_io_detail {

struct ImageHeader {
  const char* format = "";  ///< "PNG", "TIFF", "PNM" or "PFM"
  std::uint64_t width = 0, height = 0;
};

/// The header of `bytes`, the content of `path`. Error naming the file for a format a
/// depth image does not come in, for a header that does not parse, and for a TIFF whose
/// pixels have more than one sample or whose tiles or strips are larger than the image
/// (OpenCV allocates one tile or strip per read).
ImageHeader read_image_header(const std::string& path, std::string_view bytes);

}  // namespace kinsweep::sensor_io_detail
