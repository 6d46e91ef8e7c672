#include "kinsweep/core/index.hpp"

#include <gtest/gtest.h>

#include <type_traits>
#include <unordered_set>
#include <vector>

#include "kinsweep/tree/model.hpp"

namespace kinsweep {
namespace {

// What the type system refuses: these are the point of typed indices.
static_assert(!std::is_convertible_v<int, FrameIndex>, "a raw int must be named: FrameIndex(i)");
static_assert(!std::is_constructible_v<FrameIndex, JointIndex>, "one kind of index is never another");
static_assert(!std::is_constructible_v<BodyIndex, FrameIndex>);
static_assert(!std::is_constructible_v<PairIndex, BodyIndex>);
static_assert(!std::is_convertible_v<JointIndex, InputIndex>);
// What it allows: an index reads as an int.
static_assert(std::is_convertible_v<FrameIndex, int>);
static_assert(std::is_constructible_v<FrameIndex, int>);
static_assert(sizeof(FrameIndex) == sizeof(int));
static_assert(std::is_trivially_copyable_v<BodyIndex>);
// Model functions take their own kind only.
static_assert(std::is_invocable_v<decltype(&Model::body_path), const Model&, BodyIndex>);
static_assert(!std::is_invocable_v<decltype(&Model::body_path), const Model&, FrameIndex>);
static_assert(!std::is_invocable_v<decltype(&Model::body_path), const Model&, int>);
static_assert(!std::is_invocable_v<decltype(&Model::common_frame), const Model&, BodyIndex, BodyIndex>);

TEST(TypeSafeIndex, DefaultIsInvalidAndReadsAsMinusOne) {
  constexpr FrameIndex none;
  static_assert(!none.is_valid());
  EXPECT_EQ(int(none), -1);
  EXPECT_TRUE(FrameIndex(0).is_valid());
  EXPECT_EQ(FrameIndex(3).index(), 3u);
}

TEST(TypeSafeIndex, CountsComparesAndHashes) {
  std::vector<int> seen;
  for (const JointIndex j : indices<JointIndex>(4)) seen.push_back(j);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  BodyIndex b(1);
  EXPECT_EQ(int(b++), 1);
  EXPECT_EQ(int(++b), 3);
  EXPECT_LT(BodyIndex(1), BodyIndex(2));
  EXPECT_EQ(BodyIndex(2), 2);
  std::unordered_set<PairIndex> set{PairIndex(1), PairIndex(1), PairIndex(4)};
  EXPECT_EQ(set.size(), 2u);
  int n = 0;
  for ([[maybe_unused]] const FrameIndex f : indices<FrameIndex>(0)) ++n;
  EXPECT_EQ(n, 0);
}

TEST(TypeSafeIndex, ModelAccessorsAgreeWithItsSpans) {
  ModelBuilder builder("world", "two links");
  ModelBuilder::JointSpec fixed{.name = "mount", .kind = JointKind::Fixed, .parent = "world", .child = "base"};
  builder.add_joint(fixed);
  builder.add_body("base", "base", Ssch{{Vec3::Zero()}, 0.1});
  builder.add_body("post", "world", Ssch{{Vec3(1, 0, 0)}, 0.1});
  const Model m = builder.build();
  const BodyIndex base = m.find_body("base");
  ASSERT_TRUE(base.is_valid());
  EXPECT_FALSE(m.find_body("nothing").is_valid());
  EXPECT_EQ(&m.body(base), &m.bodies()[base.index()]);
  const FrameIndex frame = m.body(base).frame;
  EXPECT_EQ(m.frame(frame).name, "base");
  EXPECT_EQ(m.joint(m.joint_below(frame)).name, "mount");
  EXPECT_EQ(m.path_joint(base, 0), m.joint_below(frame));
  EXPECT_EQ(m.path_level(base, m.find_frame("world")), 1);
  EXPECT_EQ(m.path_level(base, m.find_frame("base")), 0);
  EXPECT_FALSE(m.joint_below(m.find_frame("world")).is_valid());
  EXPECT_FALSE(m.moves_in_root(base));  // a fixed joint only
  EXPECT_TRUE(m.fixed_up_to(frame, m.find_frame("world")));
}

}  // namespace
}  // namespace kinsweep
