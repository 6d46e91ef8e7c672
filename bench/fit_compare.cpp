// Fitted against hull-vertex models: static points and radius, check cycle time and
// the smallest pair distance, for one moving state (every 1-DOF joint at mid-range,
// 0.5 rad/s). Run by bench/fit_compare.sh; figures in docs/fitting.md.
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <vector>
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/monitor.hpp"
using namespace kinsweep;
struct R { double us, radius, mind, pts; };
R run(const Model& m) {
  State s = State::null(m);
  for (size_t i = 0; i < m.inputs().size(); ++i) {
    const Input& in = m.inputs()[i];
    if (in.kind != InputKind::OneDof) continue;
    s.inputs[i].mode = InputState::Mode::PositionVelocity;
    s.inputs[i].position = in.limits ? in.limits->mid() : 0.0;
    s.inputs[i].velocity = in.limits && in.limits->width() < 0.2 ? 0.02 : 0.5;
  }
  Workspace ws(m);
  CycleResult r = run_cycle(m, s, ws);
  std::vector<double> t;
  for (int i = 0; i < 100; ++i) { auto t0 = std::chrono::steady_clock::now(); r = run_cycle(m, s, ws); t.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count()); }
  std::sort(t.begin(), t.end());
  double rad = 0, pts = 0;
  for (const BodyIndex b : indices<BodyIndex>(m.bodies().size())) { auto v = ws.volume(b, 0); rad += v.radius; pts += v.points.size(); }
  return {t[50], rad / m.bodies().size(), r.min_distance, pts / m.bodies().size()};
}
int main(int argc, char** argv) {
  LoadOptions o; if (argc > 3 && argv[3][0]) o.srdf = argv[3];
  std::vector<std::string> w; o.warnings = &w;
  Model hull = load_model(argv[1], o);
  LoadOptions o2; o2.warnings = &w;
  Model fit = load_model(argv[2], o2);
  R a = run(hull), b = run(fit);
  printf("| %s | %zu | %.1f / %.1f | %.4f / %.4f | %.0f / %.0f | %.1fx | %.4f / %.4f |\n", argv[4], hull.bodies().size(), a.pts, b.pts, a.radius, b.radius, a.us, b.us, a.us / b.us, a.mind, b.mind);
}
