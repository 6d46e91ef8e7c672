// Error's structured context: what() is formed from the fields, and a loader that
// rethrows an error places it by comparing files, not by reading message prefixes.
#include <gtest/gtest.h>

#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

TEST(Error, MessageIsFormedFromTheContext) {
  EXPECT_STREQ(Error("plain").what(), "plain");
  EXPECT_EQ(Error("plain").detail(), "plain");
  const Error full(ErrorContext::of_file("m.yaml", 7, "joints.elbow"), "bad");
  EXPECT_STREQ(full.what(), "m.yaml:7: 'joints.elbow': bad");
  EXPECT_EQ(full.context().line, 7);
  EXPECT_EQ(full.detail(), "bad");
  const Error joint(ErrorContext::of_joint("elbow", "r.urdf"), "zero <axis>");
  EXPECT_STREQ(joint.what(), "r.urdf: joint 'elbow': zero <axis>");
  EXPECT_EQ(joint.context().joint, "elbow");
}

TEST(Error, InFileFillsNestsOrKeeps) {
  // No file yet: filled in, the joint kept as a field.
  const Error builder(ErrorContext::of_joint("elbow"), "duplicate joint name");
  const Error in_urdf = builder.in_file("r.urdf");
  EXPECT_STREQ(in_urdf.what(), "r.urdf: joint 'elbow': duplicate joint name");
  EXPECT_EQ(in_urdf.context().file, "r.urdf");
  EXPECT_EQ(in_urdf.context().joint, "elbow");
  // The same file: unchanged, even when the message does not start with it.
  EXPECT_STREQ(in_urdf.in_file("r.urdf").what(), in_urdf.what());
  // Another file (a URDF that a model file names): nested whole.
  const Error in_yaml = in_urdf.in_file("m.yaml");
  EXPECT_STREQ(in_yaml.what(), "m.yaml: r.urdf: joint 'elbow': duplicate joint name");
  EXPECT_EQ(in_yaml.context().file, "m.yaml");
  // Placed at a key: the joint kept.
  const Error at = builder.placed_at(ErrorContext::of_file("m.yaml", 3, "joints"));
  EXPECT_STREQ(at.what(), "m.yaml:3: 'joints': joint 'elbow': duplicate joint name");
}

}  // namespace
}  // namespace kinsweep
