#include "support/sampling.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace kinsweep::testing {

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Vec3 random_unit(Rng& rng) {
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

Vec3 in_ball(Rng& rng, double r) {
  const double rho = (rng() % 2) ? r : r * std::cbrt(uniform(rng, 0, 1));
  return rho * random_unit(rng);
}

Mat3 random_rotation(Rng& rng, double max_angle) {
  return Eigen::AngleAxisd(uniform(rng, 0, max_angle), random_unit(rng)).toRotationMatrix();
}

Isometry vehicle_pose(double s, double a, double phi) {
  const double half = 0.5 * a;
  const double sinc = std::abs(half) < 1e-12 ? 1.0 : std::sin(half) / half;
  Isometry X = Isometry::Identity();
  X.linear() = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
  X.translation() = Vec3(s * sinc * std::cos(phi + half), s * sinc * std::sin(phi + half), 0.0);
  return X;
}

Isometry sample_joint(Rng& rng, const Joint& j, const JointMotion& m) {
  Isometry X = Isometry::Identity();
  const auto pick = [&](const Interval& i) {
    return (rng() % 4 == 0) ? ((rng() % 2) ? i.lo : i.hi) : i.lo + uniform(rng, 0, 1) * i.width();
  };
  switch (j.kind) {
    case JointKind::Revolute:
    case JointKind::Custom:
      X.linear() = Eigen::AngleAxisd(pick(m.q), j.axis).toRotationMatrix();
      break;
    case JointKind::Prismatic:
      X.translation() = pick(m.q) * j.axis;
      break;
    case JointKind::Location:
      X.translation() = m.translation + in_ball(rng, m.position_error);
      break;
    case JointKind::Orientation: {
      const double angle = (rng() % 2) ? m.angle_error : uniform(rng, 0, m.angle_error);
      X.linear() = Eigen::AngleAxisd(angle, random_unit(rng)).toRotationMatrix() * m.rotation;
      break;
    }
    case JointKind::Vehicle: {
      // λ in the part of the arcs (the whole arc by default), an end a quarter of the time.
      const Interval& f = m.fraction;
      const double lambda = (rng() % 4 == 0) ? ((rng() % 2) ? f.hi : f.lo) : f.lo + uniform(rng, 0, 1) * f.width();
      // Only the omnidirectional operations read phi; the others travel along x.
      const bool omni = j.op && j.op->name().find("omni") != std::string::npos;
      X = vehicle_pose(lambda * pick(m.s), lambda * pick(m.alpha), omni ? pick(m.phi) : 0.0);
      break;
    }
    case JointKind::Fixed:
      break;
  }
  return X;
}

Vec3 sample_body_point(Rng& rng, const Ssch& shape) {
  std::vector<double> w(shape.points.size());
  double sum = 0;
  const std::size_t vertex = rng() % shape.points.size();
  const bool at_vertex = rng() % 2;
  for (std::size_t k = 0; k < w.size(); ++k) {
    w[k] = at_vertex ? (k == vertex ? 1.0 : 0.0) : -std::log(uniform(rng, 1e-12, 1));
    sum += w[k];
  }
  Vec3 p = Vec3::Zero();
  for (std::size_t k = 0; k < w.size(); ++k) p += (w[k] / sum) * shape.points[k];
  return p + in_ball(rng, shape.radius);
}

Vec3 forward(const Model& model, std::span<const FrameIndex> path, int level, std::span<const Isometry> joint_samples,
             const Vec3& p) {
  Vec3 x = p;
  for (int l = 0; l < level; ++l) {
    const int j = model.frames()[path[l]].parent_joint;
    x = model.joints()[j].X_parent_joint * (joint_samples[j] * x);
  }
  return x;
}

}  // namespace kinsweep::testing
