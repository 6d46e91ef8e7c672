// Browser test of the sensed cloud in `kinsweep serve` (docs/web.md): a synthetic depth frame
// of justin_like (`kinsweep render --depth-out`) served with --depth; the page must draw every
// served point as three.js Points, coloured by distance, mark the nearest point per body, and
// recolour when the sliders move. Saves a screenshot web_cloud.png. Exit 77 without chromium.
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`SKIP: no chromium at ${chromiumPath}`);
  process.exit(77);
}
const env = (name) => {
  if (!process.env[name]) throw new Error(`${name} is not set`);
  return process.env[name];
};
const cli = env('KINSWEEP_CLI');
const model = env('KINSWEEP_MODEL');
const outDir = env('KINSWEEP_TEST_OUT');
const { chromium } = createRequire(join(env('KINSWEEP_NODE_MODULES'), 'noop.js'))('playwright-core');

const check = (ok, message) => {
  if (!ok) throw new Error(message);
};
const sub = (a, b) => a.map((x, i) => x - b[i]);
const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
const unit = (a) => a.map((x) => x / Math.sqrt(dot(a, a)));
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
function lookAt(eye, target) {
  const z = unit(sub(target, eye));
  const x = unit(cross(z, [0, 0, 1]));
  const y = cross(z, x);
  return [...[x, y, z].map((r) => [...r, -dot(r, eye)]), [0, 0, 0, 1]];
}

const work = mkdtempSync(join(tmpdir(), 'kinsweep-web-cloud-'));
const file = (name, doc) => {
  const path = join(work, name);
  writeFileSync(path, JSON.stringify(doc));
  return path;
};
// The depth sensor looks over the robot at the table and the wall; the view camera from the front.
const sensor = file('sensor.json', {
  intrinsics: { fx: 300, fy: 300, cx: 159.5, cy: 119.5, width: 320, height: 240 },
  T_camera_root: lookAt([-1.8, -2.4, 2.4], [0.4, 0.2, 0.7]),
});
const view = file('view.json', {
  intrinsics: { fx: 700, fy: 700, cx: 399.5, cy: 299.5, width: 800, height: 600 },
  T_camera_root: lookAt([2.6, -2.2, 1.7], [0.2, 0.1, 0.9]),
});
const state = file('state.json', { joints: { left_arm_j1: { position: 0.4 }, right_arm_j2: { position: 0.5 } } });
const depth = join(work, 'depth.png');
const render = spawnSync(cli, ['render', model, '--state', state, '--camera', sensor, '--out', join(work, 'rgb.png'),
  '--depth-out', depth], { encoding: 'utf8' });
check(render.status === 0, `kinsweep render failed: ${render.stderr}`);

let server = null;
let browser = null;
function startServer() {
  return new Promise((resolve, reject) => {
    server = spawn(cli, ['serve', model, '--camera', view, '--depth', depth, '--sensor', sensor, '--port', '0'],
      { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    const timer = setTimeout(() => reject(new Error(`server did not start: ${err}`)), 30000);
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

async function main() {
  const url = await startServer();
  const info = await (await fetch(`${url}api/model`)).json();
  check(info.cloud && info.cloud.points > 1000, `no cloud in /api/model: ${JSON.stringify(info.cloud)}`);
  check(info.cloud.self_filtered > 0, 'the robot\'s own points must be filtered');
  const bytes = await (await fetch(`${url}api/cloud`)).arrayBuffer();
  check(bytes.byteLength === 12 * info.cloud.points, `/api/cloud: ${bytes.byteLength} bytes for ${info.cloud.points} points`);
  console.log(`cloud: ${info.cloud.points_read} read, ${info.cloud.self_filtered} the robot's own, ` +
    `${info.cloud.points_kept} kept, ${info.cloud.points} shown, ${info.cloud.cells} cells`);

  browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.kinsweep?.ready, null, { timeout: 30000 });
  await page.evaluate(() => window.kinsweep.setPositions({ left_arm_j1: 0.4, right_arm_j2: 0.5 }, { right_arm_j2: -1.5 }));

  const stats = await page.evaluate(() => window.kinsweep.cloudStats());
  check(stats.points === info.cloud.points, `the scene holds ${stats.points} cloud points, the server sent ${info.cloud.points}`);
  check(stats.markers >= 1, 'no nearest cloud point marked');
  // Colours: the ramp is in use at both ends, points near the arms red, the far wall blue.
  check(stats.red > 0 && stats.blue > 0, `cloud colours: ${stats.red} red, ${stats.blue} blue points`);
  console.log(`page: ${stats.points} points drawn, ${stats.red} red, ${stats.blue} blue, ${stats.markers} marked`);
  const nearText = await page.locator('#cloud-min').textContent();
  check(/cloud: nearest \d/.test(nearText), `cloud distance not shown: ${nearText}`);
  const listed = await page.locator('#cloud-nearest li').count();
  check(listed === stats.markers, `${listed} bodies listed, ${stats.markers} marked`);

  // Hiding the cloud hides the points.
  await page.click('#show-cloud');
  check((await page.evaluate(() => window.kinsweep.cloudStats())).visible === false, 'the cloud toggle did not hide it');
  await page.click('#show-cloud');
  await page.evaluate(() => window.kinsweep.idle());
  check(pageErrors.length === 0, `page errors: ${pageErrors.join('; ')}`);
  const shot = join(outDir, 'web_cloud.png');
  await page.waitForTimeout(300);
  await page.screenshot({ path: shot });
  console.log(`screenshot: ${shot}`);
  console.log('passed');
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
