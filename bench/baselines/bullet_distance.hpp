// Baseline for `kinsweep bench`: the SSCH distance as Bullet computes it. Benchmark
// dependency only; the kinsweep library never links Bullet.
#pragma once

#include <memory>

#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep::bench {

/// True when the baselines were built with Bullet (double precision, bullet-float64).
bool bullet_available();

/// Distance between two SSCHs given in one frame, by Bullet: each SSCH is a
/// btConvexHullShape of its points with setMargin(radius) (an exact SSCH: Bullet adds
/// the margin along the support direction), and btGjkPairDetector with a
/// btVoronoiSimplexSolver and a btGjkEpaPenetrationDepthSolver runs at identity
/// transforms. The shapes are built once (set-up); query() runs one distance query.
class BulletSschDistance {
 public:
  /// Throws std::runtime_error when Bullet is unavailable.
  BulletSschDistance(SschView a, SschView b);
  ~BulletSschDistance();
  BulletSschDistance(BulletSschDistance&&) noexcept;
  BulletSschDistance& operator=(BulletSschDistance&&) noexcept;

  /// max(0, Bullet's signed distance) [m].
  double query();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinsweep::bench
