// Static distance Jacobians (docs/jacobians.md): GJK finds the witness features, the
// feature pair gives the exact witness points, and each joint between a body and the
// pair's common frame adds n·(ω × p + v) for the witness point p it moves.
#include "kinsweep/monitor/distance_jacobian.hpp"

#include <algorithm>
#include <cmath>

#include "kinsweep/core/error.hpp"
#include "kinsweep/monitor/batch.hpp"
#include "witness_geometry.hpp"

namespace kinsweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int input_size(InputKind kind) { return static_cast<int>(configuration_coordinates(kind)); }

// The configuration coordinates a joint's motion depends on (offset: its input's first).
int joint_coordinates(const Joint& joint, InputKind kind, int offset, int* out) {
  const bool planar = kind == InputKind::Planar;
  int n = 0;
  switch (joint.kind) {
    case JointKind::Revolute:
    case JointKind::Prismatic: out[n++] = offset; break;
    case JointKind::Location:
      for (int a = 0; a < (planar ? 2 : 3); ++a) out[n++] = offset + a;
      break;
    case JointKind::Orientation:
      if (planar) out[n++] = offset + 2;
      else
        for (int a = 3; a < 6; ++a) out[n++] = offset + a;
      break;
    default: break;  // fixed; vehicle joints sit at their braking start
  }
  return n;
}

// The witness feature of one hull: the points within `tol` of its supporting plane
// with outward normal n, reduced to its affine dimension (0 point, 1 segment, 2 face)
// and the points spanning it.
struct Feature {
  int dim = 0;
  Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero(), p2 = Vec3::Zero();  // p0 (point); p0-p1 (segment ends); p0, p1, p2 span the face
};

Feature find_feature(std::span<const Vec3> points, const Vec3& n, double tol, std::span<int> scratch) {
  double top = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) top = std::max(top, n.dot(p));
  Feature f;
  std::size_t count = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (n.dot(points[i]) >= top - tol) scratch[count++] = static_cast<int>(i);
  f.p0 = points[static_cast<std::size_t>(scratch[0])];
  // The farthest point from p0, then the farthest from the line through both.
  double far = 0.0;
  for (std::size_t k = 1; k < count; ++k) {
    const Vec3& p = points[static_cast<std::size_t>(scratch[k])];
    if (const double d = (p - f.p0).norm(); d > far) far = d, f.p1 = p;
  }
  if (far <= tol) return f;
  f.dim = 1;
  const Vec3 e = (f.p1 - f.p0) / far;
  double off = 0.0;
  double lo = 0.0, hi = far;  // the segment's extent along e (p0 need not be an end)
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 d = points[static_cast<std::size_t>(scratch[k])] - f.p0;
    const double t = d.dot(e);
    lo = std::min(lo, t), hi = std::max(hi, t);
    if (const double o = (d - t * e).norm(); o > off) off = o, f.p2 = f.p0 + d;
  }
  if (off > tol) {
    f.dim = 2;
    return f;
  }
  const Vec3 base = f.p0;
  f.p0 = base + lo * e;
  f.p1 = base + hi * e;
  return f;
}

Vec3 closest_on_segment(const Vec3& p, const Vec3& s0, const Vec3& s1) {
  return s0 + detail::segment_parameter(p, s0, s1) * (s1 - s0);
}

// Exact closest points of two witness features, or false when they are not unique.
// a is the feature of A (towards B), b that of B.
bool feature_witnesses(const Feature& fa, const Feature& fb, Vec3& a, Vec3& b) {
  const auto point_to = [](const Vec3& p, const Feature& f) -> Vec3 {
    if (f.dim == 0) return f.p0;
    if (f.dim == 1) return closest_on_segment(p, f.p0, f.p1);
    const Vec3 m = (f.p1 - f.p0).cross(f.p2 - f.p0).normalized();
    return p - (p - f.p0).dot(m) * m;  // onto the face's plane (GJK placed p over the face)
  };
  if (fa.dim == 0) {
    a = fa.p0;
    b = point_to(a, fb);
    return true;
  }
  if (fb.dim == 0) {
    b = fb.p0;
    a = point_to(b, fa);
    return true;
  }
  if (fa.dim != 1 || fb.dim != 1) return false;
  // Two segments: unique unless parallel (Ericson, Real-Time Collision Detection 5.1.9).
  double s = 0.0, t = 0.0;
  if (!detail::segment_segment_parameters(fa.p0, fa.p1, fb.p0, fb.p1, s, t)) return false;
  a = fa.p0 + s * (fa.p1 - fa.p0);
  b = fb.p0 + t * (fb.p1 - fb.p0);
  return true;
}

// The exact witnesses a, b from the features of A and B facing each other across
// n_ab (A towards B, GJK's direction), once more from the witnesses' own direction
// where it differs; false when the witnesses are not unique.
bool refine(std::span<const Vec3> points_a, std::span<const Vec3> points_b, Vec3 n_ab, double tol,
            std::span<int> scratch_a, std::span<int> scratch_b, Vec3& a, Vec3& b) {
  for (int pass = 0; pass < 2; ++pass) {
    const Feature fa = find_feature(points_a, n_ab, tol, scratch_a);
    const Feature fb = find_feature(points_b, -n_ab, tol, scratch_b);
    if (!feature_witnesses(fa, fb, a, b)) return false;
    const Vec3 exact = (b - a).normalized();
    if (!exact.allFinite() || (exact - n_ab).norm() <= 1e-12) break;
    n_ab = exact;
  }
  return true;
}

}  // namespace

const char* to_string(JacobianStatus status) {
  switch (status) {
    case JacobianStatus::Defined: return "defined";
    case JacobianStatus::Penetration: return "penetration";
    case JacobianStatus::NotUnique: return "not_unique";
    case JacobianStatus::NotConverged: return "not_converged";
    case JacobianStatus::NotComputed: return "not_computed";
    case JacobianStatus::Kink: return "kink";
    case JacobianStatus::Unsupported: return "unsupported";
  }
  return "unknown";
}

std::string describe_error(const Model& model, const JacobianResult& result) {
  CycleResult c;
  c.error = result.error;
  c.error_input = result.error_input;
  return describe_error(model, c);
}

std::vector<std::string> configuration_names(const Model& model) {
  std::vector<std::string> names;
  for (const Input& input : model.inputs()) {
    if (input.kind == InputKind::OneDof) names.push_back(input.name);
    if (input.kind == InputKind::Planar)
      for (const char* c : {".x", ".y", ".theta"}) names.push_back(input.name + c);
    if (input.kind == InputKind::Floating)
      for (const char* c : {".x", ".y", ".z", ".roll", ".pitch", ".yaw"}) names.push_back(input.name + c);
  }
  return names;
}

JacobianWorkspace::JacobianWorkspace(const Model& model)
    : coordinates_(configuration_size(model)),
      X_root_frame_(model.frames().size(), Isometry::Identity()),
      rates_(model.joints().size()),
      caches_(model.pairs().size()),
      pairs_(model.pairs().size()),
      jacobian_(model.pairs().size() * configuration_size(model), kNaN),
      q_(configuration_size(model), 0.0) {
  for (const Joint& joint : model.joints())
    require(joint.kind != JointKind::Custom,
            "joint '" + joint.name + "': custom joint, its pose at a configuration is unknown");
  int offset = 0;
  for (const Input& input : model.inputs()) {
    input_offset_.push_back(offset);
    offset += input_size(input.kind);
  }
  std::size_t points = 0, largest = 1;
  body_offset_.push_back(0);
  for (const Body& body : model.bodies()) {
    require(!body.shape.points.empty(), "body '" + body.name + "': empty shape");
    points += body.shape.points.size();
    largest = std::max(largest, body.shape.points.size());
    body_offset_.push_back(points);
    // Centre of the points' box, radius to the farthest point plus the SSCH radius.
    Vec3 lo = body.shape.points[0], hi = lo;
    for (const Vec3& p : body.shape.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Vec3 c = 0.5 * (lo + hi);
    double r = 0.0;
    for (const Vec3& p : body.shape.points) r = std::max(r, (p - c).norm());
    center_body_.push_back(c);
    sphere_radius_.push_back(r + body.shape.radius);
  }
  p_root_.resize(points);
  posed_.assign(model.bodies().size(), -1);
  written_.resize(model.pairs().size());
  feature_a_.resize(largest);
  feature_b_.resize(largest);
  moves_.assign(jacobian_.size(), 0);
  const auto frames = model.frames();
  for (std::size_t p = 0; p < model.pairs().size(); ++p) {
    const BodyPair& pair = model.pairs()[p];
    for (const BodyIndex body : {pair.a, pair.b})
      for (FrameIndex f = model.body(body).frame; f != pair.frame; f = model.frame(f).parent) {
        const Joint& joint = model.joint(model.joint_below(f));
        if (joint.input < 0) continue;
        int coordinates[6];
        const int n = joint_coordinates(joint, model.input(joint.input).kind,
                                        input_offset_[static_cast<std::size_t>(joint.input)], coordinates);
        for (int k = 0; k < n; ++k) moves_[p * coordinates_ + static_cast<std::size_t>(coordinates[k])] = 1;
      }
  }
}

JacobianResult distance_jacobians(const Model& model, std::span<const double> q, JacobianWorkspace& jws,
                                  const JacobianOptions& options) {
  JacobianResult result;
  const auto inputs = model.inputs();
  const auto joints = model.joints();
  const auto frames = model.frames();
  const auto bodies = model.bodies();
  const auto model_pairs = model.pairs();
  // Only the rows the last call wrote differ from "not computed".
  for (std::size_t w = 0; w < jws.written_count_; ++w) {
    const auto p = static_cast<std::size_t>(jws.written_[w]);
    jws.pairs_[p] = PairJacobian{};
    std::fill_n(jws.jacobian_.begin() + static_cast<std::ptrdiff_t>(p * jws.coordinates_), jws.coordinates_, kNaN);
  }
  jws.written_count_ = 0;
  ++jws.call_;
  if (q.size() != jws.coordinates_ || (options.refined_in && options.refined_in->pairs().size() != model_pairs.size())) {
    result.error = StateError::WrongSize;
    return result;
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto c = q.subspan(static_cast<std::size_t>(jws.input_offset_[i]), static_cast<std::size_t>(input_size(inputs[i].kind)));
    if (!std::all_of(c.begin(), c.end(), [](double x) { return std::isfinite(x); })) {
      result.error = StateError::NonFinite;
      result.error_input = InputIndex(static_cast<int>(i));
      return result;
    }
  }

  // Frame poses and the joints' motion rates in the root frame. Frames are created
  // parent first, so each parent's pose is known when its child is reached.
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const int j = frames[f].parent_joint;
    const Joint& joint = joints[static_cast<std::size_t>(j)];
    const Isometry X_root_joint = jws.X_root_frame_[static_cast<std::size_t>(frames[f].parent)] * joint.X_parent_joint;
    const Mat3& R = X_root_joint.linear();
    const Vec3 o_root = X_root_joint.translation();
    JacobianWorkspace::JointMotionRates& rate = jws.rates_[static_cast<std::size_t>(j)];
    rate.count = 0;
    const auto rotation = [&](int coordinate, const Vec3& omega_root) {
      rate.coordinate[rate.count] = coordinate;
      rate.omega[rate.count] = omega_root;
      rate.v[rate.count] = -omega_root.cross(o_root);  // the axis passes through the joint origin
      ++rate.count;
    };
    const auto translation = [&](int coordinate, const Vec3& v_root) {
      rate.coordinate[rate.count] = coordinate;
      rate.omega[rate.count] = Vec3::Zero();
      rate.v[rate.count] = v_root;
      ++rate.count;
    };
    Isometry X_joint_child = Isometry::Identity();
    if (joint.input >= 0) {
      const Input& input = inputs[static_cast<std::size_t>(joint.input)];
      const int k = jws.input_offset_[static_cast<std::size_t>(joint.input)];
      const double* x = q.data() + k;
      const bool planar = input.kind == InputKind::Planar;
      int c[6];
      const int count = joint_coordinates(joint, input.kind, k, c);
      switch (joint.kind) {
        case JointKind::Revolute:
          X_joint_child = Eigen::AngleAxisd(joint.multiplier * x[0] + joint.offset, joint.axis);
          rotation(c[0], joint.multiplier * (R * joint.axis));
          break;
        case JointKind::Prismatic:
          X_joint_child = Eigen::Translation3d((joint.multiplier * x[0] + joint.offset) * joint.axis);
          translation(c[0], joint.multiplier * (R * joint.axis));
          break;
        case JointKind::Location:
          X_joint_child = Eigen::Translation3d(Vec3(x[0], x[1], planar ? 0.0 : x[2]));
          for (int a = 0; a < count; ++a) translation(c[a], R.col(a));
          break;
        case JointKind::Orientation: {
          // R(rpy) = Rz(yaw)·Ry(pitch)·Rx(roll): yaw turns about z, pitch about the
          // yawed y, roll about the yawed and pitched x.
          const double roll = planar ? 0.0 : x[3], pitch = planar ? 0.0 : x[4], yaw = planar ? x[2] : x[5];
          const Mat3 Rz = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
          const Mat3 Rzy = Rz * Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
          X_joint_child.linear() = rotation_rpy(Vec3(roll, pitch, yaw));
          if (planar) {
            rotation(c[0], R.col(2));
          } else {
            rotation(c[0], R * Rzy.col(0));
            rotation(c[1], R * Rz.col(1));
            rotation(c[2], R.col(2));
          }
          break;
        }
        default:  // fixed; vehicle joints sit at their braking start
          break;
      }
    }
    jws.X_root_frame_[f] = X_root_joint * X_joint_child;
  }

  // A body's points in the root frame, posed on its first pair of this call.
  const auto posed = [&](int body) {
    const auto b = static_cast<std::size_t>(body);
    Vec3* out = jws.p_root_.data() + jws.body_offset_[b];
    if (jws.posed_[b] != jws.call_) {
      const Isometry& X = jws.X_root_frame_[static_cast<std::size_t>(bodies[b].frame)];
      for (std::size_t k = 0; k < bodies[b].shape.points.size(); ++k) out[k] = X * bodies[b].shape.points[k];
      jws.posed_[b] = jws.call_;
    }
    return std::span<const Vec3>(out, bodies[b].shape.points.size());
  };

  const std::size_t coordinates = jws.coordinates_;
  for (std::size_t p = 0; p < model_pairs.size(); ++p) {
    const BodyPair& pair = model_pairs[p];
    PairJacobian& out = jws.pairs_[p];
    if (options.refined_in && !is_exact(options.refined_in->pairs()[p].distance.status)) {
      ++result.pairs_skipped;
      continue;
    }
    const Body& body_a = bodies[static_cast<std::size_t>(pair.a)];
    const Body& body_b = bodies[static_cast<std::size_t>(pair.b)];
    const Vec3 c_a = jws.X_root_frame_[static_cast<std::size_t>(body_a.frame)] * jws.center_body_[static_cast<std::size_t>(pair.a)];
    const Vec3 c_b = jws.X_root_frame_[static_cast<std::size_t>(body_b.frame)] * jws.center_body_[static_cast<std::size_t>(pair.b)];
    const double size = jws.sphere_radius_[static_cast<std::size_t>(pair.a)] + jws.sphere_radius_[static_cast<std::size_t>(pair.b)];
    if ((c_a - c_b).norm() - size > options.refine_below) {
      ++result.pairs_skipped;
      continue;
    }
    const std::span<const Vec3> points_a = posed(pair.a), points_b = posed(pair.b);
    jws.written_[jws.written_count_++] = static_cast<int>(p);
    const double radii = body_a.shape.radius + body_b.shape.radius;
    const double tol = options.feature_tolerance * (size + (c_a - c_b).norm());
    ++result.pairs_undefined;  // until the gradient below is set
    const DistanceResult d = ssch_distance({points_a, body_a.shape.radius}, {points_b, body_b.shape.radius},
                                           options.distance, &jws.caches_[p]);
    if (d.status == DistanceStatus::Overlap || !(d.core_distance > radii)) {
      out.status = JacobianStatus::Penetration;
      out.distance = 0.0;
      continue;
    }
    if (d.status != DistanceStatus::Converged) {
      out.status = JacobianStatus::NotConverged;
      out.distance = d.distance;
      continue;
    }
    Vec3 a = Vec3::Zero(), b = Vec3::Zero();
    const bool refined = refine(points_a, points_b, d.direction, tol, jws.feature_a_, jws.feature_b_, a, b);
    const double core = (a - b).norm();
    // The features' closest points must be GJK's distance apart. They are nearer when a
    // point was projected onto a face's plane outside the face (the face the tolerance
    // gathered is not where the hull is nearest): then no unique feature pair is known.
    if (!refined || !(std::abs(core - d.core_distance) <= 1e-9 * (1.0 + d.core_distance))) {
      out.status = JacobianStatus::NotUnique;
      out.distance = d.distance;
      out.n_root_ba = -d.direction;
      out.p_root_a = d.witness_a;
      out.p_root_b = d.witness_b;
      continue;
    }
    if (!(core > radii)) {
      out.status = JacobianStatus::Penetration;
      out.distance = 0.0;
      continue;
    }
    out.distance = core - radii;
    const Vec3 n = (a - b) / core;
    out.status = JacobianStatus::Defined;
    out.n_root_ba = n;
    out.p_root_a = a - body_a.shape.radius * n;
    out.p_root_b = b + body_b.shape.radius * n;
    --result.pairs_undefined;
    ++result.pairs_defined;

    // ∂d/∂q_k = n·(∂a/∂q_k − ∂b/∂q_k); a joint moves a point p by ω × p + v, and
    // n·(ω × p) = ω·(p × n). Joints from each body up to the common frame only.
    const std::span<double> row(jws.jacobian_.data() + p * coordinates, coordinates);
    std::fill(row.begin(), row.end(), 0.0);
    const auto add_path = [&](int frame, const Vec3& witness, double sign) {
      const Vec3 pxn = witness.cross(n);
      for (int f = frame; f != pair.frame; f = frames[static_cast<std::size_t>(f)].parent) {
        const JacobianWorkspace::JointMotionRates& rate =
            jws.rates_[static_cast<std::size_t>(frames[static_cast<std::size_t>(f)].parent_joint)];
        for (int k = 0; k < rate.count; ++k)
          row[static_cast<std::size_t>(rate.coordinate[k])] += sign * (rate.omega[k].dot(pxn) + rate.v[k].dot(n));
      }
    };
    add_path(body_a.frame, a, 1.0);
    add_path(body_b.frame, b, -1.0);
  }
  return result;
}

JacobianResult distance_jacobians(const Model& model, const State& state, JacobianWorkspace& jws,
                                  const JacobianOptions& options) {
  const auto inputs = model.inputs();
  if (state.inputs.size() != inputs.size()) {
    JacobianResult r;
    r.error = StateError::WrongSize;
    return r;
  }
  using M = InputState::Mode;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const InputState& s = state.inputs[i];
    double* x = jws.q_.data() + jws.input_offset_[i];
    if (inputs[i].kind == InputKind::OneDof) {
      x[0] = s.mode == M::PositionVelocity ? s.position : s.mode == M::Interval ? s.interval.mid() : 0.0;
      continue;
    }
    const bool pose = s.mode == M::Pose;
    const Vec3 t = pose ? s.xyz : Vec3::Zero(), rpy = pose ? s.rpy : Vec3::Zero();
    if (inputs[i].kind == InputKind::Planar) {
      x[0] = t.x(), x[1] = t.y(), x[2] = rpy.z();
    } else {
      for (int a = 0; a < 3; ++a) x[a] = t[a], x[3 + a] = rpy[a];
    }
  }
  return distance_jacobians(model, jws.q_, jws, options);
}

}  // namespace kinsweep
