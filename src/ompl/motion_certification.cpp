// Adaptive certification of a straight joint-space motion by swept volumes of its
// pieces, with exact static checks to find contact (docs/ompl.md).
#include "kinsweep/ompl/motion_certification.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

struct Piece {
  double a, b;  // t range
};

// The joint of the first non-finite coordinate, worded like describe_error; "" if none.
std::string non_finite(const Model& model, std::span<const double> q) {
  std::size_t k = 0;
  for (const Input& in : model.inputs()) {
    const std::size_t n = configuration_coordinates(in.kind);
    for (std::size_t c = k; c < k + n; ++c)
      if (!std::isfinite(q[c])) return "joint '" + in.name + "': NaN or infinite value";
    k += n;
  }
  return "";
}

// [0, t] covered by consecutive certified pieces; pieces share their computed ends.
double certified_prefix(std::vector<Piece> pieces) {
  std::sort(pieces.begin(), pieces.end(), [](const Piece& x, const Piece& y) { return x.a < y.a; });
  double t = 0.0;
  for (const Piece& p : pieces) {
    if (p.a > t) break;
    t = std::max(t, p.b);
  }
  return t;
}

}  // namespace

CycleResult check_configuration(BatchChecker& checker, std::span<const double> q, double refine_below) {
  CycleOptions options;
  options.refine_below = refine_below;
  const State state = configuration_state(checker.model(), q);
  return checker.check(std::span<const State>(&state, 1), options)[0];
}

MotionCertification certify_motion(BatchChecker& checker, std::span<const double> q_from,
                                   std::span<const double> q_to, const MotionCertificationOptions& options,
                                   bool want_last_valid) {
  const Model& model = checker.model();
  const std::size_t n = configuration_size(model);
  require(q_from.size() == n && q_to.size() == n,
          "certify_motion: configurations of model '" + model.name() + "' have " + std::to_string(n) +
              " coordinates, got " + std::to_string(q_from.size()) + " and " + std::to_string(q_to.size()));
  MotionCertification r;
  for (std::span<const double> q : {q_from, q_to}) {
    r.error = non_finite(model, q);
    if (!r.error.empty()) return r;
  }

  double length = 0.0;  // largest coordinate change over the whole motion
  for (std::size_t i = 0; i < n; ++i) length = std::max(length, std::abs(q_to[i] - q_from[i]));
  // The same formula as RealVectorStateSpace::interpolate, so a piece's ends are the
  // states a planner would compute; t = 0 and 1 give the ends exactly.
  auto at = [&](double t) {
    std::vector<double> q(n);
    for (std::size_t i = 0; i < n; ++i) q[i] = t == 1.0 ? q_to[i] : q_from[i] + (q_to[i] - q_from[i]) * t;
    return q;
  };
  // Pairs whose lower bound already clears the margin need no exact distance.
  CycleOptions cycle;
  cycle.refine_below = options.margin;

  // The goal first: a planner's extension most often fails there, and one static cycle
  // is cheaper than a swept one.
  std::vector<double> q_end(q_to.begin(), q_to.end());
  const CycleResult end = check_configuration(checker, q_end, options.margin);
  ++r.static_cycles;
  if (end.error != StateError::None) {
    r.error = describe_error(model, end);
    return r;
  }
  double contact = end.min_distance <= options.margin ? 1.0 : INFINITY;  // earliest t found in contact
  if (contact == 1.0 && !want_last_valid) {
    r.outcome = MotionCertification::Outcome::Contact;
    r.contact_time = 1.0;
    return r;
  }

  std::vector<Piece> pending{{0.0, 1.0}}, certified, open;
  std::vector<State> states;
  std::vector<double> ts;
  double stuck = INFINITY;    // start of the earliest unresolved piece
  double min_distance = INFINITY;
  auto invalid = [&](const CycleResult& c) {
    r.outcome = MotionCertification::Outcome::Invalid;
    r.error = describe_error(model, c);
    return r;
  };
  while (!pending.empty()) {
    states.clear();
    for (const Piece& p : pending) states.push_back(segment_state(model, at(p.a), at(p.b)));
    const std::vector<CycleResult> swept = checker.check(states, cycle);
    r.segment_cycles += static_cast<int>(states.size());
    open.clear();
    for (std::size_t i = 0; i < pending.size(); ++i) {
      if (swept[i].error != StateError::None) return invalid(swept[i]);
      if (swept[i].min_distance > options.margin) {
        certified.push_back(pending[i]);
        min_distance = std::min(min_distance, swept[i].min_distance);
      } else {
        open.push_back(pending[i]);
      }
    }
    pending.clear();
    if (open.empty()) break;

    // Contact is sought where certification failed: at the midpoints.
    states.clear();
    ts.clear();
    for (const Piece& p : open) ts.push_back(0.5 * (p.a + p.b));
    for (double t : ts) states.push_back(configuration_state(model, at(t)));
    const std::vector<CycleResult> fixed = checker.check(states, cycle);
    r.static_cycles += static_cast<int>(states.size());
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (fixed[i].error != StateError::None) return invalid(fixed[i]);
      if (fixed[i].min_distance <= options.margin) contact = std::min(contact, ts[i]);
    }
    if (contact < INFINITY && !want_last_valid) break;

    // Pieces past the earliest contact or unresolved piece cannot extend the prefix.
    for (const Piece& p : open) {
      if (p.a >= contact || p.a >= stuck) continue;
      if ((p.b - p.a) * length < options.min_step) {
        stuck = p.a;
        continue;
      }
      const double m = 0.5 * (p.a + p.b);
      pending.push_back({p.a, m});
      if (m < contact) pending.push_back({m, p.b});
    }
    if (stuck < INFINITY && !want_last_valid) break;
    std::erase_if(pending, [&](const Piece& p) { return p.a >= stuck; });
  }

  r.pieces = static_cast<int>(certified.size());
  if (contact == INFINITY && stuck == INFINITY && pending.empty()) {
    r.outcome = MotionCertification::Outcome::Certified;
    r.last_valid_time = 1.0;
    r.min_distance = min_distance;
    return r;
  }
  r.outcome = contact < INFINITY ? MotionCertification::Outcome::Contact : MotionCertification::Outcome::Unresolved;
  if (contact < INFINITY) r.contact_time = contact;
  r.last_valid_time = std::min(certified_prefix(certified), contact);
  return r;
}

}  // namespace kinsweep
