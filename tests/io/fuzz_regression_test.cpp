// Inputs the fuzz targets (fuzz/) found, each now a clear Error (docs/hardening.md).
#include <gtest/gtest.h>

#include <string>

#include "kinsweep/io/urdf_import.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

using testing::error_of;

// fuzz/corpus/urdf/loop.urdf: urdfdom leaked the links of the loop (LeakSanitizer).
TEST(FuzzRegression, UrdfKinematicLoopIsRefused) {
  const testing::TempDir dir("fuzz_regression_urdf");
  const std::string loop = dir.write("loop.urdf", R"(<robot name="loop">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="ca" type="fixed"><parent link="c"/><child link="a"/></joint>
</robot>)");
  const std::string message = error_of([&] { (void)load_urdf(loop); });
  EXPECT_NE(message.find(loop), std::string::npos) << message;
  EXPECT_NE(message.find("kinematic loop through link"), std::string::npos) << message;

  const std::string two = dir.write("two_parents.urdf", R"(<robot name="two">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
</robot>)");
  const std::string message2 = error_of([&] { (void)load_urdf(two); });
  EXPECT_NE(message2.find("joint 'bc': link 'c' is already the child of another joint"), std::string::npos)
      << message2;
}

}  // namespace
}  // namespace kinsweep
