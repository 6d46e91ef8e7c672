// Joint-state logs (CSV and JSON lines): parsing into states, lookup by time, and errors that
// name the file and line.
#include <gtest/gtest.h>

#include <sstream>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/viz/state_log.hpp"
#include "support/models.hpp"
#include "support/scratch.hpp"

namespace kinsweep::viz {
namespace {

using testing::error_of;

const Model& arm() {
  static const Model model = testing::small_arm().build();
  return model;
}

const Model& justin() {
  static const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf");
  return model;
}

StateLog csv(const std::string& text, const Model& model = arm()) {
  std::istringstream in(text);
  return parse_state_log_csv(in, model, "log.csv");
}

StateLog jsonl(const std::string& text, const Model& model = arm()) {
  std::istringstream in(text);
  return parse_state_log_jsonl(in, model, "log.jsonl");
}

const InputState& input(const StateLog& log, std::size_t sample, const std::string& name, const Model& model = arm()) {
  return log.states[sample].inputs[static_cast<std::size_t>(model.find_input(name))];
}

TEST(StateLog, CsvRowsBecomePositionVelocityStates) {
  const StateLog log = csv(
      "# recorded on the bench\n"
      "time, j1, j1.velocity, j2.position\n"
      "0.00, 0.1, 1.0, -0.2\n"
      "\n"
      "0.01, 0.11, 1.0, -0.25\r\n"
      "0.02, 0.12, 0.5, -0.3\n");
  ASSERT_EQ(log.times.size(), 3u);
  EXPECT_DOUBLE_EQ(log.times[1], 0.01);
  const InputState& j1 = input(log, 2, "j1");
  EXPECT_EQ(j1.mode, InputState::Mode::PositionVelocity);
  EXPECT_DOUBLE_EQ(j1.position, 0.12);
  EXPECT_DOUBLE_EQ(j1.velocity, 0.5);
  EXPECT_DOUBLE_EQ(input(log, 1, "j2").position, -0.25);
  EXPECT_DOUBLE_EQ(input(log, 1, "j2").velocity, 0.0);  // no velocity column: at rest
}

TEST(StateLog, JsonLinesMatchCsv) {
  const StateLog a = csv("time,j1,j1.velocity,j2\n0,0.1,1,-0.2\n0.5,0.2,0.5,-0.3\n");
  const StateLog b = jsonl(
      R"({"time": 0, "positions": {"j1": 0.1, "j2": -0.2}, "velocities": {"j1": 1}})"
      "\n"
      R"({"time": 0.5, "positions": {"j1": 0.2, "j2": -0.3}, "velocities": {"j1": 0.5}})"
      "\n");
  ASSERT_EQ(a.times, b.times);
  for (std::size_t k = 0; k < a.times.size(); ++k)
    for (std::size_t i = 0; i < arm().inputs().size(); ++i) {
      EXPECT_EQ(a.states[k].inputs[i].mode, b.states[k].inputs[i].mode);
      EXPECT_DOUBLE_EQ(a.states[k].inputs[i].position, b.states[k].inputs[i].position);
      EXPECT_DOUBLE_EQ(a.states[k].inputs[i].velocity, b.states[k].inputs[i].velocity);
    }
}

TEST(StateLog, PlanarJointsInBothFormats) {
  const StateLog a = csv("time,vehicle.x,vehicle.y,vehicle.yaw,vehicle.v,vehicle.omega,torso_j1\n0,1,2,0.5,0.3,-0.1,0.2\n",
                         justin());
  const StateLog b =
      jsonl(R"({"time": 0, "positions": {"vehicle": [1, 2, 0.5], "torso_j1": 0.2}, "velocities": {"vehicle": [0.3, -0.1]}})",
            justin());
  for (const StateLog* log : {&a, &b}) {
    const InputState& v = input(*log, 0, "vehicle", justin());
    EXPECT_EQ(v.mode, InputState::Mode::Pose);
    EXPECT_DOUBLE_EQ(v.xyz.x(), 1.0);
    EXPECT_DOUBLE_EQ(v.xyz.y(), 2.0);
    EXPECT_DOUBLE_EQ(v.rpy.z(), 0.5);
    EXPECT_TRUE(v.from_velocity);
    EXPECT_DOUBLE_EQ(v.linear_velocity, 0.3);
    EXPECT_DOUBLE_EQ(v.angular_velocity, -0.1);
    EXPECT_DOUBLE_EQ(input(*log, 0, "torso_j1", justin()).position, 0.2);
  }
}

TEST(StateLog, LatestSampleAtOrBeforeATime) {
  const StateLog log = csv("time,j1\n1.0,0\n2.0,0\n3.0,0\n");
  EXPECT_EQ(log.latest_at(0.5), -1);
  EXPECT_EQ(log.latest_at(1.0), 0);
  EXPECT_EQ(log.latest_at(1.999), 0);
  EXPECT_EQ(log.latest_at(2.0), 1);
  EXPECT_EQ(log.latest_at(99.0), 2);
}

TEST(StateLog, ErrorsNameTheFileAndLine) {
  const auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  std::string e = error_of([] { csv("time,j1\n0,0\n0.2,0\n0.1,0\n"); });
  EXPECT_TRUE(has(e, "log.csv line 4") && has(e, "does not increase")) << e;
  e = error_of([] { csv("time,j1\n0,0\n0.1,0\n0.1,0\n"); });
  EXPECT_TRUE(has(e, "log.csv line 4") && has(e, "does not increase")) << e;
  e = error_of([] { csv("time,j1\n0,0\n0.1,nan\n"); });
  EXPECT_TRUE(has(e, "log.csv line 3") && has(e, "'j1'") && has(e, "NaN")) << e;
  e = error_of([] { csv("time,j1\n0,0\n0.1,abc\n"); });
  EXPECT_TRUE(has(e, "line 3") && has(e, "not a number")) << e;
  e = error_of([] { csv("time,j1,elbow\n0,0,0\n"); });
  EXPECT_TRUE(has(e, "log.csv line 1") && has(e, "unknown joint 'elbow'")) << e;
  e = error_of([] { csv("time,j1.speed\n0,0\n"); });
  EXPECT_TRUE(has(e, "line 1") && has(e, "unknown field 'speed'")) << e;
  e = error_of([] { csv("time,j3\n0,0\n"); });
  EXPECT_TRUE(has(e, "line 1") && has(e, "mimic")) << e;
  e = error_of([] { csv("j1\n0\n"); });
  EXPECT_TRUE(has(e, "line 1") && has(e, "'time'")) << e;
  e = error_of([] { csv("time,j1\n0,0,1\n"); });
  EXPECT_TRUE(has(e, "line 2") && has(e, "3 values")) << e;
  e = error_of([] { csv("time,j1\n"); });
  EXPECT_TRUE(has(e, "no samples")) << e;
  e = error_of([] { jsonl("{\"time\": 0, \"positions\": {\"j1\": 0}}\n{\"time\": 1, \"positions\": {\"wrist\": 0}}\n"); });
  EXPECT_TRUE(has(e, "log.jsonl line 2") && has(e, "unknown joint 'wrist'")) << e;
  e = error_of([] { jsonl("{\"time\": 0, \"positions\": {\"j1\": 0}}\n{\"time\": -1}\n"); });
  EXPECT_TRUE(has(e, "log.jsonl line 2") && has(e, "does not increase")) << e;
  e = error_of([] { jsonl("{\"time\": 0, \"position\": {}}\n"); });
  EXPECT_TRUE(has(e, "line 1") && has(e, "unknown key 'position'")) << e;
  e = error_of([] { jsonl("{\"time\": 0,\n"); });
  EXPECT_TRUE(has(e, "line 1") && has(e, "malformed JSON")) << e;
  e = error_of([] { jsonl(R"({"time": 0, "positions": {"vehicle": [1, 2]}})", justin()); });
  EXPECT_TRUE(has(e, "positions.vehicle") && has(e, "3 numbers")) << e;
}

TEST(StateLog, LoadsByExtensionOrContent) {
  const testing::TempDir dir("state_log");
  const std::string csv_path = dir.write("a.csv", "time,j1\n0,0.5\n");
  const std::string jsonl_path = dir.write("b.jsonl", "{\"time\": 0, \"positions\": {\"j1\": 0.5}}\n");
  const std::string sniffed = dir.write("c.log", "\n{\"time\": 0, \"positions\": {\"j1\": 0.5}}\n");
  for (const std::string& path : {csv_path, jsonl_path, sniffed})
    EXPECT_DOUBLE_EQ(input(load_state_log(path, arm()), 0, "j1").position, 0.5) << path;
  const std::string e = error_of([&] { load_state_log(dir.write("d.csv", "time,j1\n0,x\n"), arm()); });
  EXPECT_NE(e.find("d.csv' line 2"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { load_state_log((dir.path / "missing.csv").string(), arm()); }).find("cannot open"),
            std::string::npos);
}

}  // namespace
}  // namespace kinsweep::viz
