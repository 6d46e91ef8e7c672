// The operation registry: make_operation / parse_operation_spec / operation_types, the
// kind of every built-in type, and user types.
#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "support/operations.hpp"
#include "kinsweep/joints/vehicle.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::error_of;

TEST(OperationRegistry, EveryTypeBuildsAndRoundTrips) {
  for (const std::string& type : operation_types()) {
    if (type.starts_with("test_")) continue;  // registered by the user-type test below
    const OperationSpec spec = parse_operation_spec(type);
    EXPECT_EQ(spec.type, type);
    const JointOperationPtr op = make_operation(spec, Vec3::UnitZ(), std::nullopt);
    if (type == "fixed") {
      EXPECT_EQ(op, nullptr);
      continue;
    }
    ASSERT_NE(op, nullptr) << type;
    EXPECT_GE(op->max_points(), 1);
    // name() parses back to the same operation.
    const OperationSpec again = parse_operation_spec(op->name());
    EXPECT_EQ(again.type, type);
    EXPECT_EQ(make_operation(again, Vec3::UnitZ())->name(), op->name());
    // The registry's kind is the operation's: loaders match joints by it.
    EXPECT_EQ(op->motion_kind(), operation_joint_kind(type)) << type;
  }
  // The built-ins come first (user types registered by other tests follow).
  const std::vector<std::string> names = operation_types();
  ASSERT_GE(names.size(), 13u);
  EXPECT_EQ(names[12], "vehicle_circ_omni");
  EXPECT_EQ(operation_type_list(JointKind::Revolute), "circ1, circ2, circn:N");
  EXPECT_EQ(operation_type_list(JointKind::Vehicle), "vehicle_x, vehicle_circ:L, vehicle_x_omni, vehicle_circ_omni:L");
}

// A user operation: the point does not move (JointKind::Custom reads q only).
using Still = testing::StillOperation;

TEST(OperationRegistry, UserTypesWorkWhereBuiltInsDo) {
  register_operation_type({"test_still", JointKind::Custom, OperationParameter::Segments,
                           [](const OperationSpec&, const Vec3&, std::optional<Interval>) -> JointOperationPtr {
                             return std::make_shared<Still>(JointKind::Custom);
                           }});
  EXPECT_EQ(operation_types().back(), "test_still");
  EXPECT_EQ(operation_joint_kind("test_still"), JointKind::Custom);
  EXPECT_EQ(parse_operation_spec(" test_still:3 ").L, 3);
  EXPECT_EQ(make_operation(parse_operation_spec("test_still"), Vec3::UnitZ())->name(), "test_still");
  EXPECT_NE(operation_type_list().find("test_still:L"), std::string::npos);
  EXPECT_NE(operation_type_list(JointKind::Custom).find("test_still"), std::string::npos);
  EXPECT_EQ(operation_type_list(JointKind::Revolute).find("test_still"), std::string::npos);

  const auto still = [](const OperationSpec&, const Vec3&, std::optional<Interval>) -> JointOperationPtr {
    return std::make_shared<Still>(JointKind::Custom);
  };
  EXPECT_NE(error_of([&] { register_operation_type({"test_still", JointKind::Custom, {}, still}); }).find("already registered"),
            std::string::npos);
  EXPECT_NE(error_of([&] { register_operation_type({"circ2", JointKind::Revolute, {}, still}); }).find("already registered"),
            std::string::npos);
  EXPECT_NE(error_of([&] { register_operation_type({"Bad Name", JointKind::Custom, {}, still}); }).find("Bad Name"),
            std::string::npos);
  EXPECT_NE(error_of([&] { register_operation_type({"test_nofactory", JointKind::Custom, {}, {}}); }).find("no factory"),
            std::string::npos);
  EXPECT_NE(error_of([&] { register_operation_type({"test_fixed", JointKind::Fixed, {}, still}); }).find("test_fixed"),
            std::string::npos);
  // A factory whose operation sweeps another kind than its type declares is refused
  // when it builds, naming both kinds: a loader would otherwise put it on the wrong joints.
  register_operation_type({"test_lying", JointKind::Revolute, {}, still});
  const std::string lie = error_of([] { make_operation({"test_lying"}, Vec3::UnitZ()); });
  EXPECT_NE(lie.find("test_lying"), std::string::npos) << lie;
  EXPECT_NE(lie.find("revolute"), std::string::npos) << lie;
  EXPECT_NE(lie.find("custom"), std::string::npos) << lie;
}

TEST(OperationRegistry, ParsesParameters) {
  EXPECT_EQ(parse_operation_spec("circn:6").n, 6);
  EXPECT_EQ(parse_operation_spec(" vehicle_circ:3 ").L, 3);
  EXPECT_EQ(parse_operation_spec("vehicle_circ_omni:1").L, 1);
  EXPECT_EQ(parse_operation_spec("circn").n, 4);
  EXPECT_EQ(parse_operation_spec("vehicle_circ").L, 2);
  EXPECT_EQ(make_operation(parse_operation_spec("circn:6"), Vec3::UnitX())->name(), "circn:6");
  EXPECT_EQ(make_operation(parse_operation_spec("vehicle_circ:4"), Vec3::UnitX())->max_points(), 21);
}

TEST(OperationRegistry, RejectsInvalidSpecsNamingThem) {
  EXPECT_NE(error_of([] { parse_operation_spec("circ3"); }).find("circ3"), std::string::npos);
  EXPECT_NE(error_of([] { parse_operation_spec("circ2:4"); }).find("circ2"), std::string::npos);
  EXPECT_NE(error_of([] { parse_operation_spec("circn:1"); }).find("circn"), std::string::npos);
  EXPECT_NE(error_of([] { parse_operation_spec("circn:x"); }).find("circn"), std::string::npos);
  EXPECT_NE(error_of([] { parse_operation_spec("circn:"); }).find("circn"), std::string::npos);
  EXPECT_NE(error_of([] { parse_operation_spec("vehicle_circ:0"); }).find("vehicle_circ"), std::string::npos);
  EXPECT_NE(error_of([] { make_operation({"nope"}, Vec3::UnitZ()); }).find("nope"), std::string::npos);
  EXPECT_NE(error_of([] { make_operation({"circn", 1}, Vec3::UnitZ()); }).find("circn"), std::string::npos);
  EXPECT_NE(error_of([] { make_operation({"vehicle_circ", 4, 0}, Vec3::UnitZ()); }).find("vehicle_circ"),
            std::string::npos);
  EXPECT_NE(error_of([] { make_operation({"circ2"}, Vec3::Zero()); }).find("circ2"), std::string::npos);
  EXPECT_NE(error_of([] { make_operation({"trans1"}, Vec3(1, 1, 0)); }).find("trans1"), std::string::npos);
  EXPECT_NE(error_of([] { make_operation({"circ1"}, Vec3(0, 0, std::nan(""))); }).find("circ1"), std::string::npos);
  // Axis-free types ignore the axis.
  EXPECT_NO_THROW(make_operation({"rot3d1"}, Vec3::Zero()));
  EXPECT_NO_THROW(make_operation({"vehicle_x"}, Vec3::Zero()));
}

TEST(OperationRegistry, SubarcCapacityFromLimits) {
  auto subarcs = [](std::optional<Interval> limits) {
    const JointOperationPtr op = make_operation({"circ2"}, Vec3::UnitZ(), limits);
    return dynamic_cast<const Circ2&>(*op).max_subarcs();
  };
  EXPECT_EQ(subarcs(std::nullopt), 2);
  EXPECT_EQ(subarcs(Interval{-1.0, 1.0}), 1);
  EXPECT_EQ(subarcs(Interval{-kPi / 2, kPi / 2}), 1);
  EXPECT_EQ(subarcs(Interval{-2.9, 2.9}), 2);
  EXPECT_EQ(subarcs(Interval{-10.0, 10.0}), 2);
  EXPECT_EQ(make_operation({"circn", 5}, Vec3::UnitZ(), Interval{-2.9, 2.9})->max_points(), 10);
  EXPECT_EQ(make_operation({"vehicle_circ", 4, 2}, Vec3::UnitZ())->max_points(), 13);
  EXPECT_EQ(make_operation({"vehicle_x"}, Vec3::UnitZ())->max_points(), 10);
}

}  // namespace
}  // namespace kinsweep
