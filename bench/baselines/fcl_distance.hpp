// Baseline for `kinsweep bench`: the SSCH distance as FCL computes it. Benchmark
// dependency only; the kinsweep library never links FCL.
#pragma once

#include <memory>

#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep::bench {

/// True when the baselines were built with FCL (and qhull for the hull faces).
bool fcl_available();

/// Distance between two SSCHs given in one frame, by FCL: each SSCH's points become
/// an fcl::Convex<double> of their convex hull (vertices and faces from qhull, see
/// hull_faces in the source; FCL 0.7 builds no hull itself), fcl::distance runs with
/// DistanceRequest::gjk_solver_type = GST_LIBCCD (other settings default) at identity
/// transforms, and the radii are subtracted afterwards: max(0, d − r_a − r_b).
/// The shapes are built once (set-up); query() runs one distance query.
class FclSschDistance {
 public:
  /// Throws std::runtime_error when FCL is unavailable or a hull cannot be built.
  FclSschDistance(SschView a, SschView b);
  ~FclSschDistance();
  FclSschDistance(FclSschDistance&&) noexcept;
  FclSschDistance& operator=(FclSschDistance&&) noexcept;

  /// max(0, FCL's core distance − r_a − r_b) [m].
  double query();

  /// Hull vertex and face counts of the two shapes (for reports).
  int vertices_a() const;
  int vertices_b() const;
  int faces_a() const;
  int faces_b() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinsweep::bench
