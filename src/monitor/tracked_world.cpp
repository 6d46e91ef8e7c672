#include "kinsweep/monitor/tracked_world.hpp"

#include <cmath>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"

namespace kinsweep {

TrackedWorld::TrackedWorld(const Model& model, TrackerSpec spec) : model_(&model), spec_(std::move(spec)) {
  const std::string where = "tracker '" + spec_.name + "'";
  require(spec_.max_objects > 0 && spec_.max_points > 0, where + ": max_objects and max_points must be > 0");
  require(spec_.max_age > 0.0, where + ": max_age must be > 0");  // NaN fails too
  for (const BodyIndex b : indices<BodyIndex>(model.bodies().size()))
    if (model.moves_in_root(b)) checked_.push_back(b);
}

void TrackedWorld::publish(std::span<const TrackedObject> objects, double capture_time) {
  const std::string where = "tracker '" + spec_.name + "'";
  require(std::isfinite(capture_time), where + ": capture_time must be finite");
  require(objects.size() <= spec_.max_objects,
          where + ": " + std::to_string(objects.size()) + " objects, more than max_objects = " +
              std::to_string(spec_.max_objects));
  for (const TrackedObject& o : objects) {
    validate_tracked(o);
    require(o.shape.points.size() <= spec_.max_points,
            where + ": object '" + o.name + "' has " + std::to_string(o.shape.points.size()) +
                " points, more than max_points = " + std::to_string(spec_.max_points));
  }
  TrackedList& slot = buffer_.back();
  slot.objects.assign(objects.begin(), objects.end());
  slot.capture_time = capture_time;
  slot.valid = true;
  buffer_.publish();
}

TrackedWorkspace::TrackedWorkspace(const TrackedWorld& world, const Workspace& ws) {
  std::vector<FrameVolumes::Entry> entries;
  for (const BodyIndex b : world.checked_bodies()) entries.push_back(FrameVolumes::Entry{b, ws.levels(b) - 1});
  volumes_ = FrameVolumes(world.model(), ws, entries);
  pairs_.resize(world.spec().max_objects * world.checked_bodies().size());
  swept_.resize(2 * world.spec().max_points);
}

TrackedResult update_tracked(const Model& model, const State& state, const Workspace& ws, TrackedWorld& world,
                             TrackedWorkspace& tws, const SensedOptions& options) {
  TrackedResult r;
  tws.count_ = 0;
  const TrackedList& list = world.latest();
  const double now = sensed_now(options);
  const auto fail = [&](SensedError e) {
    r.verdict = Verdict::Stop;
    r.error = e;
    tws.result_ = r;
    return r;
  };
  if (!list.valid) return fail(SensedError::NoSnapshot);
  if (!std::isfinite(now)) return fail(SensedError::NonFinite);
  const double age = now - list.capture_time;
  if (age < 0.0) return fail(SensedError::FromFuture);
  if (!(age <= world.spec().max_age)) return fail(SensedError::Stale);
  bool moving = false;
  for (const TrackedObject& o : list.objects) moving = moving || o.velocity_error > 0.0 || !o.velocity.isZero(0.0);
  // Objects at rest need no horizon: they occupy the same set whatever T_stop is.
  double t_stop = 0.0;
  if (moving) {
    t_stop = cycle_stop_time(model, state, options.horizon, &r.error_input);
    if (std::isnan(t_stop)) return fail(SensedError::NoStopTime);
    if (!std::isfinite(t_stop)) return fail(SensedError::NonFinite);
  }
  r.stop_time = t_stop;
  const double safety = model.safety_distance();
  const auto bodies = world.checked_bodies();
  tws.volumes_.update();
  for (std::size_t o = 0; o < list.objects.size(); ++o) {
    const SschView obj = sweep_tracked(list.objects[o], age, t_stop, tws.swept_);
    // The object's bounding sphere: its points' box centre and farthest point + radius.
    Vec3 lo = obj.points[0], hi = obj.points[0];
    for (const Vec3& p : obj.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Vec3 c = 0.5 * lo + 0.5 * hi;
    double reach = 0.0;
    for (const Vec3& p : obj.points) reach = std::max(reach, (p - c).norm());
    reach = (reach + obj.radius) * (1.0 + 1e-12);
    for (std::size_t k = 0; k < bodies.size(); ++k) {
      TrackedPair& pair = tws.pairs_[tws.count_++];
      pair.object = static_cast<int>(o);
      pair.body = bodies[k];
      const BoundingSphere& s = tws.volumes_.coarse_bounds(model, ws, static_cast<int>(k));
      const double gap = ((s.center - c).norm() - s.radius - reach) * (1.0 - 1e-12);
      if (gap > safety) {  // certified clear: the exact distance is not needed for the verdict
        pair.distance = DistanceResult{};
        pair.distance.status = DistanceStatus::LowerBoundOnly;
        pair.distance.distance = pair.distance.lower_bound = gap;
        ++r.bounded;
      } else {
        const SschView v = tws.volumes_.full(model, ws, static_cast<int>(k));
        pair.distance = v.points.empty() ? DistanceResult{} : ssch_distance(v, obj);  // unbounded: 0, STOP
        if (!(pair.distance.distance >= 0.0)) pair.distance.distance = 0.0;  // NaN: STOP
        ++r.exact;
      }
      if (pair.distance.distance < r.min_distance) {
        r.min_distance = pair.distance.distance;
        r.closest = static_cast<int>(tws.count_ - 1);
      }
    }
  }
  r.verdict = r.min_distance <= safety ? Verdict::Stop : Verdict::Safe;
  tws.result_ = r;
  return r;
}

}  // namespace kinsweep
