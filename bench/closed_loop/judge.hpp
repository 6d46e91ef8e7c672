// The closed loop's judge of contact (closed_loop.cpp): exact distances on the true
// collision geometry, on MuJoCo's kinematics, independent of kinsweep. MuJoCo's own
// collision where its distances are exact; closed forms and a certified GJK bound of its
// own where MuJoCo 2.2.2's are not (box-box, cylinders). Checked against closed forms
// before the episodes (self_check).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

namespace kinsweep_bench {

constexpr double kJudgeMarginM = 0.5;  // the judge's distances above this are reported as this [m]
constexpr double kJudgeInf = std::numeric_limits<double>::infinity();

// An input or self-check failure: the program's exit 2.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "kinsweep_closed_loop: %s\n", what.c_str());
  std::exit(2);
}

// The distance between two points given as MuJoCo's 3-arrays.
inline double distance3(const double a[3], const double b[3]) {
  return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2));
}

struct Clearance {
  double environment = kJudgeMarginM;  ///< nearest robot geom to a world geom [m]
  double self = kJudgeMarginM;         ///< nearest pair of robot geoms [m]
  double min() const { return std::min(environment, self); }
};

class Judge {
 public:
  Judge(const mjModel* sim, double margin) : m_(mj_copyModel(nullptr, sim)), d_(mj_makeData(m_)), margin_(margin) {
    m_->opt.disableflags &= ~mjDSBL_CONTACT;
    for (int g = 0; g < m_->ngeom; ++g) m_->geom_margin[g] = margin;
    // The environment: the world body and the static bodies that carry no moving part (the
    // URDF's room links); the Panda's base link is welded to the world but is the robot's.
    env_body_.assign(static_cast<std::size_t>(m_->nbody), 0);
    std::vector<char> moves_below(static_cast<std::size_t>(m_->nbody), 0);
    for (int b = m_->nbody - 1; b > 0; --b) {  // children come after their parents
      if (m_->body_jntnum[b] > 0) moves_below[static_cast<std::size_t>(b)] = 1;
      if (moves_below[static_cast<std::size_t>(b)]) moves_below[static_cast<std::size_t>(m_->body_parentid[b])] = 1;
    }
    for (int b = 0; b < m_->nbody; ++b)
      env_body_[static_cast<std::size_t>(b)] = b == 0 || (m_->body_weldid[b] == 0 && !moves_below[static_cast<std::size_t>(b)]);
    // MuJoCo 2.2.2's distances are exact for pairs of capsules, spheres and boxes with at
    // most one box; box-box and anything with a cylinder go through routines whose margin
    // distances are not (the self-check measures them: off by decimetres, both ways).
    // A scene with such a pair gets the judge's own distances on MuJoCo's kinematics.
    auto analytic = [&](int t1, int t2) {
      if (t1 > t2) std::swap(t1, t2);
      const bool round1 = t1 == mjGEOM_SPHERE || t1 == mjGEOM_CAPSULE;
      const bool round2 = t2 == mjGEOM_SPHERE || t2 == mjGEOM_CAPSULE;
      return (round1 && round2) || (round1 && t2 == mjGEOM_BOX);
    };
    for (int g1 = 0; g1 < m_->ngeom; ++g1)
      for (int g2 = g1 + 1; g2 < m_->ngeom; ++g2)
        if (candidate(g1, g2)) {
          pairs_.push_back({g1, g2});
          own_ = own_ || !analytic(m_->geom_type[g1], m_->geom_type[g2]);
        }
    // Each geom's bounding radius about its centre, to skip far pairs.
    for (int g = 0; g < m_->ngeom; ++g) {
      const double* sz = m_->geom_size + 3 * g;
      double r = 0.0;
      switch (m_->geom_type[g]) {
        case mjGEOM_BOX: r = std::sqrt(sz[0] * sz[0] + sz[1] * sz[1] + sz[2] * sz[2]); break;
        case mjGEOM_SPHERE: r = sz[0]; break;
        case mjGEOM_CAPSULE: r = sz[0] + sz[1]; break;
        case mjGEOM_CYLINDER: r = std::hypot(sz[0], sz[1]); break;
        default: r = kJudgeInf;
      }
      bound_.push_back(r);
    }
  }
  /// The judge's own distances (not MuJoCo's collision) on this scene.
  bool own_distances() const { return own_; }
  ~Judge() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  Judge(const Judge&) = delete;
  Judge& operator=(const Judge&) = delete;

  Clearance operator()(const double* qpos) {
    std::memcpy(d_->qpos, qpos, sizeof(double) * m_->nq);
    if (own_) {
      mj_kinematics(m_, d_);
      Clearance c{margin_, margin_};
      for (const auto& [g1, g2] : pairs_) {
        const double* c1 = d_->geom_xpos + 3 * g1;
        const double* c2 = d_->geom_xpos + 3 * g2;
        const double centres = distance3(c1, c2);
        if (centres - bound_[g1] - bound_[g2] >= margin_) continue;
        const double dist = distance(g1, g2);
        if (dist >= margin_) continue;
        const bool world = env_body_[static_cast<std::size_t>(m_->geom_bodyid[g1])] ||
                           env_body_[static_cast<std::size_t>(m_->geom_bodyid[g2])];
        double& slot = world ? c.environment : c.self;
        slot = std::min(slot, dist);
      }
      return c;
    }
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    mj_collision(m_, d_);
    if (d_->ncon >= m_->nconmax) fail("the judge's contact list is full");
    Clearance c{margin_, margin_};
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& k = d_->contact[i];
      const bool world = env_body_[static_cast<std::size_t>(m_->geom_bodyid[k.geom1])] ||
                         env_body_[static_cast<std::size_t>(m_->geom_bodyid[k.geom2])];
      double& slot = world ? c.environment : c.self;
      slot = std::min(slot, k.dist);
    }
    return c;
  }

  struct Check {
    int pairs = 0;        ///< candidate pairs compared, nearer than the margin and apart
    int missed = 0;       ///< of them, left out by mj_collision
    double worst = 0.0;   ///< largest |MuJoCo's distance - the closed form| [m]
    // With own distances: MuJoCo's against them (for the record), and how tightly the
    // judge's distances are certified.
    double certified = 0.0;  ///< widest interval [separating plane, two points] holding the judge's distance [m]
  };
  /// The judge against closed forms on this scene at the given postures: every candidate
  /// pair with a capsule or a sphere, its distance from the capsule's segment by a
  /// golden-section search along it (the distance from a point to a convex set is convex)
  /// or from the sphere's centre. With own distances (below) every pair's distance is also
  /// bracketed by GJK, whose interval must hold the judge's.
  /// The link pairs the judge compares ("world" for the scene), sorted by name.
  std::set<std::pair<std::string, std::string>> link_pairs() const {
    std::set<std::pair<std::string, std::string>> out;
    for (int g1 = 0; g1 < m_->ngeom; ++g1)
      for (int g2 = g1 + 1; g2 < m_->ngeom; ++g2)
        if (candidate(g1, g2)) {
          std::string a = mj_id2name(m_, mjOBJ_BODY, m_->geom_bodyid[g1]);
          std::string b = mj_id2name(m_, mjOBJ_BODY, m_->geom_bodyid[g2]);
          out.insert(std::minmax(a, b));
        }
    return out;
  }

  Check self_check(const std::vector<std::vector<double>>& qpos) {
    Check out;
    std::vector<double> best(static_cast<std::size_t>(m_->ngeom * m_->ngeom));
    for (const auto& q : qpos) {
      (*this)(q.data());
      if (own_) {
        mj_kinematics(m_, d_);
        mj_comPos(m_, d_);
        mj_collision(m_, d_);
      }
      std::fill(best.begin(), best.end(), kJudgeInf);
      for (int i = 0; i < d_->ncon; ++i) {
        const mjContact& k = d_->contact[i];
        const int a = std::min(k.geom1, k.geom2), b = std::max(k.geom1, k.geom2);
        best[a * m_->ngeom + b] = std::min(best[a * m_->ngeom + b], static_cast<double>(k.dist));
      }
      for (int g1 = 0; g1 < m_->ngeom; ++g1)
        for (int g2 = g1 + 1; g2 < m_->ngeom; ++g2) {
          if (!candidate(g1, g2)) continue;
          const double ref = own_ ? distance(g1, g2) : reference(g1, g2);
          if (!(ref > 1e-4 && ref < margin_ - 1e-3)) continue;  // penetration depth is not a distance
          ++out.pairs;
          if (own_) {
            // The judge's distance against the interval that two points of the geoms and a
            // plane between them certify (the same for pairs without a closed form).
            const auto [lower, upper] = bounds(g1, g2);
            out.certified = std::max(out.certified, std::max(upper, ref) - std::min(lower, ref));
          }
          const double got = best[g1 * m_->ngeom + g2];
          if (!std::isfinite(got)) ++out.missed;
          else out.worst = std::max(out.worst, std::abs(got - ref));
        }
    }
    return out;
  }

 private:
  bool candidate(int g1, int g2) const {
    const int b1 = m_->geom_bodyid[g1], b2 = m_->geom_bodyid[g2];
    if (b1 == b2 || m_->body_weldid[b1] == m_->body_weldid[b2]) return false;
    for (int e = 0; e < m_->nexclude; ++e) {
      const int sig = m_->exclude_signature[e];
      if (sig == ((std::min(b1, b2) + 1) << 16) + std::max(b1, b2) + 1) return false;
    }
    return true;
  }
  // Centre, axis and half-length of a capsule geom in the world.
  void segment(int g, double p0[3], double p1[3]) const {
    const double* c = d_->geom_xpos + 3 * g;
    const double* R = d_->geom_xmat + 9 * g;
    const double h = m_->geom_size[3 * g + 1];
    for (int i = 0; i < 3; ++i) {
      p0[i] = c[i] - h * R[3 * i + 2];
      p1[i] = c[i] + h * R[3 * i + 2];
    }
  }
  double point_to(int g, const double p[3]) const {
    if (m_->geom_type[g] == mjGEOM_BOX) {
      const double* c = d_->geom_xpos + 3 * g;
      const double* R = d_->geom_xmat + 9 * g;
      double s = 0.0;
      for (int j = 0; j < 3; ++j) {
        double p_box = 0.0;
        for (int i = 0; i < 3; ++i) p_box += R[3 * i + j] * (p[i] - c[i]);
        const double out = std::max(0.0, std::abs(p_box) - m_->geom_size[3 * g + j]);
        s += out * out;
      }
      return std::sqrt(s);
    }
    if (m_->geom_type[g] == mjGEOM_SPHERE) {
      const double* c = d_->geom_xpos + 3 * g;
      return distance3(p, c) -
             m_->geom_size[3 * g];
    }
    if (m_->geom_type[g] == mjGEOM_CYLINDER) {
      double q[3];
      project(g, p, q);
      return distance3(p, q);
    }
    double a[3], b[3];
    segment(g, a, b);
    double ab2 = 0.0, t = 0.0;
    for (int i = 0; i < 3; ++i) {
      ab2 += (b[i] - a[i]) * (b[i] - a[i]);
      t += (p[i] - a[i]) * (b[i] - a[i]);
    }
    t = ab2 > 0.0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
    double s = 0.0;
    for (int i = 0; i < 3; ++i) s += std::pow(p[i] - (a[i] + t * (b[i] - a[i])), 2);
    return std::sqrt(s) - m_->geom_size[3 * g];
  }
  // The point of geom g nearest to p (p itself inside), in the world.
  void project(int g, const double p[3], double out[3]) const {
    const double* c = d_->geom_xpos + 3 * g;
    const double* R = d_->geom_xmat + 9 * g;
    const double* size = m_->geom_size + 3 * g;
    double l[3];  // p in the geom's frame
    for (int j = 0; j < 3; ++j) l[j] = R[j] * (p[0] - c[0]) + R[3 + j] * (p[1] - c[1]) + R[6 + j] * (p[2] - c[2]);
    switch (m_->geom_type[g]) {
      case mjGEOM_BOX:
        for (int j = 0; j < 3; ++j) l[j] = std::clamp(l[j], -size[j], size[j]);
        break;
      case mjGEOM_SPHERE: {
        const double n = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
        if (n > size[0])
          for (double& x : l) x *= size[0] / n;
        break;
      }
      case mjGEOM_CAPSULE: {
        const double z = std::clamp(l[2], -size[1], size[1]);
        const double n = std::sqrt(l[0] * l[0] + l[1] * l[1] + (l[2] - z) * (l[2] - z));
        if (n > size[0]) {
          l[0] *= size[0] / n;
          l[1] *= size[0] / n;
          l[2] = z + (l[2] - z) * size[0] / n;
        }
        break;
      }
      case mjGEOM_CYLINDER: {
        const double n = std::hypot(l[0], l[1]);
        if (n > size[0]) {
          l[0] *= size[0] / n;
          l[1] *= size[0] / n;
        }
        l[2] = std::clamp(l[2], -size[1], size[1]);
        break;
      }
      default:
        fail("the judge's self-check knows boxes, spheres, capsules and cylinders only");
    }
    for (int i = 0; i < 3; ++i) out[i] = c[i] + R[3 * i] * l[0] + R[3 * i + 1] * l[1] + R[3 * i + 2] * l[2];
  }
  // max over the geom of n . x (n a unit vector), in the world.
  double support(int g, const double n[3]) const {
    const double* c = d_->geom_xpos + 3 * g;
    const double* R = d_->geom_xmat + 9 * g;
    const double* size = m_->geom_size + 3 * g;
    const double cn = c[0] * n[0] + c[1] * n[1] + c[2] * n[2];
    double axis[3];  // n in the geom's frame
    for (int j = 0; j < 3; ++j) axis[j] = R[j] * n[0] + R[3 + j] * n[1] + R[6 + j] * n[2];
    switch (m_->geom_type[g]) {
      case mjGEOM_BOX: return cn + size[0] * std::abs(axis[0]) + size[1] * std::abs(axis[1]) + size[2] * std::abs(axis[2]);
      case mjGEOM_SPHERE: return cn + size[0];
      case mjGEOM_CAPSULE: return cn + size[1] * std::abs(axis[2]) + size[0];
      case mjGEOM_CYLINDER: return cn + size[1] * std::abs(axis[2]) + size[0] * std::hypot(axis[0], axis[1]);
      default: fail("the judge knows boxes, spheres, capsules and cylinders only");
    }
  }
  // The point of the geom farthest along d (d != 0), in the world.
  void support_point(int g, const double d[3], double out[3]) const {
    const double* c = d_->geom_xpos + 3 * g;
    const double* R = d_->geom_xmat + 9 * g;
    const double* size = m_->geom_size + 3 * g;
    double l[3];  // d in the geom's frame
    for (int j = 0; j < 3; ++j) l[j] = R[j] * d[0] + R[3 + j] * d[1] + R[6 + j] * d[2];
    double x[3] = {0.0, 0.0, 0.0};  // the point in the geom's frame
    const double n = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    switch (m_->geom_type[g]) {
      case mjGEOM_BOX:
        for (int j = 0; j < 3; ++j) x[j] = l[j] >= 0.0 ? size[j] : -size[j];
        break;
      case mjGEOM_SPHERE:
        for (int j = 0; j < 3; ++j) x[j] = size[0] * l[j] / n;
        break;
      case mjGEOM_CAPSULE:
        for (int j = 0; j < 3; ++j) x[j] = size[0] * l[j] / n;
        x[2] += l[2] >= 0.0 ? size[1] : -size[1];
        break;
      case mjGEOM_CYLINDER: {
        const double radial = std::hypot(l[0], l[1]);
        if (radial > 0.0) {
          x[0] = size[0] * l[0] / radial;
          x[1] = size[0] * l[1] / radial;
        }
        x[2] = l[2] >= 0.0 ? size[1] : -size[1];
        break;
      }
      default:
        fail("the judge knows boxes, spheres, capsules and cylinders only");
    }
    for (int i = 0; i < 3; ++i) out[i] = c[i] + R[3 * i] * x[0] + R[3 * i + 1] * x[1] + R[3 * i + 2] * x[2];
  }
  // The point of the hull of the simplex nearest the origin; the simplex shrinks to the
  // points that span it. Every subset's affine minimum is tried: the nearest one with
  // positive weights is the hull's (at most 15 subsets of 4 points).
  static void nearest_on_simplex(std::vector<std::array<double, 3>>& w, double v[3]) {
    const int k = static_cast<int>(w.size());
    double best = kJudgeInf;
    int best_mask = 0;
    double best_v[3] = {0.0, 0.0, 0.0};
    for (int mask = 1; mask < (1 << k); ++mask) {
      int idx[4] = {0, 0, 0, 0}, m = 0;
      for (int i = 0; i < k; ++i)
        if (mask & (1 << i)) idx[m++] = i;
      // x = y0 + sum mu_j (y_j - y0): the Gram system G mu = -E^T y0.
      const auto& y0 = w[static_cast<std::size_t>(idx[0])];
      double E[3][3], G[3][3], rhs[3], mu[3] = {0.0, 0.0, 0.0};
      for (int j = 1; j < m; ++j)
        for (int i = 0; i < 3; ++i) E[j - 1][i] = w[static_cast<std::size_t>(idx[j])][i] - y0[i];
      const int r = m - 1;
      for (int a = 0; a < r; ++a) {
        rhs[a] = -(E[a][0] * y0[0] + E[a][1] * y0[1] + E[a][2] * y0[2]);
        for (int b = 0; b < r; ++b) G[a][b] = E[a][0] * E[b][0] + E[a][1] * E[b][1] + E[a][2] * E[b][2];
      }
      bool ok = true;
      for (int col = 0; col < r && ok; ++col) {  // Gaussian elimination with partial pivoting
        int piv = col;
        for (int row = col + 1; row < r; ++row)
          if (std::abs(G[row][col]) > std::abs(G[piv][col])) piv = row;
        if (std::abs(G[piv][col]) < 1e-20) {
          ok = false;
          break;
        }
        std::swap(G[piv], G[col]);
        std::swap(rhs[piv], rhs[col]);
        for (int row = col + 1; row < r; ++row) {
          const double f = G[row][col] / G[col][col];
          for (int c2 = col; c2 < r; ++c2) G[row][c2] -= f * G[col][c2];
          rhs[row] -= f * rhs[col];
        }
      }
      if (!ok) continue;
      for (int row = r - 1; row >= 0; --row) {
        double acc = rhs[row];
        for (int c2 = row + 1; c2 < r; ++c2) acc -= G[row][c2] * mu[c2];
        mu[row] = acc / G[row][row];
      }
      double mu0 = 1.0;
      for (int j = 0; j < r; ++j) mu0 -= mu[j];
      if (mu0 < -1e-12) continue;
      bool inside = true;
      for (int j = 0; j < r; ++j) inside = inside && mu[j] >= -1e-12;
      if (!inside) continue;
      double x[3] = {y0[0], y0[1], y0[2]};
      for (int j = 0; j < r; ++j)
        for (int i = 0; i < 3; ++i) x[i] += mu[j] * E[j][i];
      const double norm = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
      if (norm < best) {
        best = norm;
        best_mask = mask;
        std::copy(x, x + 3, best_v);
      }
    }
    std::vector<std::array<double, 3>> kept;
    for (int i = 0; i < k; ++i)
      if (best_mask & (1 << i)) kept.push_back(w[static_cast<std::size_t>(i)]);
    w.swap(kept);
    std::copy(best_v, best_v + 3, v);
  }
  // Bounds on the distance of two convex geoms by GJK on their support points: v, the point
  // of the Minkowski difference nearest the origin found so far, gives the upper bound
  // |v|; the plane normal to v through the difference's support point w the lower bound
  // v.w / |v| (every point x of the difference has v.x >= v.w). Intersecting geoms (or
  // nearer than 0.1 um) get a negative lower bound: contact.
  std::pair<double, double> bounds(int g1, int g2) const {
    double v[3];
    for (int i = 0; i < 3; ++i) v[i] = d_->geom_xpos[3 * g1 + i] - d_->geom_xpos[3 * g2 + i];
    if (v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0) v[0] = 1e-9;
    std::vector<std::array<double, 3>> simplex;
    double lower = -kJudgeInf, upper = kJudgeInf;
    for (int it = 0; it < 200; ++it) {
      const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      upper = std::min(upper, len);
      if (len < 1e-7) return {std::min(lower, -1e-9), upper};
      const double minus_v[3] = {-v[0], -v[1], -v[2]};
      double a[3], b[3];
      support_point(g1, minus_v, a);
      support_point(g2, v, b);
      const std::array<double, 3> w = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
      lower = std::max(lower, (v[0] * w[0] + v[1] * w[1] + v[2] * w[2]) / len);
      if (upper - lower < 1e-10) break;
      simplex.push_back(w);
      nearest_on_simplex(simplex, v);
      if (simplex.size() == 4) return {std::min(lower, -1e-9), upper};  // the origin is inside
    }
    return {lower, upper};
  }
  // The judge's distance of a candidate pair: closed forms where a capsule or a sphere is
  // in it (its core is a segment or a point), else the certified lower bound above.
  double distance(int g1, int g2) const {
    const int t1 = m_->geom_type[g1], t2 = m_->geom_type[g2];
    if (t1 == mjGEOM_CAPSULE || t2 == mjGEOM_CAPSULE || t1 == mjGEOM_SPHERE || t2 == mjGEOM_SPHERE)
      return reference(g1, g2);
    return bounds(g1, g2).first;
  }
  double reference(int g1, int g2) const {
    if (m_->geom_type[g1] != mjGEOM_CAPSULE) std::swap(g1, g2);
    if (m_->geom_type[g1] != mjGEOM_CAPSULE) {
      if (m_->geom_type[g1] != mjGEOM_SPHERE) std::swap(g1, g2);
      if (m_->geom_type[g1] != mjGEOM_SPHERE) return bounds(g1, g2).first;
      return point_to(g2, d_->geom_xpos + 3 * g1) - m_->geom_size[3 * g1];
    }
    double a[3], b[3];
    segment(g1, a, b);
    auto f = [&](double t) {
      const double p[3] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
      return point_to(g2, p);
    };
    double lo = 0.0, hi = 1.0;
    const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 80; ++it) {
      const double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
      (f(x1) < f(x2) ? hi : lo) = f(x1) < f(x2) ? x2 : x1;
    }
    return std::min({f(0.0), f(1.0), f((lo + hi) / 2)}) - m_->geom_size[3 * g1];
  }

  mjModel* m_;
  mjData* d_;
  double margin_;
  std::vector<char> env_body_;
  bool own_ = false;
  std::vector<std::pair<int, int>> pairs_;  // the candidate geom pairs
  std::vector<double> bound_;
};

}  // namespace kinsweep_bench
