#include "support/models.hpp"

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/joints/operation_registry.hpp"

namespace kinsweep::testing {

Ssch cube(double h) {
  Ssch s;
  for (int i = 0; i < 8; ++i) s.points.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  return s;
}

void add_planar_base(ModelBuilder& b, const std::string& parent, const std::string& vehicle_op,
                     const VehicleBraking& braking) {
  const auto op = [](const std::string& type) { return make_operation(parse_operation_spec(type), Vec3::UnitZ()); };
  b.add_joint({.name = "base/location", .kind = JointKind::Location, .parent = parent, .child = "base/l",
               .op = op("trans3d1"), .child_is_link = false});
  b.add_joint({.name = "base/orientation", .kind = JointKind::Orientation, .parent = "base/l", .child = "base/o",
               .op = op("rot3d1"), .child_is_link = false});
  b.add_joint({.name = "base/vehicle", .kind = JointKind::Vehicle, .parent = "base/o", .child = "base", .op = op(vehicle_op)});
  b.add_input("base", InputKind::Planar, {{"base/location"}, {"base/orientation"}, {"base/vehicle"}}, std::nullopt, {},
              braking);
}

ModelBuilder small_arm(PairFilter filter) {
  ModelBuilder b("world", "arm");
  const Interval limits{-2, 2};
  const auto circ2 = make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), limits);
  const Isometry up(Eigen::Translation3d(0, 0, 1));
  b.add_joint({"j1", JointKind::Revolute, "world", "link1", Isometry::Identity(), Vec3::UnitZ(), limits, circ2});
  b.add_joint({"j2", JointKind::Revolute, "link1", "link2", up, Vec3::UnitZ(), limits, circ2});
  b.add_joint({"j3", JointKind::Revolute, "link2", "link3", up, Vec3::UnitZ(), limits, circ2});
  b.add_joint({"world_to_table", JointKind::Fixed, "world", "table", Isometry(Eigen::Translation3d(2, 0, 0))});
  b.add_input("j1", InputKind::OneDof, {{"j1"}});
  b.add_input("j2", InputKind::OneDof, {{"j2"}, {"j3", -2.0, 0.5}});
  for (const char* link : {"link1", "link2", "link3", "table"}) b.add_body(link, link, cube(0.1));
  b.set_pair_filter(std::move(filter));
  return b;
}

Model panda_primitives() {
  LoadOptions o;
  o.srdf = std::string(KINSWEEP_TEST_DATA) + "/panda/panda.srdf";
  return load_model(std::string(KINSWEEP_TEST_DATA) + "/panda/panda_primitives.urdf", o);
}

}  // namespace kinsweep::testing
