// End-to-end test of `meshfit view` in a real browser: Debian's chromium, driven by playwright-core.
// Starts the server on a free port, opens the page, adds a user corner by clicking the mesh, checks
// through the API that the layout changed, removes the corner by clicking it, tries to remove a
// corner the segmentation placed (refused: the page shows the server's reason), undoes, downloads
// the layout, takes a screenshot and checks it is not blank, and stops the server with SIGTERM.
//
// node view_browser_test.mjs --meshfit EXE --web WEB_DIR --mesh MESH --screenshot OUT.png [--chromium PATH]

import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: {
    meshfit: { type: 'string' }, web: { type: 'string' }, mesh: { type: 'string' },
    screenshot: { type: 'string' }, chromium: { type: 'string', default: '/usr/bin/chromium' },
  },
});
for (const key of ['meshfit', 'web', 'mesh', 'screenshot']) if (!args[key]) fail(`missing --${key}`);

let passed = 0;
function fail(message) {
  console.error(`view_browser_test: FAILED: ${message}`);
  process.exitCode = 1;
  throw new Error(message);
}
function check(condition, what) {
  if (!condition) fail(what);
  ++passed;
  console.log(`ok: ${what}`);
}

// What CI needs is installed by scripts/setup; say so instead of skipping.
if (!existsSync(args.chromium)) fail(`no chromium at ${args.chromium}: run scripts/setup (it installs Debian's chromium)`);
if (!existsSync(args.mesh)) fail(`no mesh ${args.mesh}: run scripts/setup (it fetches the dev corpus)`);
let chromium;
try {
  ({ chromium } = createRequire(resolve(args.web, 'package.json'))('playwright-core'));
} catch (e) {
  fail(`playwright-core is not installed in ${args.web}/node_modules: run scripts/setup (it runs npm ci there): ${e.message}`);
}

// The server, on a port it picks; the address is on its stdout.
function startServer() {
  const child = spawn(args.meshfit, ['view', args.mesh, '--port', '0', '--open-timeout', '60'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let err = '';
  child.stderr.on('data', (d) => { err += d; });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  const url = new Promise((resolve, reject) => {
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) resolve(m[1]);
    });
    exited.then(({ code }) => reject(new Error(`meshfit view exited (${code}) before serving: ${err}`)));
  });
  return { child, url, exited };
}

const server = startServer();
let browser;
try {
  const url = await server.url;
  const api = async (path) => {
    const r = await fetch(new URL(path, url));
    return { status: r.status, text: await r.text() };
  };
  const session = async () => JSON.parse((await api('/api/session')).text);

  browser = await chromium.launch({
    executablePath: args.chromium,
    // No GPU here: WebGL runs on SwiftShader.
    args: ['--no-sandbox', '--headless=new', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({ viewport: { width: 1100, height: 750 }, acceptDownloads: true });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url);
  await page.waitForSelector('body[data-state="ready"]', { timeout: 60000 });
  check(pageErrors.length === 0, `the page loads without errors ${pageErrors.join('; ')}`);

  const layout0 = (await api('/api/layout.json')).text;
  const s0 = await session();
  const box = await page.locator('#canvas').boundingBox();
  const center = [box.x + box.width / 2, box.y + box.height / 2];
  const waitRevision = (r) => page.waitForSelector(`body[data-state="ready"][data-revision="${r}"]`, { timeout: 45000 });

  // Given the page, when the mesh is clicked in the middle of the view, then a user corner is added.
  // The first frames may still be settling the camera after "ready": poll the pick for a while.
  const pickCenter = () => page.evaluate(([x, y]) => window.meshfit.view.pick(x, y)?.kind ?? null, [box.width / 2, box.height / 2]);
  let hitAtCenter = await pickCenter();
  for (let i = 0; i < 100 && hitAtCenter !== 'surface'; ++i) {
    await page.waitForTimeout(100);
    hitAtCenter = await pickCenter();
  }
  check(hitAtCenter === 'surface', `the middle of the view shows the surface (got ${hitAtCenter})`);
  await page.mouse.click(...center);
  await waitRevision(s0.revision + 1);
  const s1 = await session();
  check(s1.user_corners === 1 && s1.edits === 1, 'clicking the surface adds one user corner, one edit');
  const layout1 = (await api('/api/layout.json')).text;
  check(layout1 !== layout0, 'the layout changed');
  const edits = JSON.parse((await api('/api/edits.json')).text);
  check(edits.format === 'meshfit-edits/1' && edits.edits.length === 1 && edits.edits[0].op === 'add_corner', 'the edit script records add_corner');

  // When the user corner (now under the pointer) is clicked, it is removed.
  await page.mouse.click(...center);
  await waitRevision(s0.revision + 2);
  const s2 = await session();
  check(s2.user_corners === 0 && s2.edits === 2, 'clicking the user corner removes it');

  // A corner the segmentation placed cannot be removed: the page shows why, nothing changes.
  const auto = await page.evaluate(() => {
    const v = window.meshfit.view;
    for (const c of v.layout.corners) {
      if (c.user) continue;
      const [x, y] = v.screenPosition(c.position);
      const hit = v.pick(x, y);
      if (hit?.kind === 'corner' && hit.id === c.id) return [x, y];
    }
    return null;
  });
  check(auto !== null, 'a corner placed by the segmentation is visible');
  await page.mouse.click(box.x + auto[0], box.y + auto[1]);
  await page.waitForSelector('#message.error', { timeout: 45000 });
  const message = await page.locator('#message').textContent();
  check(/placed by the segmentation/.test(message), `a refused edit shows the server's reason: "${message}"`);
  check((await session()).revision === s2.revision, 'the refused edit changed nothing');

  // Undo twice: back to the start.
  await page.click('#command-undo');
  await waitRevision(s2.revision + 1);
  check((await session()).user_corners === 1, 'undo brings the corner back');
  await page.click('#command-undo');
  await waitRevision(s2.revision + 2);
  check((await api('/api/layout.json')).text === layout0, 'undo again gives the first layout back');

  // The layout download.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#command-download-layout')]);
  const downloaded = JSON.parse(readFileSync(await download.path(), 'utf8'));
  check(downloaded.format === 'meshfit-layout/1' && downloaded.patches.length > 0, 'the layout downloads as meshfit-layout/1');

  // The picture is not blank: many different pixels.
  await page.locator('#canvas').screenshot({ path: args.screenshot });
  const png = readFileSync(args.screenshot).toString('base64');
  const stats = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, img.width, img.height).data;
    let sum = 0, sum2 = 0, notWhite = 0;
    const n = d.length / 4;
    for (let i = 0; i < d.length; i += 4) {
      const l = (d[i] + d[i + 1] + d[i + 2]) / 3;
      sum += l;
      sum2 += l * l;
      if (l < 250) ++notWhite;
    }
    return { variance: sum2 / n - (sum / n) ** 2, covered: notWhite / n };
  }, png);
  check(stats.variance > 100 && stats.covered > 0.05, `the screenshot is not blank (variance ${stats.variance.toFixed(0)}, ${(100 * stats.covered).toFixed(1)}% drawn)`);
  check(pageErrors.length === 0, `no page errors ${pageErrors.join('; ')}`);
} finally {
  await browser?.close();
  server.child.kill('SIGTERM');
}
const { code, signal } = await server.exited;
check(code === 0, `SIGTERM stops the server with exit 0 (got ${code ?? signal})`);
console.log(`${passed} passed, 0 failed`);
