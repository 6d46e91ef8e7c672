// `kinsweep srdf`: a bare Panda URDF gets an SRDF that loads, the counts and the progress
// bar are printed, `check` warns about the bare URDF's overlaps until the SRDF is given
// (and the ready pose is then safe), and bad input exits 2.
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "kinsweep/io/srdf.hpp"

namespace kinsweep {
namespace {

using testing::run_cli;
using testing::write_temp;

const std::string kPanda = std::string(KINSWEEP_TEST_DATA) + "/panda/panda_primitives.urdf";

const char* kReady = R"({"joints": {"panda_joint1": {"position": 0}, "panda_joint2": {"position": -0.785},
  "panda_joint3": {"position": 0}, "panda_joint4": {"position": -2.356}, "panda_joint5": {"position": 0},
  "panda_joint6": {"position": 1.571}, "panda_joint7": {"position": 0.785}}})";

TEST(SrdfCommand, BarePandaGetsAnSrdfThatMakesTheReadyPoseSafe) {
  const std::string srdf = write_temp("panda_generated.srdf", "");
  const auto r = run_cli("srdf " + kPanda + " --out " + srdf + " --samples 300 --seed 7");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("sampling ["), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("300/300"), std::string::npos) << r.err;
  for (const char* word : {"Adjacent", "Default", "Always", "Never", "enabled", "300 samples (seed 7)"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
  EXPECT_FALSE(read_srdf_disabled_collisions(srdf).pairs.empty());

  const std::string state = write_temp("panda_ready.json", kReady);
  const auto bare = run_cli("check " + kPanda + " --state " + state);
  EXPECT_EQ(bare.exit_code, 3) << bare.out;
  EXPECT_NE(bare.err.find("kinsweep srdf"), std::string::npos) << bare.err;
  const auto with_srdf = run_cli("check " + kPanda + " --srdf " + srdf + " --state " + state);
  EXPECT_EQ(with_srdf.exit_code, 0) << with_srdf.out << with_srdf.err;
  EXPECT_EQ(with_srdf.err.find("kinsweep srdf"), std::string::npos) << with_srdf.err;
}

TEST(SrdfCommand, BadInputExitsTwo) {
  const auto zero = run_cli("srdf " + kPanda + " --out " + write_temp("zero.srdf", "") + " --samples 0");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("--samples"), std::string::npos) << zero.err;
  const auto unwritable = run_cli("srdf " + kPanda + " --out /nonexistent_kinsweep_dir/x.srdf --samples 10");
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_NE(unwritable.err.find("/nonexistent_kinsweep_dir/x.srdf"), std::string::npos) << unwritable.err;
  EXPECT_EQ(run_cli("srdf " + kPanda).exit_code, 2);  // --out is required
}

}  // namespace
}  // namespace kinsweep
