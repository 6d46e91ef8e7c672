// Camera labelling, Sec. IV of the paper (Fig. 5): each label is a feature clicked on the
// model (a root-frame 3D point, from the 3D view) and then in the camera image (a pixel).
// Fit sends them to /api/calibrate; the 3D view then jumps to the fitted camera, where the
// labels can be redone in a good perspective and fitted again (the three stages).
import { postForBlob, postJson } from './api.js';
import { matrixFromRows, projectPixel, rowsFromMatrix } from './camera_math.js';

const STAGES = [
  '1 · Orbit the 3D view roughly to the camera\'s perspective, then click a feature on the model.',
  '2 · Click the same feature in the camera image; repeat for 6 or more features spread in depth, then Fit.',
  '3 · The 3D view shows the fitted camera: clear and label again in this view, then Fit again.',
];

export class Labelling {
  constructor({ view, sliders, elements, intrinsics, onStatus }) {
    this.view = view;
    this.sliders = sliders;
    this.el = elements;
    this.intrinsics = intrinsics;
    this.onStatus = onStatus;
    this.labels = [];     // {point: [x, y, z] root frame, body, pixel: [u, v]}
    this.pending = null;  // a 3D point waiting for its pixel
    this.labelState = null;  // the configuration the labels were clicked in (STATE.json)
    this.lastFit = null;  // the /api/calibrate reply of the last fit
    this.fits = 0;
    this.version = 0;     // bumped by every change of the labels: residuals belong to one version
    this.enabled = true;

    view.onPick = (hit) => this.pickModel(hit);
    let press = null;
    const image = this.el.image;
    image.addEventListener('dragstart', (e) => e.preventDefault());
    image.addEventListener('pointerdown', (e) => {
      press = e.button === 0 ? { x: e.clientX, y: e.clientY } : null;
    });
    image.addEventListener('pointerup', (e) => {
      if (!press || e.button !== 0) return;
      const moved = Math.hypot(e.clientX - press.x, e.clientY - press.y);
      press = null;
      if (moved <= 4) this.pickImage(this.pixelOfClient(e.clientX, e.clientY));
    });
    this.el.fit.addEventListener('click', () => this.fitCamera().catch((err) => this.onStatus(err.message, true)));
    this.el.clear.addEventListener('click', () => this.clear());
    this.el.save.addEventListener('click', () => this.save());
    this.el.load.addEventListener('change', () => this.loadFile());
    this.el.jump.addEventListener('click', () => this.jumpToFit());
    this.el.overlaySwept.addEventListener('change', () => this.refreshOverlay());
    this.render();
  }

  /// Image pixel (OpenCV convention: (0, 0) is the centre of the top-left pixel) under a
  /// client position, whatever size the image is shown at.
  pixelOfClient(clientX, clientY) {
    const rect = this.el.image.getBoundingClientRect();
    const sx = this.el.image.naturalWidth / rect.width;
    const sy = this.el.image.naturalHeight / rect.height;
    return [(clientX - rect.left) * sx - 0.5, (clientY - rect.top) * sy - 0.5];
  }

  clientOfPixel([u, v]) {
    const rect = this.el.image.getBoundingClientRect();
    return {
      x: ((u + 0.5) * rect.width) / this.el.image.naturalWidth,
      y: ((v + 0.5) * rect.height) / this.el.image.naturalHeight,
    };
  }

  pickModel(hit) {
    if (!this.enabled) return;
    if (!hit) {
      this.onStatus('No body under the cursor: click on the model.', true);
      return;
    }
    this.pending = hit;  // a second click on the model replaces it
    this.onStatus(`Point ${this.labels.length + 1} on ${hit.body}: now click it in the camera image.`);
    this.render();
  }

  pickImage(pixel) {
    if (!this.enabled) return;
    if (!this.pending) {
      this.onStatus('Click the feature on the model first, then in the image.', true);
      return;
    }
    if (this.labels.length === 0) this.labelState = this.sliders.configuration();
    this.labels.push({ ...this.pending, pixel });
    this.pending = null;
    this.version += 1;
    this.onStatus(`${this.labels.length} labels.${this.labels.length >= 3 ? ' Fit when ready.' : ''}`);
    this.render();
  }

  remove(index) {
    this.labels.splice(index, 1);
    this.version += 1;
    this.render();
  }

  clear() {
    this.labels = [];
    this.pending = null;
    this.labelState = null;
    this.version += 1;
    this.render();
  }

  /// The labels' 3D points are where they were clicked: moving the joints afterwards does not
  /// move them (the image was taken in one configuration).
  configurationChanged() {
    if (this.labels.length > 0 || this.pending) {
      this.onStatus('The joints moved after labelling: the labels keep the configuration they were clicked in.', true);
    }
  }

  stage() {
    if (this.fits > 0) return 2;
    return this.labels.length > 0 || this.pending ? 1 : 0;
  }

  /// The labels as a LABELS.json document (labels_file.hpp): root-frame points, the
  /// configuration they were taken in.
  document() {
    return {
      intrinsics: this.intrinsics,
      state: this.labelState ?? this.sliders.configuration(),
      labels: this.labels.map((l, i) => ({ name: `${i + 1} ${l.body ?? ''}`.trim(), pixel: l.pixel, point: l.point })),
    };
  }

  load(doc) {
    if (!doc || !Array.isArray(doc.labels)) throw new Error('labels file: expected {"intrinsics", "labels": [...]}');
    this.labels = [];
    this.pending = null;
    if (doc.state) this.sliders.setConfiguration(doc.state);
    this.labelState = doc.state ?? this.sliders.configuration();
    this.labels = doc.labels.map((l, i) => {
      if (!Array.isArray(l.pixel) || l.pixel.length !== 2 || !Array.isArray(l.point) || l.point.length !== 3) {
        throw new Error(`labels file: labels[${i}] needs pixel [u, v] and point [x, y, z]`);
      }
      return { point: l.point, pixel: l.pixel, body: (l.name || '').replace(/^\d+\s*/, '') || undefined };
    });
    this.pending = null;
    this.version += 1;
    this.render();
  }

  save() {
    const text = JSON.stringify(this.document(), null, 2);
    const link = document.createElement('a');
    link.href = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
    link.download = 'labels.json';
    link.click();
    URL.revokeObjectURL(link.href);
    if (this.el.serverLabels) {
      postJson('/api/labels', this.document())
        .then(() => this.onStatus('Labels saved (download and the server\'s labels file).'))
        .catch((err) => this.onStatus(err.message, true));
    }
  }

  async loadFile() {
    const file = this.el.load.files[0];
    if (!file) return;
    try {
      this.load(JSON.parse(await file.text()));
      this.onStatus(`Loaded ${this.labels.length} labels from ${file.name}.`);
    } catch (err) {
      this.onStatus(err.message, true);
    }
    this.el.load.value = '';
  }

  async fitCamera() {
    if (this.labels.length < 3) throw new Error('Fit needs at least 3 labels (6 or more spread in depth fit well).');
    this.onStatus('Fitting the camera pose…');
    const reply = await postJson('/api/calibrate', this.document());
    reply.T = matrixFromRows(reply.T_camera_root);
    reply.version = this.version;
    this.lastFit = reply;
    this.fits += 1;
    this.jumpToFit();
    const warnings = reply.warnings.length ? ` Warnings: ${reply.warnings.join('; ')}` : '';
    this.onStatus(`Fit ${this.fits}: rms ${reply.rms_px.toFixed(3)} px over ${reply.inliers} labels.${warnings}`,
      reply.warnings.length > 0);
    this.render();
    await this.refreshOverlay();
    return reply;
  }

  jumpToFit() {
    if (this.lastFit) this.view.setCameraPose(this.lastFit.T);
  }

  async refreshOverlay() {
    if (!this.lastFit || !this.el.image.naturalWidth) return;
    const blob = await postForBlob('/api/overlay', {
      intrinsics: this.intrinsics,
      T_camera_root: rowsFromMatrix(this.lastFit.T),
      ...this.sliders.state(),
      swept: this.el.overlaySwept.checked,
    });
    if (this.el.overlay.src) URL.revokeObjectURL(this.el.overlay.src);
    this.el.overlay.src = URL.createObjectURL(blob);
    this.el.overlay.hidden = false;
  }

  render() {
    this.view.setMarkers(this.labels, this.pending);
    this.el.stage.textContent = STAGES[this.stage()];
    this.el.fit.disabled = this.labels.length < 3;
    this.el.jump.disabled = !this.lastFit;

    // Image markers: the clicked pixel, and after a fit where the fitted camera puts the point.
    const layer = this.el.imageMarkers;
    layer.replaceChildren();
    const mark = (pixel, className, text) => {
      const c = this.clientOfPixel(pixel);
      const m = document.createElement('div');
      m.className = className;
      m.style.left = `${c.x}px`;
      m.style.top = `${c.y}px`;
      if (text) m.textContent = text;
      layer.append(m);
    };
    const fitted = this.lastFit;
    this.labels.forEach((l, i) => {
      mark(l.pixel, 'image-marker', String(i + 1));
      if (fitted) {
        const p = projectPixel(this.intrinsics, fitted.T, l.point);
        if (p) mark(p, 'image-reprojection');
      }
    });

    const rows = this.labels.map((l, i) => {
      const tr = document.createElement('tr');
      const residual = fitted && fitted.version === this.version ? fitted.labels[i].residual_px.toFixed(3) : '–';
      const cells = [String(i + 1), l.body ?? '', l.point.map((x) => x.toFixed(3)).join(', '),
        l.pixel.map((x) => x.toFixed(1)).join(', '), residual];
      for (const text of cells) {
        const td = document.createElement('td');
        td.textContent = text;
        tr.append(td);
      }
      const td = document.createElement('td');
      const del = document.createElement('button');
      del.textContent = '×';
      del.title = 'Remove this label';
      del.addEventListener('click', () => this.remove(i));
      td.append(del);
      tr.append(td);
      return tr;
    });
    this.el.table.replaceChildren(...rows);

    if (fitted) {
      const t = fitted.T.clone().invert();  // camera centre in the root frame
      const c = [t.elements[12], t.elements[13], t.elements[14]];
      const sp = fitted.std_position_m.map((x) => (1000 * x).toFixed(1)).join(', ');
      const sr = fitted.std_rotation_deg.map((x) => x.toFixed(3)).join(', ');
      this.el.fitResult.textContent =
        `fit ${this.fits}: rms ${fitted.rms_px.toFixed(3)} px, camera at (${c.map((x) => x.toFixed(3)).join(', ')}) m; ` +
        `σ position (${sp}) mm, σ rotation (${sr})°`;
    } else {
      this.el.fitResult.textContent = 'not fitted yet';
    }
  }
}
