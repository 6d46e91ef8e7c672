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

// fuzz/corpus/urdf/entity_loop.urdf: tinyxml2 keeps "b&&&" where urdfdom's reader reads
// "b", so a loop urdfdom builds (and leaks) passed the loop check. Names with '&' and
// joints naming links the file lacks are refused before urdfdom sees the file.
TEST(FuzzRegression, UrdfNamesTheXmlReadersReadApartAreRefused) {
  const testing::TempDir dir("fuzz_regression_entity");
  const std::string loop = dir.write("entity_loop.urdf", R"(<robot name="loop">
  <link name="a"/><link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b&&&&"/><child link="a"/></joint>
</robot>)");
  EXPECT_NE(error_of([&] { (void)load_urdf(loop); }).find("'&'"), std::string::npos);
  const std::string named = dir.write("entity_link.urdf", R"(<robot name="loop">
  <link name="a"/><link name="b&&"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b&&"/></joint>
</robot>)");
  EXPECT_NE(error_of([&] { (void)load_urdf(named); }).find("'&'"), std::string::npos);
  const std::string unknown = dir.write("unknown_link.urdf", R"(<robot name="u">
  <link name="a"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="nowhere"/></joint>
</robot>)");
  const std::string message = error_of([&] { (void)load_urdf(unknown); });
  EXPECT_NE(message.find("joint 'ab' (line 3): <child> names link 'nowhere', which the file does not define"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace kinsweep
