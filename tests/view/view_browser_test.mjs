// End-to-end test of `meshfit view` in a real browser: Debian's chromium, driven by playwright-core.
// Starts the server on a free port, opens the page, adds a user corner by clicking the mesh (the
// segmentation runs again), checks through the API that the layout changed, removes the corner by
// clicking it, tries to remove a corner the segmentation placed (refused: the page shows the
// server's reason), undoes, downloads the layout; merges two triangle patches by clicking them,
// drags a corner, fits, shows the fitted surfaces and their statistics on hover, downloads the
// STEP file and checks it with the export tests' read-back (view_cad_check), takes a screenshot
// and checks it is not blank, and stops the server with SIGTERM. Every wait polls a condition.
//
// node view_browser_test.mjs --meshfit EXE --cad-check EXE --web WEB_DIR --mesh MESH --screenshot OUT.png [--chromium PATH]

import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: {
    meshfit: { type: 'string' }, 'cad-check': { type: 'string' }, web: { type: 'string' }, mesh: { type: 'string' },
    screenshot: { type: 'string' }, chromium: { type: 'string', default: '/usr/bin/chromium' },
  },
});
for (const key of ['meshfit', 'cad-check', 'web', 'mesh', 'screenshot']) if (!args[key]) fail(`missing --${key}`);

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
const work = mkdtempSync(join(tmpdir(), 'meshfit-view-test-'));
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

  // Changes finish (applied or refused) one by one; the page counts them.
  const changes = async () => Number(await page.evaluate(() => document.body.dataset.changes));
  const waitChanges = (n) => page.waitForSelector(`body[data-state="ready"][data-changes="${n}"]`, { timeout: 60000 });
  const layout = async () => JSON.parse((await api('/api/layout')).text);
  const lastMessage = () => page.locator('#message').textContent();

  // Where on the canvas a pick finds this patch's surface (the centroid of one of its faces), or null.
  const patchOnScreen = (id) => page.evaluate((id) => {
    const v = window.meshfit.view;
    const pos = v.objects.patches.geometry.attributes.position.array;
    const rect = v.canvas.getBoundingClientRect();
    for (let f = 0; f < v.facePatch.length; f += 7) {
      if (v.facePatch[f] !== id) continue;
      const c = [0, 1, 2].map((k) => (pos[9 * f + k] + pos[9 * f + 3 + k] + pos[9 * f + 6 + k]) / 3);
      const [x, y] = v.screenPosition(c);
      if (x < 5 || y < 5 || x > rect.width - 5 || y > rect.height - 5) continue;
      const hit = v.pick(x, y);
      if (hit?.kind === 'surface' && hit.patch?.id === id) return [x, y];
    }
    return null;
  }, id);

  // Merge: with the merge tool, click two neighbouring triangle patches. The library may refuse a
  // pair (a quad that would be invalid): then the page says why, and the next pair is tried.
  await page.click('#tool-merge');
  const l0 = await layout();
  const byId = new Map(l0.patches.map((p) => [p.id, p]));
  const pairs = [];
  for (const p of l0.patches)
    for (const n of p.neighbours)
      if (n !== null && p.id < n && p.kind === 'triangle' && byId.get(n).kind === 'triangle') pairs.push([p.id, n]);
  check(pairs.length > 0, `the segmentation has neighbouring triangle patches (${pairs.length} pairs)`);
  let merged = null;
  const refusedMerges = [];
  for (const [a, b] of pairs) {
    const pa = await patchOnScreen(a), pb = await patchOnScreen(b);
    if (!pa || !pb) continue;
    const before = await session();
    const n = await changes();
    await page.mouse.click(box.x + pa[0], box.y + pa[1]);
    await page.mouse.click(box.x + pb[0], box.y + pb[1]);
    await waitChanges(n + 1);
    const after = await session();
    if (after.revision === before.revision + 1) {
      merged = { a, b, before, after };
      break;
    }
    refusedMerges.push(await lastMessage());
    if (refusedMerges.length >= 6) break;
  }
  check(merged !== null, `clicking two neighbouring triangles merges them (refused before: ${refusedMerges.join(' | ')})`);
  check(merged.after.layout.patches.quads === merged.before.layout.patches.quads + 1 &&
        merged.after.layout.patches.triangles === merged.before.layout.patches.triangles - 2, 'one quad more, two triangles fewer');
  check((await api(`/api/patches/${merged.b}`)).status === 404 && JSON.parse((await api(`/api/patches/${merged.a}`)).text).kind === 'quad',
    `patch ${merged.a} is the quad, patch ${merged.b} is gone`);

  // Drag a corner: press on a corner placed by the segmentation, move over the surface, release.
  // A move the library refuses (a curve it cannot route) shows why; another corner or direction is tried.
  await page.click('#tool-move');
  const candidates = await page.evaluate(() => {
    const v = window.meshfit.view;
    const rect = v.canvas.getBoundingClientRect();
    const out = [];
    for (const c of v.layout.corners) {
      const [x, y] = v.screenPosition(c.position);
      const hit = v.pick(x, y);
      if (hit?.kind !== 'corner' || hit.id !== c.id) continue;
      for (const [dx, dy] of [[18, 0], [0, 18], [-18, 0], [0, -18]]) {
        const t = v.pick(x + dx, y + dy, true);
        if (t?.kind === 'surface' && x + dx > 0 && y + dy > 0 && x + dx < rect.width && y + dy < rect.height) out.push({ id: c.id, vertex: c.vertex, from: [x, y], to: [x + dx, y + dy] });
      }
    }
    return out;
  });
  check(candidates.length > 0, `corners to drag are visible (${candidates.length} tries possible)`);
  let dragged = null;
  const refusedMoves = [];
  for (const c of candidates.slice(0, 12)) {
    const before = await session();
    const n = await changes();
    await page.mouse.move(box.x + c.from[0], box.y + c.from[1]);
    await page.mouse.down();
    await page.mouse.move(box.x + c.to[0], box.y + c.to[1], { steps: 6 });
    await page.mouse.up();
    await waitChanges(n + 1);
    if ((await session()).revision === before.revision + 1) {
      dragged = c;
      break;
    }
    refusedMoves.push(await lastMessage());
  }
  check(dragged !== null, `dragging a corner moves it (refused before: ${refusedMoves.join(' | ')})`);
  const movedCorner = (await layout()).corners.find((c) => c.id === dragged.id);
  check(movedCorner && movedCorner.vertex !== dragged.vertex, `corner ${dragged.id} is on another vertex (${dragged.vertex} -> ${movedCorner?.vertex})`);
  let n;
  const script = JSON.parse((await api('/api/edits.json')).text);
  const ops = script.edits.map((e) => e.op);
  check(ops.includes('merge') && ops[ops.length - 1] === 'move_corner', `the edit script records the merge and the move (${ops.join(', ')})`);

  // Split and reroute through the page: the two picks of each tool make an operation the server
  // reads (applied, or refused by the library with its reason, never malformed); undone if applied.
  const status = () => page.evaluate(() => document.body.dataset.status);
  for (const [tool, what] of [['split', 'split a patch between two boundary points'], ['reroute', 're-route a curve through a point']]) {
    await page.click(`#tool-${tool}`);
    const l = await layout();
    let spots = null;
    for (const p of l.patches) {
      const at = await page.evaluate((id) => {
        // Two faces of the patch far apart on the screen.
        const v = window.meshfit.view;
        const pos = v.objects.patches.geometry.attributes.position.array;
        const found = [];
        for (let f = 0; f < v.facePatch.length; f += 5) {
          if (v.facePatch[f] !== id) continue;
          const c = [0, 1, 2].map((k) => (pos[9 * f + k] + pos[9 * f + 3 + k] + pos[9 * f + 6 + k]) / 3);
          const [x, y] = v.screenPosition(c);
          const hit = v.pick(x, y);
          if (hit?.kind === 'surface' && hit.patch?.id === id) found.push([x, y]);
        }
        if (found.length < 2) return null;
        let best = [found[0], found[1]], far = 0;
        for (const a of found) for (const b of found) {
          const d = Math.hypot(a[0] - b[0], a[1] - b[1]);
          if (d > far) far = d, best = [a, b];
        }
        return far > 40 ? best : null;
      }, p.id);
      if (at) { spots = at; break; }
    }
    check(spots !== null, `a patch is big enough on the screen to ${what}`);
    const before = await session();
    n = await changes();
    await page.mouse.click(box.x + spots[0][0], box.y + spots[0][1]);
    await page.mouse.click(box.x + spots[1][0], box.y + spots[1][1]);
    await waitChanges(n + 1);
    const st = await status();
    check(st === '200' || st === '422', `the page's ${tool} is an operation the server reads (HTTP ${st}: "${await lastMessage()}")`);
    const after = await session();
    check(after.revision === before.revision + (st === '200' ? 1 : 0), `${tool}: applied or refused, nothing in between`);
    if (st === '200') {
      n = await changes();
      await page.click('#command-undo');
      await waitChanges(n + 1);
    }
  }

  // Fit with 6 control points; the surfaces can be shown by deviation; a patch's statistics on hover.
  await page.fill('#fit-control-points', '6');
  await page.fill('#fit-corrections', '3');
  await page.fill('#fit-relaxation', '1.5');
  n = await changes();
  await page.click('#fit-run');
  await waitChanges(n + 1);
  check((await page.evaluate(() => document.body.dataset.fit)) === 'fresh', `the fit is done: "${await lastMessage()}"`);
  const fitText = (await api('/api/fit')).text;
  const fit = JSON.parse(fitText);
  check(fit.options.corrections === 3 && fit.corrections >= 1 && fit.corrections <= 3,
    `the panel's parameter corrections reach the fit: at most ${fit.options.corrections}, ${fit.corrections} done`);
  check(fit.options.relaxation === 1.5, `the panel's relaxation reaches the fit: ${fit.options.relaxation}`);
  check(fit.options.walk === true && (await page.textContent('#fit-summary')).includes('triangles joined through quads'),
    `the panel's walk option reaches the fit and its summary: ${JSON.stringify(fit.quadrangulation)}`);
  check(fit.control_points === 6 && fit.per_patch.length === fit.patches && fit.c0_gap === 0,
    `the fit has statistics for each of its ${fit.patches} patches, max deviation ${fit.deviation.max.toPrecision(3)}`);
  check(await page.isEnabled('#show-fit'), 'the fitted surfaces can be shown');
  await page.check('#show-fit');
  check(await page.isVisible('#fit-legend'), 'with the deviation legend');
  let hover = '';
  for (let i = 0; i < 50 && !/fitted patch \d+/.test(hover); ++i) {
    await page.mouse.move(center[0] + (i % 7) * 9 - 27, center[1] + Math.floor(i / 7) * 9 - 27);
    await page.waitForTimeout(50);
    hover = await page.locator('#hover').textContent();
  }
  check(/fitted patch \d+/.test(hover) && /max deviation/.test(hover), `hovering the fitted surfaces shows the patch's statistics: "${hover.replace(/\n/g, ' / ')}"`);

  // The STEP download, read back as the export tests do.
  check(await page.isEnabled('#command-download-step'), 'the STEP download is offered');
  const [stepDownload] = await Promise.all([page.waitForEvent('download'), page.click('#command-download-step')]);
  const stepPath = join(work, 'fit.step');
  await stepDownload.saveAs(stepPath);
  writeFileSync(join(work, 'fit.json'), fitText);
  const checked = spawnSync(args['cad-check'], [stepPath, args.mesh, join(work, 'fit.json')], { encoding: 'utf8' });
  process.stdout.write(checked.stdout);
  check(checked.status === 0, `the downloaded STEP file reads back valid, one face per patch, within the fit's deviation ${checked.stderr}`);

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
  rmSync(work, { recursive: true, force: true });
}
const { code, signal } = await server.exited;
check(code === 0, `SIGTERM stops the server with exit 0 (got ${code ?? signal})`);
console.log(`${passed} passed, 0 failed`);
