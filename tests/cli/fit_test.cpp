// `kinsweep fit`: the fitted model loads everywhere, has at most N points per body, keeps
// every collision vertex of the original bodies inside, and a second run hits the cache.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "cli_run.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/io/load_model.hpp"

namespace kinsweep {
namespace {

TEST(Fit, PandaModelIsConservativeAndLoads) {
  const std::string data = KINSWEEP_TEST_DATA;
  const std::string out = testing::write_temp("panda.fitted.yaml", "");
  const std::string cache = std::filesystem::path(out).parent_path() / "fit-cache";
  const std::string cmd = "fit " + data + "/panda/panda.urdf --srdf " + data + "/panda/panda.srdf --points 10 --out " + out;
  const auto first = testing::run_cli(cmd, "KINSWEEP_CACHE_DIR=" + cache);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("panda_link3"), std::string::npos);

  const Model original = load_model(data + "/panda/panda.urdf");
  const Model fitted = load_model(out);
  ASSERT_EQ(fitted.bodies().size(), original.bodies().size());
  ASSERT_EQ(fitted.pairs().size() < original.pairs().size(), true);  // the SRDF came along
  long checks = 0;
  for (std::size_t b = 0; b < original.bodies().size(); ++b) {
    const Body& o = original.bodies()[b];
    const Body& f = fitted.bodies()[static_cast<std::size_t>(fitted.find_body(o.name))];
    EXPECT_LE(f.shape.points.size(), 10u);
    for (const Vec3& p : o.shape.points) {
      const double d = reference_point_hull_distance(f.shape.points, p).distance;
      ASSERT_LE(d, f.shape.radius + 1e-9) << o.name;
      ++checks;
    }
  }
  EXPECT_GT(checks, 1000);

  // The same fit again comes from the cache.
  const auto second = testing::run_cli(cmd, "KINSWEEP_CACHE_DIR=" + cache);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.out.find("cached"), std::string::npos);
}

}  // namespace
}  // namespace kinsweep
