// Camera conventions. kinsweep uses OpenCV's camera frame (x right, y down, z forward) and
// T_camera_root (root-frame coordinates to camera coordinates); three.js cameras look down
// their -z with y up. The 3D view draws the root frame as is (z up) through a camera with the
// intrinsics of the real one, so in the fitted pose it shows what the camera saw.
import { Matrix4, PerspectiveCamera, Vector3 } from 'three';

/// Scale (1, -1, -1): the three.js camera frame to the OpenCV camera frame, and back.
const FLIP = new Matrix4().makeScale(1, -1, -1);

/// 4x4 nested row arrays (CAMERA.json "T_camera_root") to a Matrix4, and back.
export function matrixFromRows(rows) {
  if (!Array.isArray(rows) || rows.length !== 4) throw new Error('expected a 4x4 matrix');
  return new Matrix4().set(...rows.flat());
}

export function rowsFromMatrix(m) {
  const e = m.elements;  // column-major
  return [0, 1, 2, 3].map((r) => [e[r], e[r + 4], e[r + 8], e[r + 12]]);
}

/// Projection matrix of a pinhole camera, OpenCV pixel convention (pixel (0, 0) is the centre
/// of the top-left pixel), onto a viewport of the image's aspect ratio:
///   u = fx x/z + cx  ->  ndc_x = 2 (u + 0.5) / width - 1, and likewise v (downwards).
export function projectionFromIntrinsics(intrinsics, near, far, target = new Matrix4()) {
  const { fx, fy, cx, cy, width: w, height: h } = intrinsics;
  target.set(
    (2 * fx) / w, 0, 1 - (2 * (cx + 0.5)) / w, 0,
    0, (2 * fy) / h, (2 * (cy + 0.5)) / h - 1, 0,
    0, 0, -(far + near) / (far - near), (-2 * far * near) / (far - near),
    0, 0, -1, 0,
  );
  return target;
}

/// A perspective camera with pinhole intrinsics (lens distortion is not drawn).
export class IntrinsicCamera extends PerspectiveCamera {
  constructor() {
    super(50, 4 / 3, 0.05, 60);
    this.intrinsics = null;
  }

  setIntrinsics(intrinsics) {
    this.intrinsics = intrinsics;
    // fov and aspect stay meaningful for OrbitControls' panning speed.
    this.fov = (2 * Math.atan(intrinsics.height / (2 * intrinsics.fy)) * 180) / Math.PI;
    this.aspect = intrinsics.width / intrinsics.height;
    this.updateProjectionMatrix();
  }

  updateProjectionMatrix() {
    if (!this.intrinsics) {
      super.updateProjectionMatrix();
      return;
    }
    projectionFromIntrinsics(this.intrinsics, this.near, this.far, this.projectionMatrix);
    this.projectionMatrixInverse.copy(this.projectionMatrix).invert();
  }
}

/// Root-frame pose of the three.js camera for T_camera_root: X_root_three = T^-1 · FLIP.
export function worldMatrixOfPose(T_camera_root) {
  return T_camera_root.clone().invert().multiply(FLIP);
}

/// T_camera_root of a three.js camera (its matrixWorld must be current): FLIP · X_root_three^-1.
export function poseOfCamera(camera) {
  return FLIP.clone().multiply(camera.matrixWorld.clone().invert());
}

/// Pixel of a root-frame point through intrinsics (with OpenCV's k1 k2 p1 p2 k3 distortion)
/// and T_camera_root; null behind the camera.
export function projectPixel(intrinsics, T_camera_root, p_root) {
  const p = new Vector3(...p_root).applyMatrix4(T_camera_root);
  if (p.z <= 0) return null;
  const x = p.x / p.z;
  const y = p.y / p.z;
  const [k1, k2, p1, p2, k3] = intrinsics.distortion || [0, 0, 0, 0, 0];
  const r2 = x * x + y * y;
  const radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return [intrinsics.fx * xd + intrinsics.cx, intrinsics.fy * yd + intrinsics.cy];
}
