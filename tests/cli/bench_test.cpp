// `kinsweep bench`: the JSON contract on bench/fig8.json (few cycles), paths relative
// to the benchmark file, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;
using testing::run_cli;
using testing::write_temp;

const std::string kFig8 = std::string(KINSWEEP_SOURCE_DIR) + "/bench/fig8.json";

TEST(CliBench, Fig8JsonContract) {
  const auto r = run_cli("bench " + kFig8 + " --json --cycles 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  ASSERT_TRUE(out["rows"].is_array());
  ASSERT_EQ(out["rows"].size(), 4u);
  const char* names[] = {"fast", "fast+vehicle", "accurate", "accurate+vehicle"};
  const int circ2[] = {6, 6, 10, 10};
  for (std::size_t i = 0; i < 4; ++i) {
    const json& row = out["rows"][i];
    for (const char* key : {"name", "circ1", "circ2", "vehicle", "bodies", "pairs", "sv_us", "dist_us", "total_us",
                            "p99_us", "flops_sv"})
      EXPECT_TRUE(row.contains(key)) << names[i] << ": " << key;
    EXPECT_EQ(row["name"], names[i]);
    // 20 revolute joints in the model; the rows choose Circ2 for 6 or 10 of them.
    EXPECT_EQ(row["circ2"].get<int>(), circ2[i]);
    EXPECT_EQ(row["circ1"].get<int>(), 20 - circ2[i]);
    EXPECT_EQ(row["vehicle"].get<int>(), i % 2);
    EXPECT_GT(row["bodies"].get<int>(), 0);
    EXPECT_GT(row["pairs"].get<int>(), 0);
    for (const char* key : {"sv_us", "dist_us", "total_us"}) EXPECT_GT(row[key].get<double>(), 0.0) << key;
    EXPECT_GE(row["p99_us"].get<double>(), row["total_us"].get<double>());
    EXPECT_GT(row["flops_sv"].get<double>(), 0.0);
    // Counted by the sweep's own calls: its parts add up, and the uncapped sweep keeps
    // every point, so it costs at least as much in its operations.
    const json& parts = row["flops_sv_parts"];
    double sum = 0.0;
    for (const char* part : {"operations", "transforms", "reductions", "bounds", "radii"}) sum += parts[part].get<double>();
    EXPECT_NEAR(sum, row["flops_sv"].get<double>(), 3.0) << names[i];
    EXPECT_GT(parts["operations"].get<double>(), 0.0);
    EXPECT_GT(parts["volumes"].get<int>(), 0);
    EXPECT_FALSE(row.contains("flops_unknown_operation")) << row["flops_unknown_operation"].dump();
  }
  // The vehicle adds three abstract joints with operations: more flops.
  EXPECT_GT(out["rows"][1]["flops_sv"].get<double>(), out["rows"][0]["flops_sv"].get<double>());
  EXPECT_GT(out["rows"][3]["flops_sv"].get<double>(), out["rows"][2]["flops_sv"].get<double>());

  for (const char* section : {"distance_vs_bullet", "distance_vs_fcl"}) {
    const json& d = out[section];
    const std::string ns = std::string(section) == "distance_vs_bullet" ? "bullet_ns" : "fcl_ns";
    for (const std::string& key : std::vector<std::string>{"pairs", "kinsweep_ns", "ratio", "max_abs_diff", ns}) EXPECT_TRUE(d.contains(key)) << section << ": " << key;
    EXPECT_EQ(d["pairs"], out["rows"][3]["pairs"]);
    if (!d["available"].get<bool>()) continue;  // built without that library
    EXPECT_GT(d["kinsweep_ns"].get<double>(), 0.0);
    EXPECT_GT(d[ns].get<double>(), 0.0);
    EXPECT_GE(d["max_abs_diff"].get<double>(), 0.0);
    // kinsweep is exact: it agrees with the independent reference on every pair.
    EXPECT_LT(d["max_err_vs_reference"]["kinsweep"].get<double>(), 1e-9);
  }
}

TEST(CliBench, PathsAreRelativeToTheBenchmarkFile) {
  namespace fs = std::filesystem;
  json bench;
  std::ifstream(kFig8) >> bench;
  const fs::path file = write_temp("one_row.json", "");
  const fs::path model = fs::path(KINSWEEP_SOURCE_DIR) / "models/justin_like/justin_like.urdf";
  bench["model"] = fs::relative(model, file.parent_path()).string();
  bench["rows"] = json::array({bench["rows"][0]});
  std::ofstream(file) << bench.dump();
  const auto r = run_cli("bench " + file.string() + " --json --cycles 5 --no-baselines");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  ASSERT_EQ(out["rows"].size(), 1u);
  EXPECT_EQ(out["rows"][0]["name"], "fast");
  EXPECT_FALSE(out["distance_vs_bullet"]["available"].get<bool>());
  EXPECT_TRUE(out["distance_vs_fcl"]["ratio"].is_null());
}

TEST(CliBench, BadInputIsAnInputError) {
  EXPECT_EQ(run_cli("bench /nonexistent/bench.json").exit_code, 2);
  EXPECT_EQ(run_cli("bench " + write_temp("bad.json", R"({"model": "missing.urdf", "rows": [{"name": "x"}]})")).exit_code, 2);
  const auto r = run_cli("bench " + kFig8 + " --row no_such_row --no-baselines --cycles 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--row"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace kinsweep
