// The page of `kinsweep serve` (docs/web.md): sliders -> /api/sweep -> 3D view, and camera
// labelling -> /api/calibrate -> fitted view and overlay.
import { getJson, postJson } from './api.js';
import { matrixFromRows, rowsFromMatrix } from './camera_math.js';
import { Labelling } from './labelling.js';
import { Sliders } from './sliders.js';
import { View3D, cloudColour } from './view3d.js';

const $ = (id) => document.getElementById(id);

function setStatus(text, warn = false) {
  const el = $('status');
  el.textContent = text;
  el.classList.toggle('warn', warn);
}

/// Sends slider states to /api/sweep one at a time; while one is in flight only the latest
/// new state is kept, so dragging a slider never queues up stale sweeps.
class Sweeper {
  constructor(onReply) {
    this.onReply = onReply;
    this.next = null;
    this.running = null;
  }

  request(state) {
    this.next = state;
    if (!this.running) this.running = this.run();
    return this.running;
  }

  async run() {
    while (this.next) {
      const state = this.next;
      this.next = null;
      try {
        await this.onReply(await postJson('/api/sweep', state));
      } catch (err) {
        setStatus(`sweep: ${err.message}`, true);
      }
    }
    this.running = null;
  }

  idle() {
    return this.running ?? Promise.resolve();
  }
}

function showSweep(reply) {
  const verdict = $('verdict');
  verdict.textContent = reply.verdict;
  verdict.className = reply.verdict === 'STOP' ? 'stop' : 'safe';
  const d = reply.min_distance;
  $('min-distance').textContent = d === null ? 'no checked pairs'
    : `nearest ${(1000 * d).toFixed(1)} mm (safety distance ${(1000 * reply.safety_distance).toFixed(0)} mm)`;
  const rows = reply.nearest.map((p) => {
    const li = document.createElement('li');
    li.textContent = `${p.a} – ${p.b}: ${(1000 * p.distance).toFixed(1)} mm${p.exact ? '' : ' (lower bound)'}`;
    return li;
  });
  $('nearest').replaceChildren(...rows);
  const c = reply.cloud;
  $('cloud-info').hidden = !c;
  if (c) {
    $('cloud-min').textContent = c.min_distance === null ? 'no cloud cells'
      : `cloud: nearest ${(1000 * c.min_distance).toFixed(1)} mm`;
    $('cloud-nearest').replaceChildren(...c.nearest.map((n) => {
      const li = document.createElement('li');
      li.textContent = `${n.body}: ${(1000 * n.distance).toFixed(1)} mm${n.exact ? '' : ' (lower bound)'}`;
      return li;
    }));
  }
}

/// The float32 array of a base64 string (little-endian, as the server writes it).
function float32OfBase64(text) {
  const bytes = Uint8Array.from(atob(text), (ch) => ch.charCodeAt(0));
  return new Float32Array(bytes.buffer);
}

/// The legend of the cloud ramp: a CSS gradient through the colours of cloudColour.
function cloudLegend(span) {
  const stops = [];
  for (let i = 0; i <= 8; ++i) {
    const [r, g, b] = cloudColour((span * i) / 8, span).map((x) => Math.round(255 * x));
    stops.push(`rgb(${r},${g},${b}) ${(100 * i) / 8}%`);
  }
  $('cloud-ramp').style.background = `linear-gradient(to right, ${stops.join(', ')})`;
  $('cloud-span').textContent = `≥ ${span.toFixed(2)} m`;
}

async function main() {
  const model = await getJson('/api/model');
  document.title = `kinsweep · ${model.name}`;
  $('model-name').textContent = `${model.name} · ${model.inputs.length} joints · ${model.bodies.length} bodies · ${model.pairs} pairs`;

  const view = new View3D($('view3d'), $('view3d-labels'));
  const intrinsics = model.intrinsics;
  view.setIntrinsics(intrinsics);
  const image = $('camera-image');
  if (model.image) {
    image.src = '/api/image';
    await image.decode();
  } else {
    $('image-panel').classList.add('empty');
    $('labelling').hidden = true;  // labelling needs a camera image
  }

  // Both views show the camera's aspect ratio, side by side, at one size.
  const layout = () => {
    const box = $('views').getBoundingClientRect();
    const gap = 12;
    let w = model.image ? (box.width - gap) / 2 : box.width;
    let h = (w * intrinsics.height) / intrinsics.width;
    const maxH = Math.max(240, window.innerHeight * 0.56);
    if (h > maxH) {
      h = maxH;
      w = (h * intrinsics.width) / intrinsics.height;
    }
    for (const id of ['view3d-panel', 'image-panel']) {
      $(id).style.width = `${w}px`;
      $(id).style.height = `${h}px`;
    }
    view.setSize(w, h);
    if (labelling) labelling.render();
  };
  let labelling = null;

  if (model.cloud) {
    const response = await fetch('/api/cloud', { cache: 'no-store' });
    if (!response.ok) throw new Error(`/api/cloud: ${response.status}`);
    view.setCloud(new Float32Array(await response.arrayBuffer()));
    cloudLegend(model.cloud.span);
    $('show-cloud-label').hidden = false;
  }
  const sweeper = new Sweeper(async (reply) => {
    await view.loadGltf(reply.gltf);
    view.setNearest(reply.nearest);
    if (reply.cloud) {
      view.setCloudDistances(float32OfBase64(reply.cloud.distances_f32), reply.cloud.span);
      view.setCloudNearest(reply.cloud.nearest);
    }
    showSweep(reply);
  });
  const sliders = new Sliders($('joints'), model.inputs, (state) => {
    sweeper.request(state);
    labelling?.configurationChanged();
    if (labelling?.lastFit) labelling.refreshOverlay().catch((err) => setStatus(err.message, true));
  }, model.home);

  labelling = new Labelling({
    view,
    sliders,
    intrinsics,
    onStatus: setStatus,
    elements: {
      image, imageMarkers: $('image-markers'), table: $('labels-body'), stage: $('stage'), fit: $('fit'),
      clear: $('clear'), save: $('save'), load: $('load'), jump: $('jump'), fitResult: $('fit-result'),
      overlay: $('overlay'), overlaySwept: $('overlay-swept'), serverLabels: model.labels_file,
    },
  });
  labelling.enabled = Boolean(model.image);

  for (const id of ['show-bodies', 'show-swept', 'show-cloud']) {
    $(id).addEventListener('change', () => view.setVisible({
      bodies: $('show-bodies').checked, swept: $('show-swept').checked, cloud: $('show-cloud').checked,
    }));
  }
  $('reset-view').addEventListener('click', () => view.frameAll());
  $('reset-joints').addEventListener('click', () => sliders.reset());

  window.addEventListener('resize', layout);
  layout();
  if (model.T_camera_root) view.fixedStart = true;
  await sweeper.request(sliders.state());
  if (model.T_camera_root) view.setCameraPose(matrixFromRows(model.T_camera_root));
  if (model.labels_file) {
    const saved = await getJson('/api/labels');
    if (saved.labels?.length) labelling.load(saved);
  }
  setStatus(model.image ? 'Ready: orbit the view (drag), zoom (wheel), pan (right drag).'
    : 'No camera image (start with --image IMG to label and overlay).');

  // For scripted use and the browser test: reads state and moves the view. Labels themselves
  // come only from clicks on the canvas and the image.
  window.kinsweep = {
    model,
    setCameraPose(rows) {
      view.setCameraPose(matrixFromRows(rows));
      view.renderNow();
    },
    cameraPose: () => rowsFromMatrix(view.cameraPose()),
    projectToCanvas: (point) => view.projectToClient(point),
    bodyCentres: () => view.bodyCentres(),
    labels: () => labelling.labels.map((l) => ({ point: l.point, pixel: l.pixel, body: l.body })),
    pending: () => labelling.pending,
    get lastFit() {
      if (!labelling.lastFit) return null;
      const { T, ...reply } = labelling.lastFit;
      return reply;
    },
    fits: () => labelling.fits,
    async setPositions(positions, velocities = {}) {
      sliders.setPositions(positions, velocities);
      await sweeper.idle();
    },
    idle: () => sweeper.idle(),
    cloudStats: () => view.cloudStats(),
    ready: true,
  };
}

main().catch((err) => setStatus(`Could not start: ${err.message}`, true));
