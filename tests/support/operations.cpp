#include "support/operations.hpp"

#include <memory>
#include <numbers>
#include <string>

#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "kinsweep/joints/vehicle.hpp"

namespace kinsweep::testing {

std::vector<JointOperationPtr> every_operation() {
  std::vector<JointOperationPtr> ops;
  for (const std::string& type : operation_types())
    // "test_*": user types that tests register (tests/joints/operation_registry_test.cpp).
    if (type != "fixed" && !type.starts_with("test_")) ops.push_back(make_operation(parse_operation_spec(type), Vec3(0, 0.6, 0.8)));
  ops.push_back(std::make_shared<CircN>(Vec3::UnitX(), 8, 1));
  ops.push_back(std::make_shared<VehicleCirc>(3, 3));
  ops.push_back(std::make_shared<VehicleCircOmni>(2, 3));
  ops.push_back(std::make_shared<VehicleXOmni>(2));
  return ops;
}

const std::vector<LabelledOperation>& vehicle_operations() {
  static const std::vector<LabelledOperation> ops = {
      {"vehicle_circ:1", std::make_shared<VehicleCirc>(1)},
      {"vehicle_circ:2", std::make_shared<VehicleCirc>(2)},
      {"vehicle_circ:4", std::make_shared<VehicleCirc>(4, 2)},
      {"vehicle_x", std::make_shared<VehicleX>()},
      {"vehicle_x_omni", std::make_shared<VehicleXOmni>()},
      {"vehicle_circ_omni:2", std::make_shared<VehicleCircOmni>(2)},
  };
  return ops;
}

std::vector<JointMotion> every_regime() {
  std::vector<JointMotion> motions;
  for (const double w : {0.0, 1e-9, 1.0, std::numbers::pi, 4.0, 2 * std::numbers::pi, 20.0}) {
    JointMotion m;
    m.q = {-0.3, -0.3 + w};
    m.s = {-0.5 * w, w};
    m.alpha = {-0.2 * w, w};
    m.phi = {0.1, 0.1 + 0.5 * w};
    m.rotation = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    m.angle_error = 0.3 * w;
    m.translation = Vec3(1, -1, 0.5);
    m.position_error = 0.1 * w;
    motions.push_back(m);
  }
  return motions;
}

}  // namespace kinsweep::testing
