// Inputs the fuzz targets (fuzz/) found, each now a clear Error (docs/hardening.md).
#include <gtest/gtest.h>

#include <string>

#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/labels_file.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

using testing::error_of;

// fuzz/corpus/labels/bad_intrinsics.json: a number beyond double range escaped as
// nlohmann's out_of_range instead of an Error (terminate in the CLI).
TEST(FuzzRegression, JsonNumberOverflowIsAnError) {
  const testing::TempDir dir("fuzz_regression_viz");
  const std::string labels = dir.write("labels.json", R"({"intrinsics": {"fx": 1e309}, "labels": []})");
  const std::string m1 = error_of([&] { (void)viz::load_labels(labels); });
  EXPECT_NE(m1.find(labels + ": malformed JSON"), std::string::npos) << m1;
  const std::string camera = dir.write("camera.json", R"({"intrinsics": {"fx": -1e400}})");
  const std::string m2 = error_of([&] { (void)viz::load_camera(camera); });
  EXPECT_NE(m2.find(camera + ": malformed JSON"), std::string::npos) << m2;
}

}  // namespace
}  // namespace kinsweep
