// read_cloud: the reader chosen by the file's extension (case-insensitive).
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "kinsweep/sensor_io/cloud_file.hpp"
#include "read_bytes.hpp"

namespace kinsweep {

PointCloud read_cloud(const std::string& path, double* leaf_size) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  // Files without a leaf size report 0: the points are exact.
  if ((ext == ".pcd" || ext == ".ply") && leaf_size) *leaf_size = 0.0;
  if (ext == ".pcd") return read_pcd(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".bt" || ext == ".ot") return read_octomap(path, leaf_size);
  sensor_io_detail::fail(path, "extension",
                         sensor_io_detail::quoted(ext) + " is not a point-cloud file (.pcd, .ply, .bt, .ot)");
}

}  // namespace kinsweep
