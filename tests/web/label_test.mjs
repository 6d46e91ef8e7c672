// Browser test of `kinsweep serve` (docs/web.md): the three-stage camera labelling of Sec. IV
// done with real mouse clicks in Debian's chromium.
//
// A synthetic camera image of justin_like is rendered through a known camera (`kinsweep
// render`); the server starts from a rough guess of that camera. The test clicks features on
// the 3D view (the page raycasts them to model points), clicks the same features in the image
// (the test knows the true camera, so it projects each picked point itself), fits, relabels
// from the fitted view and fits again, and checks the pose against the true one. Malformed API
// requests must get 400 answers with a message and leave the server running.
//
// Environment: KINSWEEP_CLI (binary), KINSWEEP_NODE_MODULES (with playwright-core),
// KINSWEEP_MODEL, KINSWEEP_TEST_OUT (screenshot folder), CHROMIUM (default /usr/bin/chromium).
// Exit 77 (skipped) only when chromium is missing.
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const SKIP = 77;
const env = (name, fallback) => {
  const value = process.env[name] ?? fallback;
  if (!value) throw new Error(`${name} is not set`);
  return value;
};
const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`SKIP: no chromium at ${chromiumPath}`);
  process.exit(SKIP);
}
const cli = env('KINSWEEP_CLI');
const model = env('KINSWEEP_MODEL');
const outDir = env('KINSWEEP_TEST_OUT');
const { chromium } = createRequire(join(env('KINSWEEP_NODE_MODULES'), 'noop.js'))('playwright-core');

const LABELS_PER_STAGE = 8;
const MAX_POSITION_ERROR_M = 0.01;
const MAX_ROTATION_ERROR_DEG = 0.2;
const MAX_VIEW_MISMATCH_PX = 0.5;  // fitted 3D view against the true camera's projection

// ---- small linear algebra on 4x4 row arrays --------------------------------------------
const sub = (a, b) => a.map((x, i) => x - b[i]);
const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
const norm = (a) => Math.sqrt(dot(a, a));
const unit = (a) => a.map((x) => x / norm(a));
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const rotationOf = (T) => T.slice(0, 3).map((r) => r.slice(0, 3));
const transform = (T, p) => [0, 1, 2].map((r) => dot(T[r].slice(0, 3), p) + T[r][3]);
const centreOf = (T) => {  // camera centre in the root frame: -R^T t
  const R = rotationOf(T);
  return [0, 1, 2].map((c) => -(R[0][c] * T[0][3] + R[1][c] * T[1][3] + R[2][c] * T[2][3]));
};

/// T_camera_root (OpenCV axes) of a camera at `eye` looking at `target`, rolled about its axis.
function lookAt(eye, target, rollDeg) {
  const z = unit(sub(target, eye));
  const x0 = unit(cross(z, [0, 0, 1]));
  const y0 = cross(z, x0);
  const a = (rollDeg * Math.PI) / 180;
  const x = x0.map((v, i) => Math.cos(a) * v + Math.sin(a) * y0[i]);
  const y = x0.map((v, i) => -Math.sin(a) * v + Math.cos(a) * y0[i]);
  const rows = [x, y, z];
  return [...rows.map((r) => [...r, -dot(r, eye)]), [0, 0, 0, 1]];
}

function poseErrors(T_fit, T_true) {
  const position = norm(sub(centreOf(T_fit), centreOf(T_true)));
  const A = rotationOf(T_fit);
  const B = rotationOf(T_true);
  let trace = 0;  // trace(A B^T)
  for (let i = 0; i < 3; ++i) trace += dot(A[i], B[i]);
  const rotationDeg = (Math.acos(Math.min(1, Math.max(-1, (trace - 1) / 2))) * 180) / Math.PI;
  return { position, rotationDeg };
}

function check(ok, message) {
  if (!ok) throw new Error(message);
}

// ---- the scene -------------------------------------------------------------------------
const intrinsics = { fx: 700, fy: 700, cx: 399.5, cy: 299.5, width: 800, height: 600 };
const T_true = lookAt([2.3, -2.7, 1.9], [0.1, 0.1, 0.8], 4);
const T_start = lookAt([2.5, -2.4, 2.1], [0.2, 0.0, 0.9], 0);  // stage 1 starts from a rough guess
const positions = { torso_j2: 0.2, left_arm_j1: 0.4, left_arm_j3: -1.2, right_arm_j2: 0.5, neck_j1: 0.3 };
const velocities = { left_arm_j1: 1.2, right_arm_j2: -0.8 };  // the swept volumes; labels see the bodies only

function truePixel(p) {
  const c = transform(T_true, p);
  if (c[2] <= 0.05) return null;
  const pixel = [intrinsics.fx * (c[0] / c[2]) + intrinsics.cx, intrinsics.fy * (c[1] / c[2]) + intrinsics.cy];
  const inside = pixel[0] > 2 && pixel[1] > 2 && pixel[0] < intrinsics.width - 3 && pixel[1] < intrinsics.height - 3;
  return inside ? pixel : null;
}

const work = mkdtempSync(join(tmpdir(), 'kinsweep-web-'));
const file = (name, doc) => {
  const path = join(work, name);
  writeFileSync(path, JSON.stringify(doc, null, 1));
  return path;
};
const statePath = file('state.json', { joints: Object.fromEntries(Object.entries(positions).map(([k, q]) => [k, { position: q }])) });
const trueCamera = file('camera_true.json', { intrinsics, T_camera_root: T_true });
const startCamera = file('camera_start.json', { intrinsics, T_camera_root: T_start });
const imagePath = join(work, 'camera.png');
const labelsPath = join(work, 'labels.json');
const render = spawnSync(cli, ['render', model, '--state', statePath, '--camera', trueCamera, '--out', imagePath, '--floor', '6'],
  { encoding: 'utf8' });
check(render.status === 0, `kinsweep render failed: ${render.stderr}`);

let server = null;
let browser = null;

function startServer() {
  return new Promise((resolve, reject) => {
    server = spawn(cli, ['serve', model, '--image', imagePath, '--camera', startCamera, '--labels', labelsPath, '--port', '0'],
      { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    const timer = setTimeout(() => reject(new Error(`server did not start: ${err}`)), 20000);
    server.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    });
    server.stderr.on('data', (d) => {
      err += d;
    });
    server.on('exit', (code) => reject(new Error(`server exited (${code}): ${err}`)));
  });
}

async function checkMalformedRequests(url) {
  const post = async (path, body) => {
    const r = await fetch(url + path, { method: 'POST', body: typeof body === 'string' ? body : JSON.stringify(body) });
    return { status: r.status, body: await r.json().catch(() => ({})) };
  };
  const cases = [
    ['api/sweep', 'not json', /not valid JSON/],
    ['api/sweep', { positions: { no_such_joint: 1 } }, /no_such_joint/],
    ['api/sweep', { positions: { left_arm_j1: 'up' } }, /left_arm_j1/],
    ['api/sweep', { positions: { left_arm_j1: 0 }, velocities: { left_arm_j1: [1, 2] } }, /left_arm_j1/],
    ['api/sweep', [1, 2], /expected a JSON object/],
    ['api/calibrate', {}, /intrinsics/],
    ['api/calibrate', { intrinsics, labels: [{ pixel: [1, 2], point: [0, 0, 1] }] }, /3 labels|at least/i],
    ['api/calibrate', { intrinsics, labels: [{ pixel: [1], point: [0, 0, 1] }] }, /pixel/],
    ['api/calibrate', { intrinsics, state: 'some_file.json', labels: [] }, /inline state/],
    ['api/overlay', { intrinsics }, /T_camera_root/],
    ['api/overlay', { intrinsics: { ...intrinsics, width: 10 }, T_camera_root: T_true }, /size/],
    ['api/labels', { labels: [] }, /intrinsics/],
  ];
  for (const [path, body, pattern] of cases) {
    const r = await post(path, body);
    check(r.status === 400 && pattern.test(r.body.error ?? ''),
      `POST /${path} ${JSON.stringify(body)}: expected 400 matching ${pattern}, got ${r.status} ${JSON.stringify(r.body)}`);
  }
  const unknown = await fetch(`${url}api/nothing`);
  check(unknown.status === 404, `GET /api/nothing: expected 404, got ${unknown.status}`);
  const alive = await fetch(`${url}api/model`);
  check(alive.status === 200, 'the server must keep serving after malformed requests');
  console.log(`malformed requests: ${cases.length} answered 400 with a message`);
}

/// Farthest-point order of the bodies whose centre the current view and the true camera both
/// see: labels spread over the scene and its depth.
function spreadOrder(candidates) {
  const order = [candidates[0]];
  const rest = candidates.slice(1);
  while (rest.length) {
    let best = 0;
    let bestD = -1;
    rest.forEach((c, i) => {
      const d = Math.min(...order.map((o) => norm(sub(o.centre, c.centre))));
      if (d > bestD) {
        bestD = d;
        best = i;
      }
    });
    order.push(rest.splice(best, 1)[0]);
  }
  return order;
}

/// Stage 2 (or 3): click features on the 3D view and then in the camera image.
async function labelPoints(page, count) {
  const canvas = await page.locator('#view3d').boundingBox();
  const image = await page.locator('#camera-image').boundingBox();
  const natural = await page.evaluate(() => {
    const img = document.getElementById('camera-image');
    return [img.naturalWidth, img.naturalHeight];
  });
  const inCanvas = (c) => c.visible && c.x > canvas.x + 3 && c.y > canvas.y + 3 &&
    c.x < canvas.x + canvas.width - 3 && c.y < canvas.y + canvas.height - 3;

  const centres = await page.evaluate(() => window.kinsweep.bodyCentres());
  const candidates = [];
  for (const body of centres.sort((a, b) => a.name.localeCompare(b.name))) {
    const client = await page.evaluate((p) => window.kinsweep.projectToCanvas(p), body.centre);
    if (inCanvas(client) && truePixel(body.centre)) candidates.push({ ...body, client });
  }
  check(candidates.length >= count, `only ${candidates.length} bodies are visible in both views`);

  let labelled = (await page.evaluate(() => window.kinsweep.labels())).length;
  const target = labelled + count;
  for (const body of spreadOrder(candidates)) {
    if (labelled === target) break;
    await page.mouse.click(body.client.x, body.client.y);  // on the 3D view
    const picked = await page.evaluate(() => window.kinsweep.pending());
    if (!picked) continue;
    const pixel = truePixel(picked.point);
    if (!pixel) continue;  // the surface point hit is outside the true image: pick another
    // Where the browser shows that pixel: pixel i covers [i, i + 1) in image units.
    await page.mouse.click(image.x + ((pixel[0] + 0.5) * image.width) / natural[0],
      image.y + ((pixel[1] + 0.5) * image.height) / natural[1]);
    const labels = await page.evaluate(() => window.kinsweep.labels());
    check(labels.length === labelled + 1, `label ${labelled + 1} was not added by the clicks`);
    const error = norm(sub(labels[labels.length - 1].pixel, pixel));
    check(error < 0.01, `label ${labelled + 1}: the page read pixel ${labels[labels.length - 1].pixel}, expected ${pixel}`);
    labelled += 1;
  }
  check(labelled === target, `labelled ${labelled} of ${target} points`);
}

async function fit(page, stage) {
  const before = await page.evaluate(() => window.kinsweep.fits());
  await page.click('#fit');
  await page.waitForFunction((n) => window.kinsweep.fits() > n, before, { timeout: 20000 });
  const result = await page.evaluate(() => window.kinsweep.lastFit);
  const errors = poseErrors(result.T_camera_root, T_true);
  console.log(`stage ${stage}: ${result.labels.length} labels, rms ${result.rms_px.toExponential(2)} px, ` +
    `position error ${(1000 * errors.position).toFixed(4)} mm, rotation error ${errors.rotationDeg.toExponential(2)} deg`);
  return { result, errors };
}

/// In the fitted pose the 3D view must be the camera: the page's projection of model points
/// onto the canvas equals the true camera's pixels (scaled to the canvas).
async function viewMismatch(page, points) {
  const canvas = await page.locator('#view3d').boundingBox();
  let worst = 0;
  for (const p of points) {
    const pixel = truePixel(p);
    if (!pixel) continue;
    const c = await page.evaluate((q) => window.kinsweep.projectToCanvas(q), p);
    const u = ((c.x - canvas.x) * intrinsics.width) / canvas.width - 0.5;
    const v = ((c.y - canvas.y) * intrinsics.height) / canvas.height - 0.5;
    worst = Math.max(worst, Math.hypot(u - pixel[0], v - pixel[1]));
  }
  return worst;
}

async function main() {
  const started = Date.now();
  const url = await startServer();
  await checkMalformedRequests(url);

  browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.kinsweep?.ready, null, { timeout: 30000 });
  // A newcomer's first picture: the model file's home posture, SAFE.
  const opened = await page.evaluate(() => document.getElementById('verdict').textContent);
  check(opened === 'SAFE', `the page must open at the home posture, SAFE; it shows ${opened}`);
  await page.evaluate(([p, v]) => window.kinsweep.setPositions(p, v), [positions, velocities]);

  // Stage 1: orbit the view by hand from the starting guess (a real drag on the canvas).
  const canvas = await page.locator('#view3d').boundingBox();
  const before = await page.evaluate(() => window.kinsweep.cameraPose());
  await page.mouse.move(canvas.x + canvas.width / 2, canvas.y + canvas.height / 2);
  await page.mouse.down();
  await page.mouse.move(canvas.x + canvas.width / 2 + 25, canvas.y + canvas.height / 2 + 8, { steps: 5 });
  await page.mouse.up();
  const after = await page.evaluate(() => window.kinsweep.cameraPose());
  check(poseErrors(before, after).rotationDeg > 0.5, 'dragging the 3D view did not orbit it');
  check((await page.evaluate(() => window.kinsweep.labels())).length === 0, 'a drag must not add a label');

  // Stage 2: label in the rough view, fit.
  await labelPoints(page, LABELS_PER_STAGE);
  const first = await fit(page, 2);

  // Stage 3: the view jumped to the fitted camera; relabel there and fit again.
  const jumped = poseErrors(await page.evaluate(() => window.kinsweep.cameraPose()), first.result.T_camera_root);
  check(jumped.position < 1e-4 && jumped.rotationDeg < 1e-3, `the view did not jump to the fitted camera (${JSON.stringify(jumped)})`);
  await page.click('#clear');
  await labelPoints(page, LABELS_PER_STAGE);
  const second = await fit(page, 3);
  const points = (await page.evaluate(() => window.kinsweep.labels())).map((l) => l.point);
  const mismatch = await viewMismatch(page, points);
  console.log(`fitted 3D view against the true camera: largest deviation ${mismatch.toExponential(2)} px`);

  for (const [stage, { errors }] of [[2, first], [3, second]]) {
    check(errors.position < MAX_POSITION_ERROR_M, `stage ${stage}: position error ${errors.position} m`);
    check(errors.rotationDeg < MAX_ROTATION_ERROR_DEG, `stage ${stage}: rotation error ${errors.rotationDeg} deg`);
  }
  check(mismatch < MAX_VIEW_MISMATCH_PX, `the fitted 3D view is off the true camera by ${mismatch} px`);
  const residuals = await page.locator('#labels-body tr td:nth-child(5)').allTextContents();
  check(residuals.length === LABELS_PER_STAGE && residuals.every((r) => Number.isFinite(Number(r))),
    `per-label residuals not listed: ${residuals}`);

  // The result: the swept volumes drawn on the camera image with the fitted camera.
  const overlayLoaded = () => page.waitForFunction(() => {
    const img = document.getElementById('overlay');
    return !img.hidden && img.complete && img.naturalWidth > 0;
  }, null, { timeout: 20000 });
  await overlayLoaded();
  const firstOverlay = await page.locator('#overlay').getAttribute('src');
  await page.click('#overlay-swept');
  await page.waitForFunction((src) => document.getElementById('overlay').src !== src, firstOverlay, { timeout: 20000 });
  await overlayLoaded();
  check(pageErrors.length === 0, `page errors: ${pageErrors.join('; ')}`);
  const shot = join(outDir, 'web_labelling.png');
  await page.screenshot({ path: shot });
  console.log(`screenshot: ${shot}`);

  // Save writes the server's labels file (and downloads it); a reload reads the labels back.
  const download = page.waitForEvent('download');
  await page.click('#save');
  await download;
  for (let i = 0; i < 100 && !existsSync(labelsPath); ++i) await new Promise((r) => setTimeout(r, 50));
  const saved = JSON.parse(readFileSync(labelsPath, 'utf8'));
  check(saved.labels.length === LABELS_PER_STAGE && saved.intrinsics.fx === intrinsics.fx && saved.state.joints.left_arm_j1,
    `labels file: ${JSON.stringify(saved).slice(0, 200)}`);
  await page.reload();
  await page.waitForFunction(() => window.kinsweep?.ready, null, { timeout: 30000 });
  const reloaded = await page.evaluate(() => window.kinsweep.labels());
  check(reloaded.length === LABELS_PER_STAGE, `reloaded ${reloaded.length} labels from the labels file`);
  console.log(`labels saved to the server's labels file and loaded back: ${reloaded.length}`);
  console.log(`passed in ${((Date.now() - started) / 1000).toFixed(1)} s`);
}

try {
  await main();
} catch (err) {
  console.error(`FAILED: ${err.stack ?? err}`);
  process.exitCode = 1;
} finally {
  if (browser) await browser.close();
  if (server) {
    server.removeAllListeners('exit');
    server.kill();
  }
  rmSync(work, { recursive: true, force: true });
}
