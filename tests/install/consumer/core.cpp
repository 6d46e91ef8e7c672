// A control loop that builds its model in code: kinsweep::core, Eigen only.
#include <cstdio>
#include <memory>

#include "kinsweep/geometry/primitives.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

int main() {
  using namespace kinsweep;
  ModelBuilder builder("world", "arm");
  ModelBuilder::JointSpec hinge;
  hinge.name = "hinge";
  hinge.kind = JointKind::Revolute;
  hinge.parent = "world";
  hinge.child = "link";
  hinge.axis = Vec3::UnitZ();
  hinge.limits = Interval{-3.0, 3.0};
  hinge.op = std::make_shared<Circ2>(Vec3::UnitZ(), 2);
  builder.add_joint(hinge);
  builder.add_input("hinge", InputKind::OneDof, {{"hinge"}}, hinge.limits,
                    JointBraking{.latency = 0.01, .deceleration = 5.0});
  ModelBuilder::JointSpec wrist = hinge;
  wrist.name = "wrist";
  wrist.parent = "link";
  wrist.child = "hand";
  wrist.X_parent_joint = Isometry(Eigen::Translation3d(0.6, 0.0, 0.0));
  builder.add_joint(wrist);
  builder.add_input("wrist", InputKind::OneDof, {{"wrist"}}, wrist.limits,
                    JointBraking{.latency = 0.01, .deceleration = 5.0});
  builder.add_body("arm", "link", box_ssch(Vec3(0.6, 0.05, 0.05)));
  builder.add_body("hand", "hand", box_ssch(Vec3(0.1, 0.1, 0.1)));
  builder.add_body("post", "world", box_ssch(Vec3(0.05, 0.05, 0.5)));
  const Model model = builder.build();
  Workspace ws(model);
  State state = State::null(model);
  state.inputs[0] = {.mode = InputState::Mode::PositionVelocity, .position = 0.0, .velocity = 1.0};
  const CycleResult r = run_cycle(model, state, ws);
  std::printf("core: %zu pairs, verdict %s\n", model.pairs().size(), r.verdict == Verdict::Stop ? "STOP" : "SAFE");
  return model.pairs().empty() ? 1 : 0;
}
