// Vehicle operations: Vehicle_x, Vehicle_circ and their omnidirectional variants.
// Derivations and proofs: docs/joints.md#vehicle.
#include "kinsweep/joints/vehicle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/core/flop_count.hpp"
#include "kinsweep/joints/revolute.hpp"

namespace kinsweep {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kMaxSegmentTurn = 2.0 * std::numbers::pi / 3.0;

// sin(x)/x, with its Taylor series where the quotient loses digits.
double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}
double sinc_flops(double x) { return std::abs(x) < 1e-4 ? 3 : 2; }

// A planar rigid motion: rotation (c, s) about z, then translation (tx, ty). No default
// values: a CircPlan holds hundreds, written by the planner before any is read.
struct Planar {
  double c, s, tx, ty;

  Vec3 operator*(const Vec3& p) const {
    return {c * p.x() - s * p.y() + tx, s * p.x() + c * p.y() + ty, p.z()};
  }
  static constexpr double kApplyFlops = 8;
};

// X_veh(s, α), eq. (20).
Planar veh(double s, double alpha) {
  const double half = 0.5 * alpha;
  const double chord = s * sinc(half);
  return {std::cos(alpha), std::sin(alpha), chord * std::cos(half), chord * std::sin(half)};
}
double veh_flops(double alpha) { return 1 + sinc_flops(0.5 * alpha) + 1 + 2 + 4; }

constexpr double kRotateZFlops = 8;  // rotate_z: cos, sin, two 2-term rows

Vec3 rotate_z(double angle, const Vec3& p) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z()};
}

Interval ordered(const Interval& i) { return {std::min(i.lo, i.hi), std::max(i.lo, i.hi)}; }

// r grown by how far a drive that accelerates during the latency takes p from the arcs
// swept (JointMotion::deviation): every operation's result.
PointSweep with_slack(PointSweep r, const JointMotion& m, const Vec3& p) {
  r.radius += m.deviation.at(p);
  return r;
}

int checked(int value, int min, const char* op, const char* what) {
  if (value < min)
    throw Error(std::string(op) + ": " + what + " must be >= " + std::to_string(min) + ", got " +
                std::to_string(value));
  return value;
}

// L points per arc; the plan stores up to 64 segments (L·max_subarcs).
int checked_L(int L, const char* op) {
  if (L < 1 || L > 32) throw Error(std::string(op) + ": L must be in [1, 32], got " + std::to_string(L));
  return L;
}

// ---- Vehicle_x ---------------------------------------------------------------------

constexpr int kMaxXSubarcs = 2;  // revolute_subarcs() never needs more

int x_capacity(int max_subarcs) { return std::min(max_subarcs, kMaxXSubarcs); }

int x_max_points(int max_subarcs) {
  const int c = x_capacity(max_subarcs);
  return 2 * c * (1 + 4 * c);
}

// A ⊕ D of docs/joints.md#vehicle-x; `direction` is the range of travel directions
// relative to the start heading (H for VehicleX, phi + H for VehicleXOmni). With `flops`,
// adds what it computes (core/flop_count.hpp): its Circ2 calls' own counts, the
// direction range 2, a sum of A ⊕ D 3 per point written, the radius 1.
PointSweep vehicle_x(const Circ2& arc, const JointMotion& motion, const Interval& phi, const Vec3& p,
                     Vec3* out, double* flops = nullptr) {
  const Interval alpha = ordered(motion.alpha), s = ordered(motion.s), ph = ordered(phi);
  const Interval heading{std::min(0.0, alpha.lo), std::max(0.0, alpha.hi)};
  const double s_max = std::max(0.0, s.hi), s_min = std::min(0.0, s.lo);
  const auto count_arc = [&](const JointMotion& m, const Vec3& x) {
    if (flops) *flops += *arc.flops(m, nullptr, std::span<const Vec3>(&x, 1));
  };

  JointMotion m;
  m.q = heading;
  std::array<Vec3, 2 * kMaxXSubarcs> a_pts;
  const PointSweep a = arc.apply(m, p, a_pts.data());
  count_arc(m, p);

  std::array<Vec3, 1 + 4 * kMaxXSubarcs> d_pts;
  d_pts[0] = Vec3::Zero();
  int nd = 1;
  double rd = 0.0;
  m.q = {ph.lo + heading.lo, ph.hi + heading.hi};
  for (const double side : {s_max, s_min}) {
    if (side == 0.0) continue;
    const Vec3 reference(side, 0.0, 0.0);
    const PointSweep d = arc.apply(m, reference, d_pts.data() + nd);
    count_arc(m, reference);
    if (d.count == 1 && d.radius > 0.0) {
      // Direction range beyond the capacity: the arc fell back to the disc about 0,
      // which already holds the other side too.
      nd = 1;
      rd = std::max(s_max, -s_min);
      break;
    }
    nd += d.count;
    rd = std::max(rd, d.radius);
  }

  int count = 0;
  for (int i = 0; i < a.count; ++i)
    for (int j = 0; j < nd; ++j) out[count++] = a_pts[i] + d_pts[j];
  if (flops) *flops += 2 + 3.0 * count + 1;
  return {count, a.radius + rd};
}

// vehicle_x()'s flops on p, into scratch it discards.
double vehicle_x_flops(const Circ2& arc, const JointMotion& motion, const Interval& phi, const Vec3& p) {
  std::array<Vec3, 2 * kMaxXSubarcs * (1 + 4 * kMaxXSubarcs)> out;
  double f = 0.0;
  vehicle_x(arc, motion, phi, p, out.data(), &f);
  return f;
}

// ---- Vehicle_circ ------------------------------------------------------------------

struct CircResult {
  PointSweep sweep;
  bool fallback = false;  // the single ball, valid for every travel direction
};

// Eq. (22): every output point is a planar motion of p, or of the tangent apex u(p) of
// the first segment, and the radius is a + b·ρ. CircPlan holds the motions, computed
// once per motion (apply_all) or per point (apply): one code path for both.
struct CircPlan {
  static constexpr int kMaxSegments = 64;
  bool fallback = false;  // the single ball, valid for every travel direction
  double s_ext = 0.0;
  int segments = 0, corners = 0;
  struct Corner {
    Planar end, first;   // X_veh(s_i, α_j) and X_veh(s_i/n, α_j/n)
    double tan_half = 0; // tan(α_j / 2n)
    Planar along[kMaxSegments];  // X_veh(l·s_i/n, l·α_j/n), l = 1..n-1
  } corner[4];
  double radius_const = 0.0, radius_rho = 0.0;
  double flops = 0.0;  // of planning (core/flop_count.hpp), beside the code

  // Points apply() writes per input point.
  int points() const { return fallback ? 1 : 1 + corners * (1 + segments); }
  // The flops of apply() on one point: hypot; per corner the end point, d, the apex u
  // (10) and the motions along; the radius.
  double apply_flops() const {
    if (fallback) return 2;
    const double per_corner = Planar::kApplyFlops + (Planar::kApplyFlops + 3) + 10 + Planar::kApplyFlops * (segments - 1);
    return 1 + corners * per_corner + 2;
  }

  PointSweep apply(const Vec3& p, Vec3* out) const {
    const double rho = std::hypot(p.x(), p.y());
    if (fallback) {
      out[0] = Vec3(0.0, 0.0, p.z());
      return {1, rho + s_ext};
    }
    int count = 0;
    out[count++] = p;
    for (int c = 0; c < corners; ++c) {
      const Corner& k = corner[c];
      out[count++] = k.end * p;
      // Apex of the tangents at both ends of the first segment of p's arc, then carried
      // along the motion to every segment (X_veh(l·s/n, l·α/n) is a one-parameter group).
      const Vec3 d = k.first * p - p;
      const double t = k.tan_half;
      const Vec3 u = p + 0.5 * Vec3(d.x() + t * d.y(), d.y() - t * d.x(), 0.0);
      out[count++] = u;
      for (int l = 1; l < segments; ++l) out[count++] = k.along[l] * u;
    }
    // Distance of the motions between the corners from the corners' hull.
    return {count, radius_const + rho * radius_rho};
  }
};

// Plans eq. (22) for travel along x. Returns false when the segment count exceeds the
// plan's storage (then callers use the ball fallback, which is always valid).
void plan_vehicle_circ(int L, int max_subarcs, const Interval& s_in, const Interval& a_in, CircPlan& plan) {
  const Interval s = ordered(s_in), alpha = ordered(a_in);
  plan.s_ext = std::max(std::abs(s.lo), std::abs(s.hi));
  const double a_ext = std::max(std::abs(alpha.lo), std::abs(alpha.hi));

  // Segments per corner arc: L·k, each turning by <= π/2 where the capacity allows and
  // never by more than 2π/3, so the tangent apexes stay near the arc and on its outer
  // side (docs/joints.md#vehicle-circ-large-turns).
  const double k = std::clamp(std::ceil(a_ext / (L * kHalfPi)), 1.0, double(max_subarcs));
  const int segments = L * static_cast<int>(k);
  plan.fallback = a_ext / (L * k) > kMaxSegmentTurn || segments > CircPlan::kMaxSegments;
  plan.flops = 4;
  if (plan.fallback) return;
  plan.segments = segments;

  const double s_vals[2] = {s.lo, s.hi};
  const double a_vals[2] = {alpha.lo, alpha.hi};
  const int ns = s.lo == s.hi ? 1 : 2;
  const int na = alpha.lo == alpha.hi ? 1 : 2;
  plan.corners = 0;
  for (int i = 0; i < ns; ++i) {
    for (int j = 0; j < na; ++j) {
      const double si = s_vals[i], aj = a_vals[j];
      if (si == 0.0 && aj == 0.0) continue;  // the still motion: p itself
      CircPlan::Corner& c = plan.corner[plan.corners++];
      c.end = veh(si, aj);
      c.first = veh(si / segments, aj / segments);
      c.tan_half = std::tan(0.5 * aj / segments);
      for (int l = 1; l < segments; ++l) c.along[l] = veh(l * si / segments, l * aj / segments);
      plan.flops += veh_flops(aj) + 2 + veh_flops(aj / segments) + 3;
      for (int l = 1; l < segments; ++l) plan.flops += 4 + veh_flops(l * aj / segments);
    }
  }
  const double half = 0.5 * (alpha.hi - alpha.lo);
  const double sh = std::sin(0.5 * std::min(half, kPi));
  plan.radius_const = plan.s_ext * std::min(half * half / 6.0, 2.0);
  plan.radius_rho = 2.0 * sh * sh;
  plan.flops += 2 + 2 + 3 + 2;
}

// Eq. (22) for the point p (already in the frame whose x axis is the travel direction).
// With `flops`, adds the plan's and the point's counts.
CircResult vehicle_circ(int L, int max_subarcs, const Interval& s_in, const Interval& a_in,
                        const Vec3& p, Vec3* out, double* flops = nullptr) {
  CircPlan plan;
  plan_vehicle_circ(L, max_subarcs, s_in, a_in, plan);
  if (flops) *flops += plan.flops + plan.apply_flops();
  return {plan.apply(p, out), plan.fallback};
}

}  // namespace

Isometry vehicle_transform(double s, double alpha) {
  const Planar x = veh(s, alpha);
  Isometry X = Isometry::Identity();
  X.linear() << x.c, -x.s, 0.0, x.s, x.c, 0.0, 0.0, 0.0, 1.0;
  X.translation() = Vec3(x.tx, x.ty, 0.0);
  return X;
}

bool vehicle_arc_part(const JointMotion& m, JointMotion* part, Isometry* X_start) {
  const double lo = std::max(m.fraction.lo, 0.0), hi = std::min(m.fraction.hi, 1.0);
  if ((lo <= 0.0 && hi >= 1.0) || !(lo <= hi)) return false;
  *X_start = omni_vehicle_transform(m.phi.lo, lo * m.s.lo, lo * m.alpha.lo);
  *part = m;
  const double w = hi - lo;
  part->s = {w * m.s.lo, w * m.s.hi};
  part->alpha = {w * m.alpha.lo, w * m.alpha.hi};
  part->fraction = {0.0, 1.0};
  return true;
}

double vehicle_arc_part_slack(const JointMotion& m, double reach) {
  const double lo = std::max(m.fraction.lo, 0.0);
  const double ws = m.s.hi - m.s.lo, wa = m.alpha.hi - m.alpha.lo, wp = m.phi.hi - m.phi.lo;
  const double s_max = std::max(std::abs(m.s.lo), std::abs(m.s.hi));
  // The start's translation R_z(φ')·t turns by at most w_φ from R_z(φ.lo)·t, |t| <= λ0·max|s|.
  return lo * (ws + lo * s_max * wa * 0.5) + lo * wa * reach + lo * s_max * wp;
}

Isometry omni_vehicle_transform(double phi, double s, double alpha) {
  Isometry X = vehicle_transform(s, alpha);
  X.translation() = rotate_z(phi, X.translation());
  return X;
}

// ---- VehicleX / VehicleXOmni -------------------------------------------------------

VehicleX::VehicleX(int max_subarcs)
    : max_subarcs_(checked(max_subarcs, 1, "vehicle_x", "max_subarcs")),
      arc_(Vec3::UnitZ(), x_capacity(max_subarcs_)) {}

int VehicleX::max_points() const { return x_max_points(max_subarcs_); }

PointSweep VehicleX::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  return with_slack(vehicle_x(arc_, motion, Interval{0.0, 0.0}, p_child, out), motion, p_child);
}

VehicleXOmni::VehicleXOmni(int max_subarcs)
    : max_subarcs_(checked(max_subarcs, 1, "vehicle_x_omni", "max_subarcs")),
      arc_(Vec3::UnitZ(), x_capacity(max_subarcs_)) {}

int VehicleXOmni::max_points() const { return x_max_points(max_subarcs_); }

PointSweep VehicleXOmni::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  return with_slack(vehicle_x(arc_, motion, motion.phi, p_child, out), motion, p_child);
}

std::optional<double> VehicleX::point_flops(const JointMotion& motion, const Vec3& p_child) const {
  return vehicle_x_flops(arc_, motion, Interval{0.0, 0.0}, p_child) + motion.deviation.flops();
}

std::optional<double> VehicleXOmni::point_flops(const JointMotion& motion, const Vec3& p_child) const {
  return vehicle_x_flops(arc_, motion, motion.phi, p_child) + motion.deviation.flops();
}

// ---- VehicleCirc / VehicleCircOmni -------------------------------------------------

VehicleCirc::VehicleCirc(int L, int max_subarcs)
    : L_(checked_L(L, "vehicle_circ")),
      max_subarcs_(checked(max_subarcs, 1, "vehicle_circ", "max_subarcs")) {}

std::string VehicleCirc::name() const { return "vehicle_circ:" + std::to_string(L_); }

int VehicleCirc::max_points() const { return 4 * L_ * max_subarcs_ + 5; }

void VehicleCirc::sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<SweepTask> tasks) const {
  CircPlan plan;
  plan_vehicle_circ(L_, max_subarcs_, motion.s, motion.alpha, plan);
  for (SweepTask& t : tasks) {
    t.result = apply_each(t.in, t.out, [&](const Vec3& p, Vec3* o) { return with_slack(plan.apply(p, o), motion, p); });
    map_to_parent(X_parent_joint, t);
  }
}

std::optional<double> VehicleCirc::flops(const JointMotion& motion, const Isometry* X_parent_joint,
                                         std::span<const Vec3> in) const {
  CircPlan plan;
  plan_vehicle_circ(L_, max_subarcs_, motion.s, motion.alpha, plan);
  const auto n = static_cast<double>(in.size());
  return plan.flops + n * (plan.apply_flops() + motion.deviation.flops()) +
         (X_parent_joint ? flop_cost::kTransform * n * plan.points() : 0.0);
}

VehicleCircOmni::VehicleCircOmni(int L, int max_subarcs)
    : L_(checked_L(L, "vehicle_circ_omni")),
      max_subarcs_(checked(max_subarcs, 1, "vehicle_circ_omni", "max_subarcs")) {}

std::string VehicleCircOmni::name() const { return "vehicle_circ_omni:" + std::to_string(L_); }

int VehicleCircOmni::max_points() const { return 1 + (max_subarcs_ + 1) * 4 * (1 + L_ * max_subarcs_); }

namespace {

// The travel directions VehicleCircOmni sweeps: m + 1 of them, spread over φ.
struct OmniDirections {
  Interval phi, s;
  double s_ext = 0.0, w = 0.0;
  int m = 0;
};

OmniDirections omni_directions(const JointMotion& motion, int max_subarcs) {
  OmniDirections d;
  d.phi = ordered(motion.phi);
  d.s = ordered(motion.s);
  d.s_ext = std::max(std::abs(d.s.lo), std::abs(d.s.hi));
  d.w = d.phi.hi - d.phi.lo;
  // A still reference point makes the travel direction irrelevant.
  d.m = (d.w > 0.0 && d.s_ext > 0.0)
            ? static_cast<int>(std::clamp(std::ceil(d.w / kHalfPi), 1.0, double(max_subarcs)))
            : 0;
  return d;
}

}  // namespace

namespace {

// VehicleCircOmni's sweep of one point; with `flops`, adds what it computes: w and the
// direction count 2; per direction φ_k 3, the rotations of p and of the points written,
// and Vehicle_circ's own counts; the radius of the directions in between 8.
PointSweep omni_sweep(int L, int max_subarcs, const JointMotion& motion, const Vec3& p_child, Vec3* out,
                      double* flops = nullptr) {
  const auto [phi, s, s_ext, w, m] = omni_directions(motion, max_subarcs);
  if (flops) *flops += 1 + (m > 0 ? 1 : 0);

  // Per direction φ_k: VehicleCirc of R_z(−φ_k)·p, mapped back by R_z(φ_k). Every set
  // starts with p itself; it is kept once.
  int count = 0;
  double radius = 0.0;
  for (int k = 0; k <= m; ++k) {
    const double phi_k = m == 0 ? phi.lo : phi.lo + w * k / m;
    Vec3* dst = out + count - (k > 0 ? 1 : 0);  // overwrite the repeated start point
    const Vec3 saved = k > 0 ? dst[0] : Vec3::Zero();
    const CircResult r = vehicle_circ(L, max_subarcs, s, motion.alpha, rotate_z(-phi_k, p_child), dst, flops);
    if (flops) *flops += (m > 0 ? 3 : 0) + kRotateZFlops;
    if (r.fallback) {
      out[0] = Vec3(0.0, 0.0, p_child.z());
      return r.sweep;
    }
    for (int i = 0; i < r.sweep.count; ++i) dst[i] = rotate_z(phi_k, dst[i]);
    if (flops) *flops += kRotateZFlops * r.sweep.count;
    if (k > 0) dst[0] = saved;
    count += r.sweep.count - (k > 0 ? 1 : 0);
    radius = std::max(radius, r.sweep.radius);
  }
  if (m > 0) {
    const double sh = std::sin(0.5 * std::min(0.5 * w / m, kPi));
    radius += s_ext * 2.0 * sh * sh;
    if (flops) *flops += 8;
  }
  return {count, radius};
}

}  // namespace

PointSweep VehicleCircOmni::apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
  return with_slack(omni_sweep(L_, max_subarcs_, motion, p_child, out), motion, p_child);
}

std::optional<double> VehicleCircOmni::point_flops(const JointMotion& motion, const Vec3& p_child) const {
  std::vector<Vec3> out(static_cast<std::size_t>(max_points()));
  double f = 0.0;
  omni_sweep(L_, max_subarcs_, motion, p_child, out.data(), &f);
  return f + motion.deviation.flops();
}

}  // namespace kinsweep
