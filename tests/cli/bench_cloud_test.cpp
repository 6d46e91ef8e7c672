// `kinsweep bench --cloud-only`: the JSON of the cloud section on one Kinect frame, few
// repetitions, and kinsweep's distances certified against the brute-force reference.
#include <gtest/gtest.h>

#include <string>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;
using testing::run_cli;

const std::string kFig8 = std::string(KINSWEEP_SOURCE_DIR) + "/bench/fig8.json";
const std::string kFrame =
    std::string(KINSWEEP_SOURCE_DIR) + "/tests/data/sensors/pcl_kinect_sequence/frame_20121214T142255.814212.pcd";

TEST(CliBenchCloud, OneFrameJsonContract) {
  const auto r = run_cli("bench " + kFig8 + " --cloud-only --json --cycles 20 --cloud-reps 2 --no-cloud-scaling --cloud-frame " + kFrame);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_FALSE(out.contains("rows"));  // the Fig. 8 rows are not run
  ASSERT_TRUE(out.contains("cloud"));
  const json& c = out["cloud"];
  for (const char* key : {"frames", "camera", "resolution", "point_radius", "tightness", "decode_ms", "ingest_ms", "cycle",
                          "fcl", "brute_force", "agreement", "bodies"})
    EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_FALSE(c.contains("scaling"));
  ASSERT_EQ(c["frames"].size(), 1u);
  const json& f = c["frames"][0];
  EXPECT_EQ(f["width"], 640);
  EXPECT_EQ(f["height"], 480);
  EXPECT_EQ(f["points"], 307200);
  EXPECT_GT(f["points_used"].get<int>(), 1000);
  EXPECT_GT(f["cells"].get<int>(), 100);
  EXPECT_GT(c["decode_ms"]["pcd"]["median"].get<double>(), 0.0);
  for (const char* key : {"median", "p99", "filter_median", "rebuild_median"})
    EXPECT_GT(c["ingest_ms"][key].get<double>(), 0.0) << key;
  const json& cy = c["cycle"];
  EXPECT_GT(cy["bodies"].get<int>(), 20);  // the robot's bodies; table, shelf and wall do not move
  EXPECT_LT(cy["bodies"].get<int>(), cy["model_bodies"].get<int>());
  for (const char* key : {"exact_us", "verdict_us"}) {
    EXPECT_GT(cy[key]["median"].get<double>(), 0.0) << key;
    EXPECT_GE(cy[key]["p99"].get<double>(), cy[key]["median"].get<double>()) << key;
  }
  // The cloud lies in front of the robot, not through it.
  EXPECT_GT(cy["min_distance"].get<double>(), 0.0);

  // Certified: never above the exact distance to the point balls, and within tightness.
  const json& a = c["agreement"];
  EXPECT_EQ(a["certified_bodies"], cy["bodies"]);
  EXPECT_EQ(a["verdict_certified_bodies"], cy["bodies"]);
  EXPECT_TRUE(a["within_tightness"].get<bool>());
  ASSERT_EQ(c["bodies"].size(), cy["bodies"].get<std::size_t>());
  for (const json& b : c["bodies"]) {
    EXPECT_LE(b["kinsweep"].get<double>(), b["brute_force"].get<double>() + 1e-9) << b["name"];
    EXPECT_LE(b["kinsweep_verdict"].get<double>(), b["brute_force"].get<double>() + 1e-9) << b["name"];
    EXPECT_GE(b["kinsweep"].get<double>(), b["brute_force"].get<double>() - c["tightness"].get<double>()) << b["name"];
  }
  if (c["fcl"]["available"].get<bool>()) {
    EXPECT_GT(c["fcl"]["cycle_us"].get<double>(), 0.0);
    EXPECT_GT(c["fcl"]["leaves"].get<int>(), 0);
    EXPECT_GT(c["fcl"]["ratio_exact"].get<double>(), 0.0);
    for (const json& b : c["bodies"]) EXPECT_LE(b["fcl"].get<double>(), b["brute_force"].get<double>() + 1e-6) << b["name"];
  }
}

TEST(CliBenchCloud, MissingFrameIsAnInputError) {
  EXPECT_EQ(run_cli("bench " + kFig8 + " --cloud-only --no-cloud-scaling --cloud-frame /nonexistent/frame.pcd").exit_code, 2);
}

}  // namespace
}  // namespace kinsweep
