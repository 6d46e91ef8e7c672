// `kinsweep check` and `kinsweep sweep` with tracked objects (--tracked TRACKED.json): a
// person far away leaves the verdict as it was, one walking up to the robot stops it,
// the JSON lists every (object, body) pair, and bad files are input errors (exit 2, STOP).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;
using testing::run_cli;
using testing::write_temp;

const std::string kModel = std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml";

// Arms raised forward and moving: SAFE without obstacles (tests/cli/cloud_test.cpp).
std::string moving_state() {
  return write_temp("tracked_state.json", R"({"joints": {
    "left_arm_j1": {"position": 1.2, "velocity": 0.5}, "right_arm_j1": {"position": 1.2, "velocity": -0.5}}})");
}

std::string person_at(const std::string& name, double x, double y, double vx) {
  return write_temp(name, R"({"age": 0.05, "objects": [{"name": "person", "points": [[)" + std::to_string(x) + ", " +
                              std::to_string(y) + R"(, 0.0], [)" + std::to_string(x) + ", " + std::to_string(y) +
                              R"(, 1.7]], "radius": 0.2, "velocity": [)" + std::to_string(vx) +
                              R"(, 0, 0], "velocity_error": 1.6}]})");
}

TEST(TrackedCli, AFarPersonKeepsTheVerdictAndANearOneStops) {
  const std::string state = moving_state();
  const auto alone = run_cli("check " + kModel + " --state " + state);
  ASSERT_EQ(alone.exit_code, 0) << alone.out << alone.err;

  const auto far = run_cli("check " + kModel + " --state " + state + " --tracked " + person_at("far.json", 6.0, 0.0, 0.0));
  EXPECT_EQ(far.exit_code, 0) << far.out << far.err;
  EXPECT_NE(far.out.find("tracked"), std::string::npos) << far.out;

  const auto near = run_cli("check " + kModel + " --state " + state + " --tracked " +
                            person_at("near.json", 1.2, 0.0, -1.0));
  EXPECT_EQ(near.exit_code, 3) << near.out << near.err;
  EXPECT_NE(near.out.find("<= safety distance"), std::string::npos) << near.out;
}

TEST(TrackedCli, SweepJsonListsEveryPair) {
  const auto r = run_cli("sweep " + kModel + " --state " + moving_state() + " --json --tracked " +
                         person_at("j.json", 2.5, 1.0, 0.0));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  ASSERT_TRUE(doc.contains("tracked"));
  const json& t = doc["tracked"];
  EXPECT_GT(t["stop_time"].get<double>(), 0.0);
  ASSERT_GT(t["pairs"].size(), 10u);
  double smallest = 1e9;
  for (const json& p : t["pairs"]) {
    EXPECT_EQ(p["object"], "person");
    EXPECT_EQ(p["frame"], "world");
    smallest = std::min(smallest, p["distance"].get<double>());
  }
  EXPECT_DOUBLE_EQ(t["min_distance"].get<double>(), smallest);
}

TEST(TrackedCli, BadFilesAreInputErrors) {
  const std::string state = moving_state();
  const std::string cases[] = {
      R"({"objects": [{"points": [[0, 0, "x"]]}]})",
      R"({"objects": [{"points": []}]})",
      R"({"age": -1, "objects": []})",
      R"({"objects": [{"points": [[0, 0, 0]], "velocity_error": -2}]})",
      R"({"objects": 3})",
      R"(not json)",
  };
  int k = 0;
  for (const std::string& text : cases) {
    const std::string file = write_temp("bad" + std::to_string(k++) + ".json", text);
    const auto r = run_cli("check " + kModel + " --state " + state + " --tracked " + file);
    EXPECT_EQ(r.exit_code, 2) << text << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("STOP") + r.err.find("STOP"), 2 * std::string::npos) << text;
  }
  // Moving objects with joints given as intervals and no --horizon: STOP, naming the input.
  const std::string intervals = write_temp("iv.json", R"({"joints": {"left_arm_j1": {"interval": [1.2, 1.25]}, "right_arm_j1": {"interval": [1.2, 1.2]}}})");
  const auto r = run_cli("check " + kModel + " --state " + intervals + " --tracked " + person_at("m.json", 3.0, 0, 0));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--horizon"), std::string::npos) << r.err;
  const auto h = run_cli("check " + kModel + " --state " + intervals + " --horizon 0.3 --tracked " +
                         person_at("m2.json", 6.0, 0, 0));
  EXPECT_EQ(h.exit_code, 0) << h.out << h.err;
}

}  // namespace
}  // namespace kinsweep
