// Small hand-built models shared by the test suites.
#pragma once

#include <string>

#include "kinsweep/tree/model.hpp"

namespace kinsweep::testing {

/// Axis-aligned cube of half-size h centred at the origin, r = 0.
Ssch cube(double h);

/// world -j1-> link1 -j2-> link2 -j3-> link3 (revolute about z, Circ2, 1 m apart),
/// plus a fixed "table" 2 m along x. Input j2 also drives j3 as a mimic (×-2, +0.5).
/// One cube body per link.
ModelBuilder small_arm(PairFilter filter = {});

/// A mobile base on planar input "base": joints base/location (Trans3D1), base/orientation
/// (Rot3D1) and base/vehicle (`vehicle_op`, braking by `braking`) from `parent` to frame
/// "base".
void add_planar_base(ModelBuilder& b, const std::string& parent, const std::string& vehicle_op,
                     const VehicleBraking& braking = {});

/// tests/data/panda/panda_primitives.urdf with the Panda SRDF's disabled pairs.
Model panda_primitives();

}  // namespace kinsweep::testing
