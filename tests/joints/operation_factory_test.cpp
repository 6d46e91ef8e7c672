// make_operation / parse_operation_spec / operation_types.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/operation_factory.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "kinsweep/joints/vehicle.hpp"

namespace kinsweep {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(OperationFactory, EveryTypeBuildsAndRoundTrips) {
  for (const std::string& type : operation_types()) {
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
  }
  EXPECT_EQ(operation_types().size(), 13u);
}

TEST(OperationFactory, ParsesParameters) {
  EXPECT_EQ(parse_operation_spec("circn:6").n, 6);
  EXPECT_EQ(parse_operation_spec(" vehicle_circ:3 ").L, 3);
  EXPECT_EQ(parse_operation_spec("vehicle_circ_omni:1").L, 1);
  EXPECT_EQ(parse_operation_spec("circn").n, 4);
  EXPECT_EQ(parse_operation_spec("vehicle_circ").L, 2);
  EXPECT_EQ(make_operation(parse_operation_spec("circn:6"), Vec3::UnitX())->name(), "circn:6");
  EXPECT_EQ(make_operation(parse_operation_spec("vehicle_circ:4"), Vec3::UnitX())->max_points(), 21);
}

TEST(OperationFactory, RejectsInvalidSpecsNamingThem) {
  auto message = [](const auto& f) -> std::string {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message([] { parse_operation_spec("circ3"); }).find("circ3"), std::string::npos);
  EXPECT_NE(message([] { parse_operation_spec("circ2:4"); }).find("circ2"), std::string::npos);
  EXPECT_NE(message([] { parse_operation_spec("circn:1"); }).find("circn"), std::string::npos);
  EXPECT_NE(message([] { parse_operation_spec("circn:x"); }).find("circn"), std::string::npos);
  EXPECT_NE(message([] { parse_operation_spec("circn:"); }).find("circn"), std::string::npos);
  EXPECT_NE(message([] { parse_operation_spec("vehicle_circ:0"); }).find("vehicle_circ"), std::string::npos);
  EXPECT_NE(message([] { make_operation({"nope"}, Vec3::UnitZ()); }).find("nope"), std::string::npos);
  EXPECT_NE(message([] { make_operation({"circn", 1}, Vec3::UnitZ()); }).find("circn"), std::string::npos);
  EXPECT_NE(message([] { make_operation({"vehicle_circ", 4, 0}, Vec3::UnitZ()); }).find("vehicle_circ"),
            std::string::npos);
  EXPECT_NE(message([] { make_operation({"circ2"}, Vec3::Zero()); }).find("circ2"), std::string::npos);
  EXPECT_NE(message([] { make_operation({"trans1"}, Vec3(1, 1, 0)); }).find("trans1"), std::string::npos);
  EXPECT_NE(message([] { make_operation({"circ1"}, Vec3(0, 0, std::nan(""))); }).find("circ1"), std::string::npos);
  // Axis-free types ignore the axis.
  EXPECT_NO_THROW(make_operation({"rot3d1"}, Vec3::Zero()));
  EXPECT_NO_THROW(make_operation({"vehicle_x"}, Vec3::Zero()));
}

TEST(OperationFactory, SubarcCapacityFromLimits) {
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
