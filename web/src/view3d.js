// The 3D view: the robot's bodies at the slider configuration, their swept volumes, the
// nearest pairs, and the labelled points. The scene is the model's root frame (z up), seen
// through a camera with the real camera's intrinsics.
import {
  AmbientLight, BufferGeometry, Color, DirectionalLight, Group, HemisphereLight, Line, LineBasicMaterial,
  Mesh, MeshBasicMaterial, Raycaster, Scene, SphereGeometry, Vector2, Vector3, WebGLRenderer, Box3,
  BufferAttribute, Points, PointsMaterial, LineSegments,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { CSS2DObject, CSS2DRenderer } from 'three/examples/jsm/renderers/CSS2DRenderer.js';

import { IntrinsicCamera, poseOfCamera, worldMatrixOfPose } from './camera_math.js';

const CLICK_SLOP_PX = 4;  // a press that moves farther is an orbit, not a pick

export class View3D {
  constructor(canvas, overlay) {
    this.canvas = canvas;
    this.renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.labelRenderer = new CSS2DRenderer({ element: overlay });

    this.scene = new Scene();
    this.scene.background = new Color(0x1d2126);
    this.scene.add(new HemisphereLight(0xdde6ff, 0x3a3026, 1.2));
    this.scene.add(new AmbientLight(0xffffff, 0.35));
    const sun = new DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);

    this.bodies = new Group();
    this.swept = new Group();
    this.nearest = new Group();
    this.markers = new Group();
    this.cloud = new Group();        // the sensed cloud (three.js Points), coloured by distance
    this.cloudNearest = new Group(); // per body, its nearest cloud point and the line to it
    this.scene.add(this.bodies, this.swept, this.nearest, this.markers, this.cloud, this.cloudNearest);

    this.camera = new IntrinsicCamera();
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(4, -4, 2.5);
    this.controls = this.makeControls(new Vector3(0, 0, 0.8));
    this.raycaster = new Raycaster();
    this.onPick = null;
    this.renderPending = false;
    this.hasFramed = false;

    let press = null;
    canvas.addEventListener('pointerdown', (e) => {
      press = e.button === 0 ? { x: e.clientX, y: e.clientY } : null;
    });
    // pointerup carries fractional coordinates (click events are rounded to whole pixels).
    canvas.addEventListener('pointerup', (e) => {
      if (!press || e.button !== 0) return;
      const moved = Math.hypot(e.clientX - press.x, e.clientY - press.y);
      press = null;
      if (moved <= CLICK_SLOP_PX && this.onPick) this.onPick(this.pick(e.clientX, e.clientY));
    });
  }

  /// OrbitControls keep the camera's up vector as their pole; it is read when they are made,
  /// so a camera with roll (a fitted pose) gets new controls.
  makeControls(target) {
    if (this.controls) this.controls.dispose();
    const controls = new OrbitControls(this.camera, this.canvas);
    controls.target.copy(target);
    controls.enableDamping = false;
    controls.zoomToCursor = true;
    controls.addEventListener('change', () => this.requestRender());
    controls.update();
    return controls;
  }

  setSize(width, height) {
    this.renderer.setSize(width, height, true);
    this.labelRenderer.setSize(width, height);
    this.requestRender();
  }

  setIntrinsics(intrinsics) {
    this.camera.setIntrinsics(intrinsics);
    this.requestRender();
  }

  requestRender() {
    if (this.renderPending) return;
    this.renderPending = true;
    requestAnimationFrame(() => {
      this.renderPending = false;
      this.renderNow();
    });
  }

  renderNow() {
    this.camera.updateMatrixWorld();
    this.renderer.render(this.scene, this.camera);
    this.labelRenderer.render(this.scene, this.camera);
  }

  /// Replaces the meshes with those of a /api/sweep reply (nodes "body/NAME", "swept/NAME").
  async loadGltf(text) {
    const gltf = await new GLTFLoader().parseAsync(text, '');
    const bodies = [];
    const swept = [];
    gltf.scene.traverse((node) => {
      if (!node.isMesh) return;
      const name = node.userData.name || node.parent?.userData.name || node.name;
      node.userData.body = name.replace(/^(body|swept)\//, '');
      if (name.startsWith('swept/')) {
        node.material.transparent = true;
        node.material.opacity = Math.min(node.material.opacity, 0.35);
        node.material.depthWrite = false;
        node.renderOrder = 1;
        swept.push(node);
      } else {
        bodies.push(node);
      }
    });
    for (const group of [this.bodies, this.swept]) {
      for (const child of [...group.children]) {
        child.geometry?.dispose();
        child.material?.dispose();
        group.remove(child);
      }
    }
    for (const m of bodies) this.bodies.add(m);
    for (const m of swept) this.swept.add(m);
    if (!this.hasFramed) {
      this.hasFramed = true;
      if (!this.fixedStart) this.frameAll();
    }
    this.requestRender();
  }

  setVisible({ bodies, swept, cloud }) {
    this.bodies.visible = bodies;
    this.swept.visible = swept;
    if (cloud !== undefined) {
      this.cloud.visible = cloud;
      this.cloudNearest.visible = cloud;
    }
    this.requestRender();
  }

  /// A default view of everything: from the front right, above, the root's z up.
  frameAll() {
    const box = new Box3().setFromObject(this.bodies);
    if (box.isEmpty()) return;
    const centre = box.getCenter(new Vector3());
    const size = box.getSize(new Vector3()).length();
    this.camera.up.set(0, 0, 1);
    this.camera.position.copy(centre).add(new Vector3(0.9, -0.9, 0.5).multiplyScalar(size * 0.75));
    this.camera.lookAt(centre);
    this.controls = this.makeControls(centre);
    this.requestRender();
  }

  /// Puts the view at a camera pose (T_camera_root, Matrix4); the orbit centre is where the
  /// optical axis passes the middle of the model.
  setCameraPose(T_camera_root) {
    const world = worldMatrixOfPose(T_camera_root);
    world.decompose(this.camera.position, this.camera.quaternion, new Vector3());
    this.camera.updateMatrixWorld(true);
    const forward = new Vector3(0, 0, -1).applyQuaternion(this.camera.quaternion);
    this.camera.up.set(0, 1, 0).applyQuaternion(this.camera.quaternion);
    const box = new Box3().setFromObject(this.bodies);
    let depth = 3;
    if (!box.isEmpty()) depth = Math.max(0.3, box.getCenter(new Vector3()).sub(this.camera.position).dot(forward));
    // The controls look at the target with the camera's own up: the orientation is unchanged.
    this.controls = this.makeControls(this.camera.position.clone().addScaledVector(forward, depth));
    this.camera.updateMatrixWorld(true);
    this.requestRender();
  }

  cameraPose() {
    this.camera.updateMatrixWorld(true);
    return poseOfCamera(this.camera);
  }

  /// The first body surface under a client position, or null.
  pick(clientX, clientY) {
    const rect = this.canvas.getBoundingClientRect();
    const ndc = new Vector2(((clientX - rect.left) / rect.width) * 2 - 1, 1 - ((clientY - rect.top) / rect.height) * 2);
    this.camera.updateMatrixWorld(true);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hits = this.raycaster.intersectObjects(this.bodies.children, false);
    if (hits.length === 0) return null;
    const hit = hits[0];
    return { point: hit.point.toArray(), body: hit.object.userData.body };
  }

  /// Client (page) coordinates of a root-frame point, and whether it is in front of the camera.
  projectToClient(point) {
    this.camera.updateMatrixWorld(true);
    const p = new Vector3(...point);
    const inFront = p.clone().applyMatrix4(this.camera.matrixWorldInverse).z < 0;
    p.project(this.camera);
    const rect = this.canvas.getBoundingClientRect();
    return {
      x: rect.left + ((p.x + 1) / 2) * rect.width,
      y: rect.top + ((1 - p.y) / 2) * rect.height,
      visible: inFront && Math.abs(p.x) <= 1 && Math.abs(p.y) <= 1,
    };
  }

  /// Mean vertex of every body mesh (inside it: the bodies are convex), root frame.
  bodyCentres() {
    return this.bodies.children.map((mesh) => {
      const pos = mesh.geometry.getAttribute('position');
      const c = new Vector3();
      for (let i = 0; i < pos.count; ++i) c.add(new Vector3().fromBufferAttribute(pos, i));
      c.divideScalar(Math.max(1, pos.count)).applyMatrix4(mesh.matrixWorld);
      return { name: mesh.userData.body, centre: c.toArray() };
    });
  }

  /// Numbered markers at the labels' 3D points; `pending` is a point still waiting for its pixel.
  setMarkers(labels, pending) {
    for (const child of [...this.markers.children]) {
      child.traverse((o) => {
        if (o.isCSS2DObject) o.element.remove();
      });
      child.geometry?.dispose();
      this.markers.remove(child);
    }
    const add = (point, text, colour) => {
      const dot = new Mesh(new SphereGeometry(0.012, 12, 8), new MeshBasicMaterial({ color: colour, depthTest: false }));
      dot.renderOrder = 3;
      dot.position.set(...point);
      const tag = document.createElement('div');
      tag.className = 'marker-tag';
      tag.textContent = text;
      tag.style.borderColor = `#${new Color(colour).getHexString()}`;
      const label = new CSS2DObject(tag);
      label.center.set(-0.2, 1.2);
      dot.add(label);
      this.markers.add(dot);
    };
    labels.forEach((l, i) => add(l.point, String(i + 1), 0x3ad1ff));
    if (pending) add(pending.point, String(labels.length + 1), 0xffb020);
    this.requestRender();
  }

  /// Lines between the witness points of the nearest pairs (root frame), the closest in red.
  setNearest(nearest) {
    for (const child of [...this.nearest.children]) {
      child.geometry.dispose();
      this.nearest.remove(child);
    }
    nearest.forEach((pair, rank) => {
      const geometry = new BufferGeometry().setFromPoints([new Vector3(...pair.witness_a), new Vector3(...pair.witness_b)]);
      const material = new LineBasicMaterial({ color: rank === 0 ? 0xff3030 : 0xffa040, depthTest: false });
      const line = new Line(geometry, material);
      line.renderOrder = 2;
      this.nearest.add(line);
    });
    const highlighted = new Set(nearest.length ? [nearest[0].a, nearest[0].b] : []);
    for (const mesh of this.swept.children) {
      mesh.material.emissive?.set(highlighted.has(mesh.userData.body) ? 0x661010 : 0x000000);
    }
    this.requestRender();
  }

  /// The cloud's points (root frame, x y z per point) as one Points object, grey until the
  /// first distances arrive.
  setCloud(xyz) {
    for (const child of [...this.cloud.children]) {
      child.geometry.dispose();
      child.material.dispose();
      this.cloud.remove(child);
    }
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(xyz, 3));
    geometry.setAttribute('color', new BufferAttribute(new Float32Array(xyz.length).fill(0.6), 3));
    const points = new Points(geometry, new PointsMaterial({ size: 2.5, sizeAttenuation: false, vertexColors: true }));
    points.name = 'cloud';
    this.cloud.add(points);
    this.requestRender();
  }

  /// Colours every cloud point by its distance to the nearest swept volume (cloudColour).
  setCloudDistances(distances, span) {
    const points = this.cloud.children[0];
    if (!points) return;
    this.cloudDistances = { distances, span };
    const colour = points.geometry.getAttribute('color');
    const c = new Color();
    for (let i = 0; i < colour.count; ++i) {
      const [r, g, b] = cloudColour(distances[i], span);
      c.setRGB(r, g, b);  // linear, as the server's images
      colour.setXYZ(i, c.r, c.g, c.b);
    }
    colour.needsUpdate = true;
    this.requestRender();
  }

  /// The nearest cloud point of each listed body: a white ball, and a line to the body's volume.
  setCloudNearest(nearest) {
    for (const child of [...this.cloudNearest.children]) {
      child.geometry.dispose();
      child.material.dispose();
      this.cloudNearest.remove(child);
    }
    nearest.forEach((n, rank) => {
      const dot = new Mesh(new SphereGeometry(rank === 0 ? 0.025 : 0.018, 12, 8),
        new MeshBasicMaterial({ color: rank === 0 ? 0xffffff : 0xd0d0ff, depthTest: false }));
      dot.position.set(...n.witness_cloud);
      dot.renderOrder = 3;
      dot.userData = { body: n.body, distance: n.distance };
      this.cloudNearest.add(dot);
      const line = new LineSegments(new BufferGeometry().setFromPoints([new Vector3(...n.witness_cloud),
        new Vector3(...n.witness_body)]), new LineBasicMaterial({ color: 0xffffff, depthTest: false }));
      line.renderOrder = 3;
      this.cloudNearest.add(line);
    });
    this.requestRender();
  }

  /// Cloud points in the scene, the marked nearest points, and how many points are drawn
  /// red-ish (within a fifth of the ramp) and blue (at its end).
  cloudStats() {
    const points = this.cloud.children[0];
    if (!points) return { points: 0, markers: 0 };
    const colour = points.geometry.getAttribute('color');
    let red = 0;
    let blue = 0;
    for (let i = 0; i < colour.count; ++i) {
      if (colour.getX(i) > 0.99 && colour.getY(i) < 0.81 && colour.getZ(i) === 0) red += 1;
      if (colour.getZ(i) > 0.99 && colour.getX(i) === 0 && colour.getY(i) < 0.01) blue += 1;
    }
    return {
      points: points.geometry.getAttribute('position').count,
      visible: this.cloud.visible,
      markers: this.cloudNearest.children.filter((c) => c.isMesh).length,
      red,
      blue,
    };
  }
}

/// The ramp of viz::cloud_colour: hue 0° (red, d <= 0) to 240° (blue, d >= span), linear RGB.
export function cloudColour(d, span) {
  let t = span > 0 ? d / span : (d > 0 ? 1 : 0);
  t = Number.isNaN(t) ? 0 : Math.min(1, Math.max(0, t));
  const h = 4 * t;
  const sector = Math.min(3, Math.floor(h));
  const f = h - sector;
  return [[1, f, 0], [1 - f, 1, 0], [0, 1, f], [0, 1 - f, 1]][sector];
}
