// SRDF <disable_collisions>: every pair of the four MoveIt SRDFs loads, the pairs
// leave the model's checked pairs, unknown links warn, malformed files throw.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/srdf.hpp"
#include "kinsweep/io/urdf_import.hpp"

namespace kinsweep {
namespace {

namespace fs = std::filesystem;

std::string data(const std::string& rel) { return std::string(KINSWEEP_TEST_DATA) + "/" + rel; }

struct Robot {
  const char* urdf;
  const char* srdf;
  std::size_t pairs;  // <disable_collisions> elements in the file
};

const Robot kRobots[] = {
    {"panda/panda.urdf", "panda/panda.srdf", 35},
    {"ur5/ur5.urdf", "ur5/ur5.srdf", 10},
    {"talos/talos.urdf", "talos/talos.srdf", 459},
    {"stretch/stretch_re2.urdf", "stretch/stretch_description_standard.srdf", 332},
};

TEST(Srdf, EveryPairLoadsAndLeavesTheCheckedPairs) {
  for (const Robot& r : kRobots) {
    SCOPED_TRACE(r.srdf);
    const SrdfDisabledCollisions all = read_srdf_disabled_collisions(data(r.srdf));
    EXPECT_EQ(all.pairs.size(), r.pairs);
    EXPECT_TRUE(all.warnings.empty());

    ModelBuilder builder = import_urdf(data(r.urdf));
    const SrdfDisabledCollisions known = read_srdf_disabled_collisions(data(r.srdf), builder.peek());
    EXPECT_EQ(known.pairs.size(), r.pairs);  // every link exists in the URDF
    EXPECT_TRUE(known.warnings.empty());

    const std::size_t unfiltered = import_urdf(data(r.urdf)).build().pairs().size();
    PairFilter filter;
    known.add_to(filter);
    EXPECT_EQ(filter.disabled_links.size(), r.pairs);
    builder.set_pair_filter(filter);
    const Model model = builder.build();
    EXPECT_LT(model.pairs().size(), unfiltered);
    // No checked pair is a disabled link pair.
    for (const BodyPair& p : model.pairs()) {
      const std::string& a = model.frames()[static_cast<std::size_t>(model.bodies()[static_cast<std::size_t>(p.a)].frame)].name;
      const std::string& b = model.frames()[static_cast<std::size_t>(model.bodies()[static_cast<std::size_t>(p.b)].frame)].name;
      for (const SrdfDisabledPair& d : known.pairs)
        EXPECT_FALSE((d.link1 == a && d.link2 == b) || (d.link1 == b && d.link2 == a)) << a << " " << b;
    }
    std::printf("[ srdf     ] %-44s %3zu disabled pairs, checked pairs %zu -> %zu\n", r.srdf, r.pairs, unfiltered,
                model.pairs().size());
  }
  const SrdfDisabledCollisions panda = read_srdf_disabled_collisions(data("panda/panda.srdf"));
  EXPECT_EQ(panda.pairs[0].link1, "panda_hand");
  EXPECT_EQ(panda.pairs[0].link2, "panda_leftfinger");
  EXPECT_EQ(panda.pairs[0].reason, "Adjacent");
  EXPECT_EQ(read_srdf_disabled_collisions(data("ur5/ur5.srdf")).pairs[0].reason, "");
}

struct TempFile {
  fs::path path;
  TempFile(const std::string& name, const std::string& text) : path(fs::temp_directory_path() / name) {
    std::ofstream(path) << text;
  }
  ~TempFile() { fs::remove(path); }
};

// An SRDF disables a link's own collision bodies. A body a model file hangs on that link's
// frame (a table on the Panda's base link) is not the link's geometry, and is checked
// against the links the SRDF pairs with the base ("Never": links 2 to 4; link 1 is
// adjacent by frame, which PairFilter::skip_adjacent leaves out).
TEST(Srdf, DisablesTheLinksOwnBodiesNotBodiesAddedToThem) {
  ModelBuilder builder = import_urdf(data("panda/panda_primitives.urdf"));
  builder.add_body("table", "panda_link0", Ssch{{Vec3(0.5, 0, -0.1), Vec3(0.9, 0, -0.1)}, 0.05});
  PairFilter filter;
  read_srdf_disabled_collisions(data("panda/panda.srdf"), builder.peek()).add_to(filter);
  builder.set_pair_filter(filter);
  const Model model = builder.build();
  const auto checked = [&](const std::string& a, const std::string& b) {
    const int ia = model.find_body(a), ib = model.find_body(b);
    for (const BodyPair& p : model.pairs())
      if ((p.a == ia && p.b == ib) || (p.a == ib && p.b == ia)) return true;
    return false;
  };
  int table_pairs = 0;
  for (const std::string link : {"panda_link2", "panda_link3", "panda_link4"})
    for (int b = 0; b < static_cast<int>(model.bodies().size()); ++b) {
      const std::string& name = model.bodies()[static_cast<std::size_t>(b)].name;
      if (name != link && name.rfind(link + "#", 0) != 0) continue;
      EXPECT_TRUE(checked("table", name)) << name;  // the SRDF disables panda_link0 with these links
      ++table_pairs;
    }
  EXPECT_GT(table_pairs, 0);
  // The links' own bodies stay disabled (panda_link0 and panda_link2: "Never").
  const auto own = [&](const std::string& link) {
    std::vector<std::string> out;
    for (const Body& b : model.bodies())
      if (b.name == link || b.name.rfind(link + "#", 0) == 0) out.push_back(b.name);
    return out;
  };
  ASSERT_FALSE(own("panda_link0").empty());
  for (const std::string& a : own("panda_link0"))
    for (const std::string& b : own("panda_link2")) EXPECT_FALSE(checked(a, b)) << a << " " << b;
}

TEST(Srdf, UnknownLinksWarnAndAreDropped) {
  const TempFile f("kinsweep_srdf_unknown.srdf", R"(<robot name="panda">
  <disable_collisions link1="panda_link0" link2="panda_link1" reason="Adjacent"/>
  <disable_collisions link1="panda_link0" link2="ghost_link" reason="Never"/>
</robot>)");
  const Model model = load_urdf(data("panda/panda.urdf"));
  const SrdfDisabledCollisions d = read_srdf_disabled_collisions(f.path.string(), model);
  ASSERT_EQ(d.pairs.size(), 1u);
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("ghost_link"), std::string::npos) << d.warnings[0];
  EXPECT_NE(d.warnings[0].find(f.path.string()), std::string::npos) << d.warnings[0];
  EXPECT_NE(d.warnings[0].find("line 3"), std::string::npos) << d.warnings[0];
}

TEST(Srdf, MalformedFilesThrowNamingTheFile) {
  const TempFile broken("kinsweep_srdf_broken.srdf", "<robot><disable_collisions link1=\"a\" ");
  const TempFile no_link("kinsweep_srdf_nolink.srdf", "<robot><disable_collisions link1=\"a\"/></robot>");
  for (const fs::path& p : {broken.path, no_link.path, fs::temp_directory_path() / "kinsweep_srdf_absent.srdf"}) {
    try {
      read_srdf_disabled_collisions(p.string());
      ADD_FAILURE() << "no error for " << p;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace kinsweep
