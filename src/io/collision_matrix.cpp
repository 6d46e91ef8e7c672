#include "kinsweep/io/collision_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <tinyxml2.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/monitor/frame_poses.hpp"

namespace kinsweep {
namespace {

// splitmix64: a fixed, portable sequence per seed (std:: distributions differ between
// standard libraries, which would make the same seed give different matrices).
class SampleRng {
 public:
  explicit SampleRng(std::uint64_t seed) : s_(seed) {}
  double uniform(const Interval& range) {
    s_ += 0x9e3779b97f4a7c15ull;
    std::uint64_t z = s_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return range.lo + range.width() * static_cast<double>(z >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t s_;
};

// The 1-DOF inputs that are sampled, with their ranges; planar and floating inputs stay
// at their null pose (moving the whole robot does not change its self-distances).
struct SampledInput {
  int input = -1;
  Interval range;
  double default_position = 0.0;  // 0 clamped into the limits
};

std::vector<SampledInput> sampled_inputs(const Model& model) {
  std::vector<SampledInput> out;
  for (std::size_t i = 0; i < model.inputs().size(); ++i) {
    const Input& in = model.inputs()[i];
    if (in.kind != InputKind::OneDof) continue;
    const std::string where = "collision matrix: input '" + in.name + "'";
    const Joint& master = model.joint(in.joints.front());
    require(in.limits || master.kind == JointKind::Revolute, where + ": a prismatic input needs limits to be sampled");
    const Interval range = in.limits.value_or(Interval{-M_PI, M_PI});
    require(std::isfinite(range.lo) && std::isfinite(range.hi) && range.lo <= range.hi,
            where + ": NaN, infinite or inverted limits");
    out.push_back({static_cast<int>(i), range, std::clamp(0.0, range.lo, range.hi)});
  }
  return out;
}

// The link graph of every joint; a link without bodies joins its neighbours to each
// other, repeatedly (MoveIt's computeConnectionGraph), so a flange frame between two
// bodies does not hide their adjacency.
std::vector<std::set<int>> link_graph(const Model& model, const std::vector<std::vector<int>>& bodies_of) {
  const auto frames = model.frames();
  std::vector<std::set<int>> adjacent(frames.size());
  for (std::size_t f = 1; f < frames.size(); ++f) {
    if (!frames[f].is_link) continue;
    const int parent = model.parent_link(FrameIndex(static_cast<int>(f)));
    if (parent < 0) continue;
    adjacent[f].insert(parent);
    adjacent[static_cast<std::size_t>(parent)].insert(static_cast<int>(f));
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      if (!bodies_of[f].empty()) continue;
      const std::vector<int> neighbours(adjacent[f].begin(), adjacent[f].end());
      for (int a : neighbours)
        for (int b : neighbours)
          if (a != b && adjacent[static_cast<std::size_t>(a)].insert(b).second) changed = true;
    }
  }
  return adjacent;
}

// Body volumes in the root frame at one configuration, transformed on first use: most
// pairs are decided by their bounding spheres, so most bodies are never transformed.
class PosedBodies {
 public:
  explicit PosedBodies(const Model& model) : model_(model), points_(model.bodies().size()), posed_at_(model.bodies().size(), -1) {
    for (const Body& b : model.bodies()) {
      Vec3 lo = b.shape.points.empty() ? Vec3::Zero() : b.shape.points.front(), hi = lo;
      for (const Vec3& p : b.shape.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      const Vec3 c_body = 0.5 * (lo + hi);
      double r = 0.0;
      for (const Vec3& p : b.shape.points) r = std::max(r, (p - c_body).norm());
      center_body_.push_back(c_body);
      bound_radius_.push_back(r + b.shape.radius);
    }
    for (std::size_t b = 0; b < points_.size(); ++b) points_[b].resize(model.bodies()[b].shape.points.size());
  }

  void set_configuration(const State& state) {
    X_root_frame_ = frame_poses(model_, state);
    ++configuration_;
  }

  // SSCH distance <= 0; a result that is only a lower bound counts as contact.
  bool in_contact(BodyIndex a, BodyIndex b, DistanceCache* cache) {
    const Isometry& X_a = X_root_frame_[model_.body(a).frame.index()];
    const Isometry& X_b = X_root_frame_[model_.body(b).frame.index()];
    const double centres = (X_a * center_body_[static_cast<std::size_t>(a)] - X_b * center_body_[static_cast<std::size_t>(b)]).norm();
    if (centres > bound_radius_[static_cast<std::size_t>(a)] + bound_radius_[static_cast<std::size_t>(b)]) return false;
    return ssch_distance(view(a), view(b), {}, cache).distance <= 0.0;
  }

 private:
  SschView view(int body) {
    const std::size_t b = static_cast<std::size_t>(body);
    const Body& shape = model_.bodies()[b];
    if (posed_at_[b] != configuration_) {
      const Isometry& X = X_root_frame_[static_cast<std::size_t>(shape.frame)];
      for (std::size_t i = 0; i < points_[b].size(); ++i) points_[b][i] = X * shape.shape.points[i];
      posed_at_[b] = configuration_;
    }
    return {points_[b], shape.shape.radius};
  }

  const Model& model_;
  std::vector<Vec3> center_body_;
  std::vector<double> bound_radius_;
  std::vector<std::vector<Vec3>> points_;  // p_root of every body point
  std::vector<long> posed_at_;
  std::vector<Isometry> X_root_frame_;
  long configuration_ = 0;
};

// A link pair with its body pairs and their warm starts.
struct LinkPair {
  int link_a = -1, link_b = -1;  // frames
  std::vector<std::pair<int, int>> bodies;
  std::vector<DistanceCache> caches;
  bool seen_contact = false, seen_free = false;
};

bool in_contact(PosedBodies& posed, LinkPair& pair) {
  for (std::size_t k = 0; k < pair.bodies.size(); ++k)
    if (posed.in_contact(BodyIndex(pair.bodies[k].first), BodyIndex(pair.bodies[k].second), &pair.caches[k])) return true;
  return false;
}

}  // namespace

const char* collision_matrix_reason_name(CollisionReason reason) {
  switch (reason) {
    case CollisionReason::Adjacent: return "Adjacent";
    case CollisionReason::Default: return "Default";
    case CollisionReason::Always: return "Always";
    case CollisionReason::Never: return "Never";
  }
  return "";
}

CollisionMatrix compute_collision_matrix(const Model& model, const CollisionMatrixOptions& options) {
  require(options.samples >= 1, "collision matrix: samples must be >= 1, got " + std::to_string(options.samples));
  const std::vector<SampledInput> inputs = sampled_inputs(model);
  const auto frames = model.frames();
  std::vector<std::vector<int>> bodies_of(frames.size());
  for (std::size_t b = 0; b < model.bodies().size(); ++b)
    bodies_of[static_cast<std::size_t>(model.bodies()[b].frame)].push_back(static_cast<int>(b));
  const std::vector<std::set<int>> adjacent = link_graph(model, bodies_of);

  CollisionMatrix out;
  out.samples = options.samples;
  const auto disable = [&](const LinkPair& p, CollisionReason reason) {
    std::string a = frames[static_cast<std::size_t>(p.link_a)].name, b = frames[static_cast<std::size_t>(p.link_b)].name;
    if (b < a) std::swap(a, b);
    out.disabled.push_back({a, b, collision_matrix_reason_name(reason)});
    ++out.counts[static_cast<std::size_t>(reason)];
  };

  State state = State::null(model);
  const auto set_inputs = [&](auto&& position_of) {
    for (const SampledInput& in : inputs) {
      InputState& s = state.inputs[static_cast<std::size_t>(in.input)];
      s.mode = InputState::Mode::PositionVelocity;
      s.position = position_of(in);
    }
  };
  PosedBodies posed(model);
  set_inputs([](const SampledInput& in) { return in.default_position; });
  posed.set_configuration(state);

  std::vector<LinkPair> sampled;
  for (std::size_t a = 0; a < frames.size(); ++a) {
    for (std::size_t b = a + 1; b < frames.size(); ++b) {
      if (bodies_of[a].empty() || bodies_of[b].empty()) continue;
      ++out.link_pairs;
      LinkPair pair{static_cast<int>(a), static_cast<int>(b), {}, {}};
      for (int x : bodies_of[a])
        for (int y : bodies_of[b]) pair.bodies.emplace_back(x, y);
      pair.caches.resize(pair.bodies.size());
      if (adjacent[a].count(static_cast<int>(b))) {
        disable(pair, CollisionReason::Adjacent);
      } else if (in_contact(posed, pair)) {
        disable(pair, CollisionReason::Default);
      } else {
        const FrameIndex a_link(pair.link_a), b_link(pair.link_b);
        const FrameIndex common = model.common_frame(a_link, b_link);
        if (model.fixed_up_to(a_link, common) && model.fixed_up_to(b_link, common)) {
          disable(pair, CollisionReason::Never);  // no joint moves them: exactly never
        } else {
          sampled.push_back(std::move(pair));
        }
      }
    }
  }

  // A pair is dropped from the loop once seen both in contact and free: it stays enabled.
  std::vector<LinkPair*> live;
  for (LinkPair& p : sampled) live.push_back(&p);
  SampleRng rng(options.seed);
  const int report_every = std::max(1, options.samples / 100);
  for (int s = 0; s < options.samples; ++s) {
    set_inputs([&rng](const SampledInput& in) { return rng.uniform(in.range); });
    if (!live.empty()) {
      posed.set_configuration(state);
      for (LinkPair* p : live) (in_contact(posed, *p) ? p->seen_contact : p->seen_free) = true;
      std::erase_if(live, [](const LinkPair* p) { return p->seen_contact && p->seen_free; });
    }
    if (options.progress && ((s + 1) % report_every == 0 || s + 1 == options.samples)) options.progress(s + 1, options.samples);
  }
  for (const LinkPair& p : sampled) {
    if (!p.seen_free) disable(p, CollisionReason::Always);
    if (!p.seen_contact) disable(p, CollisionReason::Never);
  }
  std::sort(out.disabled.begin(), out.disabled.end(), [](const SrdfDisabledPair& x, const SrdfDisabledPair& y) {
    return std::tie(x.link1, x.link2) < std::tie(y.link1, y.link2);
  });
  return out;
}

void write_srdf(const std::string& path, const std::string& robot_name, std::span<const SrdfDisabledPair> entries) {
  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  tinyxml2::XMLElement* robot = doc.NewElement("robot");
  robot->SetAttribute("name", robot_name.c_str());
  doc.InsertEndChild(robot);
  robot->InsertEndChild(doc.NewComment(
      " Written by `kinsweep srdf`: link pairs never checked for self-collision. Never is statistical"
      " (no contact in the sampled configurations), see docs/collision-matrix.md. "));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const SrdfDisabledPair& e = entries[i];
    require(!e.link1.empty() && !e.link2.empty(), path + ": disabled pair " + std::to_string(i) + " without link names");
    tinyxml2::XMLElement* d = doc.NewElement("disable_collisions");
    d->SetAttribute("link1", e.link1.c_str());
    d->SetAttribute("link2", e.link2.c_str());
    if (!e.reason.empty()) d->SetAttribute("reason", e.reason.c_str());
    robot->InsertEndChild(d);
  }
  require(doc.SaveFile(path.c_str()) == tinyxml2::XML_SUCCESS, path + ": cannot write the SRDF");
}

std::vector<OverlappingLinks> overlapping_checked_links(const Model& model, const State& state) {
  const std::vector<Isometry> X_root_frame = frame_poses(model, state);
  const auto in_root = [&](BodyIndex body) {
    const Body& b = model.body(body);
    return transformed(X_root_frame[b.frame.index()], b.shape);
  };
  std::vector<OverlappingLinks> out;
  std::set<std::pair<int, int>> seen;  // link frames
  for (const BodyPair& p : model.pairs()) {
    const FrameIndex fa = model.body(p.a).frame, fb = model.body(p.b).frame;
    if (seen.count({fa, fb})) continue;
    const Ssch a = in_root(p.a), b = in_root(p.b);
    if (ssch_distance(a.view(), b.view()).distance > 0.0) continue;
    seen.insert({fa, fb});
    out.push_back({model.frame(fa).name, model.frame(fb).name});
  }
  return out;
}

std::string self_overlap_warning(const Model& model, const State& state, std::size_t max_named) {
  std::vector<OverlappingLinks> overlaps;
  try {
    overlaps = overlapping_checked_links(model, state);
  } catch (const Error&) {
    return "";  // the cycle itself reports what is wrong with the state
  }
  if (overlaps.empty()) return "";
  std::string names;
  for (std::size_t i = 0; i < std::min(max_named, overlaps.size()); ++i)
    names += (i ? ", " : "") + overlaps[i].link1 + "/" + overlaps[i].link2;
  if (overlaps.size() > max_named) names += ", ...";
  return std::to_string(overlaps.size()) + " checked link pair(s) overlap at this posture (" + names +
         "), so every cycle stops; without an SRDF every link pair not joined by a joint is checked: disable the "
         "pairs that cannot collide with `kinsweep srdf ROBOT.urdf --out ROBOT.srdf` and pass --srdf ROBOT.srdf";
}

}  // namespace kinsweep
