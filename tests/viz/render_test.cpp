// draw_meshes and render_synthetic: pixels where the camera model puts them (with distortion),
// painter's order, exact alpha blending, seamless translucent meshes, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/viz/render.hpp"
#include "kinsweep/viz/scene.hpp"
#include "support/scratch.hpp"

namespace kinsweep::viz {
namespace {

Intrinsics camera(bool distorted) {
  Intrinsics in;
  in.fx = 500;
  in.fy = 480;
  in.cx = 319.5;
  in.cy = 239.5;
  in.width = 640;
  in.height = 480;
  if (distorted) in.distortion = {-0.25, 0.06, 0.001, -0.002, 0.0};
  return in;
}

/// The pixel of a camera-frame point, written out from OpenCV's model (k1 k2 p1 p2 k3).
Eigen::Vector2d expected_pixel(const Intrinsics& in, const Vec3& p_camera) {
  const double x = p_camera.x() / p_camera.z(), y = p_camera.y() / p_camera.z();
  const auto& d = in.distortion;
  const double r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {in.fx * xd + in.cx, in.fy * yd + in.cy};
}

/// A square of half-size h centred at c, in the plane z = c.z of the camera frame, facing
/// the camera (outside towards -z), as a grid of n x n quads.
TriangleMesh square_camera(const Vec3& c, double h, int n = 1) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.vertices.emplace_back(c.x() - h + 2 * h * i / n, c.y() - h + 2 * h * j / n, c.z());
      m.normals.push_back(-Vec3::UnitZ());
    }
  const auto at = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // Counter-clockwise seen from -z (x right, y down seen from the camera: clockwise in x, y).
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  return m;
}

NamedMesh named(TriangleMesh mesh, std::array<float, 4> rgba) { return {"m", std::move(mesh), rgba}; }

/// Flat colour: no Lambert term, so a pixel is exactly the blend of the mesh colour.
DrawOptions flat() {
  DrawOptions o;
  o.ambient = 1.0;
  return o;
}

/// Centroid of the pixels that differ from black.
Eigen::Vector2d centroid(const cv::Mat& image) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      if (image.at<cv::Vec3b>(y, x) != cv::Vec3b(0, 0, 0)) {
        sx += x;
        sy += y;
        ++n;
      }
  return n > 0 ? Eigen::Vector2d(sx / n, sy / n) : Eigen::Vector2d(NAN, NAN);
}

cv::Mat black(const Intrinsics& in) { return cv::Mat(in.height, in.width, CV_8UC3, cv::Scalar(0, 0, 0)); }

TEST(DrawMeshes, KnownPointsLandOnTheirPixelsWithDistortion) {
  // A camera away from the root, looking along a tilted axis.
  Isometry X_camera_root = Isometry::Identity();
  X_camera_root.linear() = Eigen::AngleAxisd(0.3, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
  X_camera_root.translation() = Vec3(0.2, -0.1, 0.4);
  int checked = 0;
  for (const bool distorted : {false, true}) {
    const Intrinsics in = camera(distorted);
    for (const Vec3& p_camera : {Vec3(0, 0, 2), Vec3(0.3, -0.2, 2.0), Vec3(-0.9, 0.6, 1.5), Vec3(0.8, 0.55, 1.4)}) {
      // A small square around the point, expressed in the root frame.
      const TriangleMesh sq = transformed(X_camera_root.inverse(), square_camera(p_camera, 0.015, 4));
      const NamedMesh mesh = named(sq, {1, 1, 1, 1});
      cv::Mat image = black(in);
      draw_meshes(image, in, X_camera_root, std::span(&mesh, 1), flat());
      const Eigen::Vector2d want = expected_pixel(in, p_camera);
      EXPECT_LT((centroid(image) - want).norm(), 0.35) << "distorted " << distorted << " at " << p_camera.transpose();
      ++checked;
    }
  }
  // The off-axis points move by many pixels under this distortion: the test is not vacuous.
  const Vec3 p(-0.9, 0.6, 1.5);
  EXPECT_GT((expected_pixel(camera(true), p) - expected_pixel(camera(false), p)).norm(), 20.0);
  EXPECT_EQ(checked, 8);
}

TEST(DrawMeshes, LongEdgesFollowTheLensCurve) {
  // A thin horizontal bar across the whole view near the top: under barrel distortion its
  // image is a curve; with subdivision every covered pixel lies within a pixel of that curve.
  const Intrinsics in = camera(true);
  const double y = -0.45, z = 1.0;
  TriangleMesh bar;
  bar.vertices = {{-1.1, y - 0.004, z}, {1.1, y - 0.004, z}, {1.1, y + 0.004, z}, {-1.1, y + 0.004, z}};
  bar.normals.assign(4, -Vec3::UnitZ());
  bar.triangles = {{0, 3, 2}, {0, 2, 1}};
  const NamedMesh mesh = named(bar, {1, 1, 1, 1});
  cv::Mat image = black(in);
  draw_meshes(image, in, Isometry::Identity(), std::span(&mesh, 1), flat());
  int columns = 0;
  double worst = 0;
  for (int u = 0; u < in.width; u += 8) {
    double sy = 0, n = 0;
    for (int v = 0; v < in.height; ++v)
      if (image.at<cv::Vec3b>(v, u)[0] != 0) {
        sy += v;
        ++n;
      }
    if (n == 0) continue;
    // Where the lens puts the bar's centre line at this column: scan x for the matching u.
    double best_v = NAN, best_du = 1e9;
    for (double x = -1.1; x <= 1.1; x += 1e-4) {
      const Eigen::Vector2d px = expected_pixel(in, Vec3(x, y, z));
      if (std::abs(px.x() - u) < best_du) {
        best_du = std::abs(px.x() - u);
        best_v = px.y();
      }
    }
    worst = std::max(worst, std::abs(sy / n - best_v));
    ++columns;
  }
  EXPECT_GT(columns, 60);
  EXPECT_LT(worst, 1.0);
  // The curve sags by far more than that between centre and border (not vacuous).
  EXPECT_GT(std::abs(expected_pixel(in, Vec3(0, y, z)).y() - expected_pixel(in, Vec3(0.6, y, z)).y()), 10.0);
}

TEST(DrawMeshes, PainterOrderDrawsTheNearerMeshOnTop) {
  const Intrinsics in = camera(false);
  const NamedMesh near = named(square_camera({0, 0, 1.0}, 0.1), {1, 0, 0, 1});
  const NamedMesh far = named(square_camera({0.1, 0, 2.0}, 0.3), {0, 0, 1, 1});
  for (const bool near_first : {true, false}) {
    const std::vector<NamedMesh> meshes = near_first ? std::vector{near, far} : std::vector{far, near};
    cv::Mat image = black(in);
    draw_meshes(image, in, Isometry::Identity(), meshes, flat());
    EXPECT_EQ(image.at<cv::Vec3b>(240, 320), cv::Vec3b(0, 0, 255)) << "near first " << near_first;  // red (BGR)
    EXPECT_EQ(image.at<cv::Vec3b>(240, 400), cv::Vec3b(255, 0, 0)) << "near first " << near_first;  // blue beside it
  }
}

TEST(DrawMeshes, TranslucencyBlendsExactlyFarToNear) {
  const Intrinsics in = camera(false);
  // Grey background, a far red square at alpha 0.5 and a near green one at alpha 0.25.
  cv::Mat image(in.height, in.width, CV_8UC3, cv::Scalar(100, 100, 100));
  const std::vector<NamedMesh> meshes{named(square_camera({0, 0, 1.0}, 0.1), {0, 1, 0, 0.25f}),
                                      named(square_camera({0, 0, 2.0}, 0.6), {1, 0, 0, 0.5f})};
  draw_meshes(image, in, Isometry::Identity(), meshes, flat());
  // Far square alone: red channel 0.5·255 + 0.5·100, others 0.5·100.
  EXPECT_EQ(image.at<cv::Vec3b>(240, 450), cv::Vec3b(50, 50, 178));
  // Both: green over (red over grey).
  const auto blend = [](double src, double dst, double a) { return static_cast<int>(std::lround(a * src + (1 - a) * dst)); };
  const cv::Vec3b both = image.at<cv::Vec3b>(240, 320);
  EXPECT_EQ(both[0], blend(0, 50, 0.25));
  EXPECT_EQ(both[1], blend(255, 50, 0.25));
  EXPECT_EQ(both[2], blend(0, 178, 0.25));
  EXPECT_EQ(image.at<cv::Vec3b>(10, 10), cv::Vec3b(100, 100, 100));  // untouched outside
}

TEST(DrawMeshes, TranslucentMeshesHaveNoSeams) {
  // Many triangles sharing edges, translucent: every covered pixel is blended exactly once.
  for (const bool distorted : {false, true}) {
    const Intrinsics in = camera(distorted);
    const NamedMesh grid = named(square_camera({0.05, -0.03, 1.3}, 0.55, 13), {1, 1, 1, 0.5f});
    cv::Mat image = black(in);
    draw_meshes(image, in, Isometry::Identity(), std::span(&grid, 1), flat());
    int covered = 0, other = 0;
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) {
        const cv::Vec3b v = image.at<cv::Vec3b>(y, x);
        if (v == cv::Vec3b(128, 128, 128)) ++covered;
        else if (v != cv::Vec3b(0, 0, 0)) ++other;
      }
    EXPECT_GT(covered, 50000) << "distorted " << distorted;
    EXPECT_EQ(other, 0) << "distorted " << distorted;
    // No cracks: the pixel at the projected centre of the grid is covered.
    const Eigen::Vector2d c = expected_pixel(in, {0.05, -0.03, 1.3});
    EXPECT_EQ(image.at<cv::Vec3b>(static_cast<int>(std::lround(c.y())), static_cast<int>(std::lround(c.x()))),
              cv::Vec3b(128, 128, 128));
  }
}

TEST(DrawMeshes, CullsBackFacesAndClipsAtTheNearPlane) {
  const Intrinsics in = camera(false);
  // Facing away (triangles reversed): culled unless culling is off.
  TriangleMesh away = square_camera({0, 0, 1.0}, 0.1);
  for (auto& t : away.triangles) std::swap(t[1], t[2]);
  const NamedMesh back = named(away, {1, 1, 1, 1});
  cv::Mat image = black(in);
  draw_meshes(image, in, Isometry::Identity(), std::span(&back, 1), flat());
  EXPECT_EQ(cv::countNonZero(image.reshape(1)), 0);
  DrawOptions both = flat();
  both.cull_back_faces = false;
  draw_meshes(image, in, Isometry::Identity(), std::span(&back, 1), both);
  EXPECT_GT(cv::countNonZero(image.reshape(1)), 1000);

  // Behind the camera: nothing. Reaching from behind to the front: only the front part.
  image.setTo(0);
  const NamedMesh behind = named(square_camera({0, 0, -1.0}, 0.5), {1, 1, 1, 1});
  draw_meshes(image, in, Isometry::Identity(), std::span(&behind, 1), both);
  EXPECT_EQ(cv::countNonZero(image.reshape(1)), 0);
  // A floor below the camera from z = -1 to z = 3: its image ends at the horizon side.
  TriangleMesh floor;
  floor.vertices = {{-1, 0.5, -1}, {1, 0.5, -1}, {1, 0.5, 3}, {-1, 0.5, 3}};
  floor.normals.assign(4, -Vec3::UnitY());
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  const NamedMesh f = named(floor, {1, 1, 1, 1});
  draw_meshes(image, in, Isometry::Identity(), std::span(&f, 1), both);
  const int row_far = static_cast<int>(std::floor(in.cy + in.fy * 0.5 / 3.0));  // the far edge at z = 3
  EXPECT_EQ(image.at<cv::Vec3b>(row_far - 3, 320), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(image.at<cv::Vec3b>(row_far + 3, 320), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(image.at<cv::Vec3b>(in.height - 1, 320), cv::Vec3b(255, 255, 255));
}

TEST(DrawMeshes, RejectsImagesOfTheWrongSizeOrType) {
  const Intrinsics in = camera(false);
  cv::Mat small(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  const NamedMesh m = named(square_camera({0, 0, 1}, 0.1), {1, 1, 1, 1});
  EXPECT_NE(testing::error_of([&] { draw_meshes(small, in, Isometry::Identity(), std::span(&m, 1)); }).find("100x100"),
            std::string::npos);
  cv::Mat grey(in.height, in.width, CV_8U, cv::Scalar(0));
  EXPECT_NE(testing::error_of([&] { draw_meshes(grey, in, Isometry::Identity(), std::span(&m, 1)); }).find("CV_8UC3"),
            std::string::npos);
}

class SyntheticJustin : public ::testing::Test {
 protected:
  static Isometry looking_at(const Vec3& eye, const Vec3& target) {
    const Vec3 z = (target - eye).normalized();
    const Vec3 x = z.cross(Vec3::UnitZ()).normalized();  // image x to the right
    const Vec3 y = z.cross(x);                            // image y down
    Mat3 R_root_camera;
    R_root_camera << x, y, z;
    Isometry X_root_camera = Isometry::Identity();
    X_root_camera.linear() = R_root_camera;
    X_root_camera.translation() = eye;
    return X_root_camera.inverse();
  }
  const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf");
  const State state = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", model);
  const Isometry X_camera_root = looking_at({3.4, -2.6, 2.0}, {0, 0, 0.9});
};

TEST_F(SyntheticJustin, RendersAreBitIdentical) {
  for (const bool distorted : {false, true}) {
    SyntheticOptions o;
    o.floor_size = 4;
    o.tessellation.segments = 12;
    const cv::Mat a = render_synthetic(model, state, camera(distorted), X_camera_root, o);
    const cv::Mat b = render_synthetic(model, state, camera(distorted), X_camera_root, o);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
    // And the translucent overlay on top.
    Workspace ws(model, WorkspaceOptions{.volumes = VolumeSet::Every});
    run_cycle(model, state, ws);
    const std::vector<NamedMesh> volumes = swept_volume_meshes(model, ws, {.segments = 12});
    cv::Mat oa = a.clone(), ob = b.clone();
    DrawOptions d;
    d.outline = true;
    draw_meshes(oa, camera(distorted), X_camera_root, volumes, d);
    draw_meshes(ob, camera(distorted), X_camera_root, volumes, d);
    EXPECT_EQ(cv::norm(oa, ob, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(oa, a, cv::NORM_L1), 0.0);
  }
}

TEST_F(SyntheticJustin, PlainBackgroundStaysExactlyWhereNoBodyIs) {
  SyntheticOptions o;
  o.tessellation.segments = 12;
  const cv::Mat image = render_synthetic(model, state, camera(false), X_camera_root, o);
  const cv::Vec3b bg(o.background_bgr[0], o.background_bgr[1], o.background_bgr[2]);
  int body = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) body += image.at<cv::Vec3b>(y, x) != bg;
  // The robot and its room fill a good part of the view, not all of it.
  EXPECT_GT(body, image.total() / 10);
  EXPECT_LT(body, image.total() * 9 / 10);
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), bg);  // sky corner

  o.background = SyntheticOptions::Background::Textured;
  const cv::Mat textured = render_synthetic(model, state, camera(false), X_camera_root, o);
  cv::Scalar mean, stddev;
  cv::meanStdDev(textured(cv::Rect(0, 0, 80, 40)), mean, stddev);
  EXPECT_GT(stddev[0], 5.0);  // texture where the plain image is flat
}

}  // namespace
}  // namespace kinsweep::viz
