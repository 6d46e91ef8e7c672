// OctoMap reader: .bt (OcTree::readBinary) and .ot (AbstractOcTree::read, which must
// hold an OcTree). Returns the centres of the occupied leaves at the finest resolution:
// a pruned leaf at depth d < 16 covers 2^(16-d) finest cells per axis and is expanded
// into all their centres, so one radius, resolution·√3/2, covers every occupied leaf
// (docs/sensor-input.md#octomap).
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <memory>

#include "kinsweep/sensor_io/cloud_file.hpp"
#include "read_bytes.hpp"

namespace kinsweep {

namespace {

using sensor_io_detail::fail;

// Expanded points of one file; a map with large occupied pruned regions is refused
// rather than filling memory and time (2^22 points are 100 MB; a room's surfaces at
// 2 cm are well below that).
constexpr std::uint64_t kMaxPoints = 1ull << 22;

}  // namespace

PointCloud read_octomap(const std::string& path, double* leaf_size) {
  if (!std::ifstream(path, std::ios::binary)) fail(path, "file", "cannot open for reading");
  const std::string ext = path.size() >= 3 ? path.substr(path.size() - 3) : "";
  std::unique_ptr<octomap::OcTree> tree;
  if (ext == ".bt" || ext == ".BT") {
    tree = std::make_unique<octomap::OcTree>(0.1);  // readBinary sets the file's resolution
    if (!tree->readBinary(path)) fail(path, "binary octree", "OctoMap could not read the .bt data");
  } else if (ext == ".ot" || ext == ".OT") {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
    if (!any) fail(path, "octree", "OctoMap could not read the .ot data");
    auto* oc = dynamic_cast<octomap::OcTree*>(any.get());
    if (!oc) fail(path, "tree type", sensor_io_detail::quoted(any->getTreeType()) + " is not an OcTree");
    any.release();
    tree.reset(oc);
  } else {
    fail(path, "extension", "an OctoMap file is .bt or .ot");
  }

  const double res = tree->getResolution();
  const unsigned max_depth = tree->getTreeDepth();
  if (!(res > 0) || !std::isfinite(res)) fail(path, "resolution", "not a positive number");
  // Count first: the limit is checked before anything is expanded, then one allocation.
  std::uint64_t total = 0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const unsigned shift = max_depth - it.getDepth();
    if (shift > 7) total = kMaxPoints + 1;  // 8^8 cells alone exceed the limit
    else total += std::uint64_t(1) << (3 * shift);
    if (total > kMaxPoints)
      fail(path, "occupied leaves", "more than " + std::to_string(kMaxPoints) + " cells at the finest resolution");
  }
  PointCloud cloud;
  cloud.points.reserve(total);
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const std::uint64_t n = std::uint64_t(1) << (max_depth - it.getDepth());  // finest cells per axis
    const octomap::point3d c = it.getCoordinate();
    if (n == 1) {
      cloud.points.emplace_back(c.x(), c.y(), c.z());
      continue;
    }
    // Centres of the finest cells: lower corner of the leaf, then half a cell in.
    const double half = 0.5 * it.getSize();
    for (std::uint64_t i = 0; i < n; ++i)
      for (std::uint64_t j = 0; j < n; ++j)
        for (std::uint64_t k = 0; k < n; ++k)
          cloud.points.emplace_back(c.x() - half + res * (double(i) + 0.5), c.y() - half + res * (double(j) + 0.5),
                                    c.z() - half + res * (double(k) + 0.5));
  }
  cloud.width = cloud.points.size();
  cloud.height = 1;
  if (leaf_size) *leaf_size = res;
  return cloud;
}

}  // namespace kinsweep
