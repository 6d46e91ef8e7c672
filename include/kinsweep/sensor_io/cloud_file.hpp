// Reads sensed clouds from files: PCD (ascii, binary, binary_compressed), PLY (ascii,
// binary little and big endian) and OctoMap (.bt, .ot: the centres of the occupied
// leaves, with the leaf size). Formats, frames and reader choices: docs/sensor-input.md.
//
// Every error is an Error that names the file and the field (truncated data, a wrong
// size, an unknown encoding or type, a corrupt LZF block).
#pragma once

#include <string>

#include "kinsweep/sensor_io/point_cloud.hpp"

namespace kinsweep {

/// PCD, any encoding, organised or not; x y z fields of type F (4 or 8 bytes),
/// other fields skipped. NaN entries are kept (PointCloud's contract). Points are
/// returned as stored: VIEWPOINT is checked but not applied (as PCL does).
PointCloud read_pcd(const std::string& path);

/// PLY vertex x, y, z (float or double; integer types are converted too), ascii or
/// binary; other properties and elements skipped. Unorganised.
PointCloud read_ply(const std::string& path);

/// OctoMap occupied leaves: their centres, and in `leaf_size` the edge of the
/// smallest leaf [m], the map's resolution (every occupied point of the map lies within
/// half a leaf diagonal of a centre, so a point radius of leaf_size·√3/2 keeps
/// containment). Coarser (pruned) occupied leaves are expanded into the centres of
/// their finest cells; Error beyond 2^22 points.
PointCloud read_octomap(const std::string& path, double* leaf_size = nullptr);

/// By extension (any case): .pcd, .ply, .bt, .ot. Error naming the file for any other.
/// `leaf_size` is set to 0 for .pcd and .ply (exact points).
PointCloud read_cloud(const std::string& path, double* leaf_size = nullptr);

}  // namespace kinsweep
