// End-to-end test of `meshfit view` in a real browser: Debian's chromium, driven by playwright-core.
// Starts the server on a free port, opens the page, adds a user corner by clicking the mesh (the
// patches around it are rebuilt, the rest kept), checks through the API that the layout changed, removes the corner by
// clicking it, tries to remove a corner the segmentation placed (refused: the page shows the
// server's reason), undoes, downloads the layout; merges two triangle patches by clicking them,
// drags a corner (its move region shown, the preview and the move snapped to it), splits a patch
// and re-routes a curve by clicking (each on a target the server is first seen to accept through
// the API, and then required to apply), sees where a move and a re-route land other than asked
// and the place a refusal names marked, fits, shows the fitted
// surfaces and their statistics on hover, downloads the STEP file and checks it with the export
// tests' read-back (view_cad_check), takes a screenshot and checks it is not blank, and stops the
// server with SIGTERM. Every wait polls a condition.
//
// Click targets are computed here, from the camera's field of view and pose read from the page
// and a ray cast against the layout's cut mesh; the page's screenPosition and pick must agree
// with them at every target clicked.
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
  // A memory budget of 4 GB, so that the fit panel's bound on the control points is below 200.
  const child = spawn(args.meshfit, ['view', args.mesh, '--port', '0', '--open-timeout', '60', '--memory-budget', '4'], { stdio: ['ignore', 'pipe', 'pipe'] });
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

  // Curves are drawn 2.5 px wide on the screen (wide lines whose width is in the canvas's pixels).
  const curveLines = await page.evaluate(() => {
    const v = window.meshfit.view, m = v.objects.curves.material, r = v.canvas.getBoundingClientRect(), res = m.uniforms.resolution.value;
    return { wide: m.isScreenLines === true, width: m.uniforms.linewidth.value, resolution: [res.x, res.y], canvas: [r.width, r.height],
             segments: v.objects.curves.geometry.userData.segments, points: v.layout.curves.reduce((n, c) => n + c.positions.length - 1, 0) };
  });
  check(curveLines.wide && curveLines.width === 2.5 && curveLines.resolution.every((x, i) => x === curveLines.canvas[i]) && curveLines.segments === curveLines.points,
    `the layout's ${curveLines.segments} curve segments are drawn 2.5 px wide: ${JSON.stringify(curveLines)}`);

  const layout0 = (await api('/api/layout.json')).text;
  const s0 = await session();
  const box = await page.locator('#canvas').boundingBox();
  const center = [box.x + box.width / 2, box.y + box.height / 2];
  const waitRevision = (r) => page.waitForSelector(`body[data-state="ready"][data-revision="${r}"]`, { timeout: 45000 });
  // Changes finish (applied or refused) one by one; the page counts them.
  const changes = async () => Number(await page.evaluate(() => document.body.dataset.changes));
  const waitChanges = (n) => page.waitForSelector(`body[data-state="ready"][data-changes="${n}"]`, { timeout: 60000 });
  // The layout (an array bundle: "MFBUNDLE", the JSON's length, the JSON padded to 4 bytes, the
  // arrays), read here on its own: each curve's points as `xyz`, the cut's positions (the mesh's,
  // then the ones the cut adds), triangles and face_patch as typed arrays.
  const layout = async () => {
    const [r, m] = await Promise.all([fetch(new URL('/api/layout', url)), api('/api/mesh')]);
    const bytes = Buffer.from(await r.arrayBuffer());
    if (r.headers.get('content-type') !== 'application/vnd.meshfit.bundle' || bytes.toString('latin1', 0, 8) !== 'MFBUNDLE') fail(`GET /api/layout is not an array bundle (${r.headers.get('content-type')})`);
    const n = bytes.readUInt32LE(8), start = 12 + 4 * Math.ceil(n / 4);
    const l = JSON.parse(bytes.toString('utf8', 12, 12 + n));
    const array = (name, Type) => {
      const a = l.arrays[name];
      return new Type(bytes.buffer.slice(bytes.byteOffset + start + a.offset, bytes.byteOffset + start + a.offset + 4 * a.count));
    };
    const points = array('curve_points', Float32Array);
    for (const c of l.curves) c.xyz = points.subarray(3 * c.points[0], 3 * (c.points[0] + c.points[1]));
    const mesh = JSON.parse(m.text), base = decode(mesh.positions, Float32Array), added = array('cut_added_positions', Float32Array);
    if (mesh.hash !== l.hash || l.cut.base_vertices !== base.length / 3) fail(`the layout (mesh ${l.hash}, ${l.cut.base_vertices} vertices of it) is not on the mesh (${mesh.hash}, ${base.length / 3})`);
    const positions = new Float32Array(base.length + added.length);
    positions.set(base);
    positions.set(added, base.length);
    // The cut's faces: the mesh's in order, each split face replaced by its pieces.
    const meshTri = decode(mesh.triangles, Uint32Array), split = array('cut_split_faces', Uint32Array), ends = array('cut_split_ends', Uint32Array);
    const pieces = array('cut_split_triangles', Uint32Array), triangles = [];
    for (let f = 0, k = 0; 3 * f < meshTri.length; ++f) {
      if (split[k] === f) triangles.push(...pieces.subarray(3 * (k ? ends[k - 1] : 0), 3 * ends[k++]));
      else triangles.push(meshTri[3 * f], meshTri[3 * f + 1], meshTri[3 * f + 2]);
    }
    if (triangles.length !== 3 * l.cut.faces) fail(`the layout's cut has ${l.cut.faces} faces, its arrays make ${triangles.length / 3}`);
    l.cut = { ...l.cut, positions, triangles: Uint32Array.from(triangles), face_patch: array('cut_face_patch', Int32Array) };
    return l;
  };
  const lastMessage = () => page.locator('#message').textContent();
  const status = () => page.evaluate(() => document.body.dataset.status);

  // Where a 3D point is on the canvas and what a click there hits, computed here from the page's
  // camera (its pose and field of view as numbers) and the layout's cut mesh: clicks aim at these
  // targets, and the page's own screenPosition and pick are checked against them, never trusted.
  const V = {
    sub: (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
    dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
    cross: (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
    dist: (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]),
    mix: (ps, ws) => [0, 1, 2].map((k) => ps.reduce((s, p, i) => s + ws[i] * p[k], 0)),
  };
  const decode = (b64, Type) => {
    const b = Buffer.from(b64, 'base64');
    return new Type(b.buffer.slice(b.byteOffset, b.byteOffset + b.length));
  };
  // The nearest point of a polyline to p: { point, d }.
  const nearestOnPolyline = (p, pts) => {
    let best = { point: pts[0], d: V.dist(p, pts[0]) };
    for (let i = 0; i + 1 < pts.length; ++i) {
      const ab = V.sub(pts[i + 1], pts[i]), len2 = V.dot(ab, ab);
      const t = len2 > 0 ? Math.min(1, Math.max(0, V.dot(V.sub(p, pts[i]), ab) / len2)) : 0;
      const q = V.mix([pts[i], ab], [1, t]);
      const d = V.dist(p, q);
      if (d < best.d) best = { point: q, d };
    }
    return best;
  };
  const geometry = async () => {
    const lay = await layout();
    const cam = await page.evaluate(() => {
      const v = window.meshfit.view, c = v.camera, r = v.canvas.getBoundingClientRect();
      return { type: c.type, fov: c.fov, zoom: c.zoom, near: c.near, far: c.far, view: c.view, filmOffset: c.filmOffset,
               world: Array.from(c.matrixWorld.elements), projection: Array.from(c.projectionMatrix.elements), width: r.width, height: r.height };
    });
    const W = cam.width, H = cam.height;
    // The lens: a symmetric perspective frustum from the vertical field of view and the canvas's
    // own aspect ratio; the page's projection matrix must be that one.
    const sy = 1 / Math.tan((cam.fov * Math.PI) / 360), sx = sy / (W / H);
    const lens = [sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, -(cam.far + cam.near) / (cam.far - cam.near), -1, 0, 0, (-2 * cam.far * cam.near) / (cam.far - cam.near), 0];
    const lensOff = Math.max(...lens.map((e, i) => Math.abs(e - cam.projection[i]) / Math.max(1, Math.abs(e))));
    check(cam.type === 'PerspectiveCamera' && cam.zoom === 1 && cam.view === null && cam.filmOffset === 0 && lensOff < 1e-6,
      `the page's projection is the perspective of its ${cam.fov}° field of view on the ${W}×${H} canvas (off by ${lensOff.toExponential(1)})`);
    // The pose: the camera's axes and position in the world (a rotation and a translation).
    const m = cam.world;
    const axes = [[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]], eye = [m[12], m[13], m[14]];
    const poseOff = Math.max(...[0, 1, 2].flatMap((i) => [0, 1, 2].map((j) => Math.abs(V.dot(axes[i], axes[j]) - (i === j ? 1 : 0)))));
    check(poseOff < 1e-6 && m[3] === 0 && m[7] === 0 && m[11] === 0 && m[15] === 1, `the camera's pose is a rotation and a translation (off by ${poseOff.toExponential(1)})`);

    const pos = lay.cut.positions, tri = lay.cut.triangles;
    const facePatch = lay.cut.face_patch;
    const nFaces = tri.length / 3;
    const vertex = (i) => [pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]];
    const corners3 = (f) => [vertex(tri[3 * f]), vertex(tri[3 * f + 1]), vertex(tri[3 * f + 2])];
    let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < pos.length; ++i) lo[i % 3] = Math.min(lo[i % 3], pos[i]), hi[i % 3] = Math.max(hi[i % 3], pos[i]);
    const diagonal = V.dist(lo, hi);
    // The corners are drawn as spheres 10 px across on the screen (user corners 35 % larger):
    // radius 5 px times the world size of a pixel at the sphere's distance from the eye; a click
    // on one picks it.
    const perPixel = (2 * Math.tan((cam.fov * Math.PI) / 360)) / H;
    const r = (c) => 5 * perPixel * V.dist(eye, c);
    const spheres = [...lay.corners.map((c) => ({ center: c.position, radius: r(c.position), corner: c.id })),
                     ...lay.user_corners.map((u) => ({ center: u.at, radius: 1.35 * r(u.at), user: u.index }))];
    const curves = new Map(lay.curves.map((c) => {
      const p = c.xyz;
      const pts = [];
      for (let i = 0; i + 2 < p.length; i += 3) pts.push([p[i], p[i + 1], p[i + 2]]);
      return [c.id, { ...c, pts }];
    }));
    const key = (p) => `${p[0]},${p[1]},${p[2]}`;
    const atPosition = new Map();   // the cut's vertices at a position (a curve's vertices are there once per side)
    for (let i = 0; i < pos.length / 3; ++i) {
      const k = key(vertex(i));
      if (!atPosition.has(k)) atPosition.set(k, []);
      atPosition.get(k).push(i);
    }
    const facesOf = Array.from({ length: pos.length / 3 }, () => []);
    for (let f = 0; f < nFaces; ++f) for (let k = 0; k < 3; ++k) facesOf[tri[3 * f + k]].push(f);

    const project = (p) => {
      const d = V.sub(p, eye);
      const x = V.dot(axes[0], d), y = V.dot(axes[1], d), w = -V.dot(axes[2], d);
      return [((sx * x) / w + 1) / 2 * W, ((1 - (sy * y) / w) / 2) * H, w];
    };
    // The world length of one pixel at p's depth.
    const pixel = (p) => (2 * project(p)[2]) / (sy * H);
    // The ray through canvas point (x, y): eye + t·dir, t the depth along the view axis.
    const rayAt = (x, y) => {
      const c = [(2 * x / W - 1) / sx, (1 - 2 * y / H) / sy, -1];
      return [0, 1, 2].map((k) => axes[0][k] * c[0] + axes[1][k] * c[1] + axes[2][k] * c[2]);
    };
    // The first thing a click at (x, y) hits: a corner's sphere (unless surfaceOnly) or a face of the cut.
    const hitAt = (x, y, surfaceOnly = false) => {
      const dir = rayAt(x, y);
      let best = null;
      for (let f = 0; f < nFaces; ++f) {   // Möller–Trumbore
        const [a, b, c] = corners3(f);
        const e1 = V.sub(b, a), e2 = V.sub(c, a), pv = V.cross(dir, e2), det = V.dot(e1, pv);
        if (Math.abs(det) < 1e-20) continue;
        const tv = V.sub(eye, a), u = V.dot(tv, pv) / det;
        if (u < 0 || u > 1) continue;
        const qv = V.cross(tv, e1), w = V.dot(dir, qv) / det;
        if (w < 0 || u + w > 1) continue;
        const t = V.dot(e2, qv) / det;
        if (t > 0 && (!best || t < best.t)) best = { t, kind: 'surface', face: f, patch: facePatch[f] };
      }
      if (!surfaceOnly)
        for (const s of spheres) {
          const oc = V.sub(eye, s.center), a = V.dot(dir, dir), b = V.dot(oc, dir), c = V.dot(oc, oc) - s.radius ** 2;
          const disc = b * b - a * c;
          if (disc < 0) continue;
          const t = (-b - Math.sqrt(disc)) / a;
          if (t > 0 && (!best || t < best.t)) best = { t, kind: s.corner !== undefined ? 'corner' : 'user_corner', id: s.corner ?? s.user };
        }
      if (best) best.point = V.mix([eye, dir], [1, best.t]);
      return best;
    };
    // Where a click hits face f at its point p, also a pixel and a half around it (so that rounding
    // the pointer's position cannot change what is hit), on a face not seen edge-on; or null.
    const surfaceTarget = (p, f) => {
      const [x, y] = project(p);
      if (x < 5 || y < 5 || x > W - 5 || y > H - 5) return null;
      const [a, b, c] = corners3(f), n = V.cross(V.sub(b, a), V.sub(c, a)), dir = rayAt(x, y);
      if (Math.abs(V.dot(n, dir)) < 0.3 * Math.hypot(...n) * Math.hypot(...dir)) return null;
      const h = hitAt(x, y);
      if (h?.face !== f || V.dist(h.point, p) > 1e-4 * diagonal) return null;
      for (const [dx, dy] of [[1.5, 0], [-1.5, 0], [0, 1.5], [0, -1.5]]) if (hitAt(x + dx, y + dy)?.face !== f) return null;
      return [x, y];
    };
    // Where a click picks corner `id` (at its centre and a pixel around it), or null.
    const cornerTarget = (c) => {
      const [x, y] = project(c.position);
      if (x < 5 || y < 5 || x > W - 5 || y > H - 5) return null;
      for (const [dx, dy] of [[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1]]) {
        const h = hitAt(x + dx, y + dy);
        if (h?.kind !== 'corner' || h.id !== c.id) return null;
      }
      return [x, y];
    };
    // Checks the page at a target: its screenPosition of p and what its pick finds at (x, y).
    const onPage = async (what, p, [x, y], expect) => {
      const got = await page.evaluate(([p, x, y]) => {
        const v = window.meshfit.view;
        const h = v.pick(x, y);
        return { at: v.screenPosition(p), hit: h && { kind: h.kind, id: h.id, patch: h.patch?.id, point: h.point } };
      }, [p, x, y]);
      const off = Math.hypot(got.at[0] - x, got.at[1] - y);
      const h = got.hit;
      const same = h?.kind === expect.kind && (expect.kind === 'surface'
        ? h.patch === expect.patch && V.dist(h.point, p) <= 0.1 * pixel(p) : h.id === expect.id);
      const picked = h && { ...h, point: undefined, ...(h.point && { off: V.dist(h.point, p) }) };
      check(off < 0.25 && same, `${what} at (${x.toFixed(1)}, ${y.toFixed(1)}): the page's screenPosition is ${off.toFixed(3)} px from it, ` +
        `its pick there finds ${JSON.stringify(picked)} (expected ${JSON.stringify(expect)}${expect.kind === 'surface' ? `, within ${(0.1 * pixel(p)).toExponential(1)}` : ''})`);
    };
    return { lay, diagonal, project, pixel, hitAt, surfaceTarget, cornerTarget, onPage, curves, facePatch, nFaces, corners3, vertex, tri, atPosition, facesOf, key };
  };

  // Given the page, when the mesh is clicked in the middle of the view, then a user corner is added.
  // The first frames may still be settling the camera after "ready": poll the pick for a while.
  const pickCenter = () => page.evaluate(([x, y]) => window.meshfit.view.pick(x, y)?.kind ?? null, [box.width / 2, box.height / 2]);
  let hitAtCenter = await pickCenter();
  for (let i = 0; i < 100 && hitAtCenter !== 'surface'; ++i) {
    await page.waitForTimeout(100);
    hitAtCenter = await pickCenter();
  }
  check(hitAtCenter === 'surface', `the middle of the view shows the surface (got ${hitAtCenter})`);
  let g = await geometry();
  check(g.hitAt(box.width / 2, box.height / 2)?.kind === 'surface', 'and so does the independent projection');
  await page.mouse.click(...center);
  await waitRevision(s0.revision + 1);
  const s1 = await session();
  check(s1.user_corners === 1 && s1.edits === 1, 'clicking the surface adds one user corner, one edit');
  const layout1 = (await api('/api/layout.json')).text;
  check(layout1 !== layout0, 'the layout changed');
  const edits = JSON.parse((await api('/api/edits.json')).text);
  check(edits.format === 'meshfit-edits/1' && edits.edits.length === 1 && edits.edits[0].op === 'add_corner', 'the edit script records add_corner');
  // The corner is a local edit: the page says which patches were rebuilt, the others are as they were.
  const added = await page.locator('#message').textContent();
  const rebuilt = /corner (\d+) added; patches ([\d, ]+) rebuilt as ([\d, ]+), the rest kept/.exec(added);
  check(rebuilt !== null, `the page says the corner was added locally: "${added}"`);
  if (rebuilt) {
    const replaced = new Set(rebuilt[2].split(', ').map(Number));
    const sides = (doc) => new Map(JSON.parse(doc).patches.map((p) => [p.id, JSON.stringify(p.sides)]));
    const before = sides(layout0), after = sides(layout1);
    const changed = [...before].filter(([id, s]) => !replaced.has(id) && after.get(id) !== s).map(([id]) => id);
    check(changed.length === 0 && before.size > replaced.size, `the patches the corner did not take are kept (changed: ${changed.join(', ')})`);
  }

  // When the user corner (now under the pointer) is clicked, it is removed.
  await page.mouse.click(...center);
  await waitRevision(s0.revision + 2);
  const s2 = await session();
  check(s2.user_corners === 0 && s2.edits === 2, 'clicking the user corner removes it');

  // A corner the segmentation placed cannot be removed: the page shows why, nothing changes.
  g = await geometry();
  let auto = null;
  for (const c of g.lay.corners) {
    const at = c.user ? null : g.cornerTarget(c);
    if (at) {
      auto = { c, at };
      break;
    }
  }
  check(auto !== null, 'a corner placed by the segmentation is visible');
  await g.onPage(`corner ${auto.c.id}`, auto.c.position, auto.at, { kind: 'corner', id: auto.c.id });
  await page.mouse.click(box.x + auto.at[0], box.y + auto.at[1]);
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

  // Where a click hits this patch (the centroid of one of its faces) in geometry g, or null.
  const patchOnScreen = (g, id) => {
    for (let f = 0; f < g.nFaces; f += 7) {
      if (g.facePatch[f] !== id) continue;
      const point = V.mix(g.corners3(f), [1 / 3, 1 / 3, 1 / 3]);
      const at = g.surfaceTarget(point, f);
      if (at) return { point, at };
    }
    return null;
  };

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
  g = await geometry();
  for (const [a, b] of pairs) {
    const ta = patchOnScreen(g, a), tb = patchOnScreen(g, b);
    if (!ta || !tb) continue;
    await g.onPage(`patch ${a}`, ta.point, ta.at, { kind: 'surface', patch: a });
    await g.onPage(`patch ${b}`, tb.point, tb.at, { kind: 'surface', patch: b });
    const [pa, pb] = [ta.at, tb.at];
    const before = await session();
    const n = await changes();
    const asked = [];
    const onRequest = (r) => asked.push(new URL(r.url()).pathname);
    page.on('request', onRequest);
    await page.mouse.click(box.x + pa[0], box.y + pa[1]);
    await page.mouse.click(box.x + pb[0], box.y + pb[1]);
    await waitChanges(n + 1);
    page.off('request', onRequest);
    const after = await session();
    if (after.revision === before.revision + 1) {
      merged = { a, b, before, after, asked };
      break;
    }
    refusedMerges.push(await lastMessage());
    if (refusedMerges.length >= 6) break;
  }
  check(merged !== null, `clicking two neighbouring triangles merges them (refused before: ${refusedMerges.join(' | ')})`);
  check(merged.after.layout.patches.quads === merged.before.layout.patches.quads + 1 &&
        merged.after.layout.patches.triangles === merged.before.layout.patches.triangles - 2, 'one quad more, two triangles fewer');
  // The page asks for what the merge changed only: the edit's answer is the session's summary, the
  // mesh and the tiles are the same (same hashes), the layout comes as one array bundle; the fit
  // limits (left out of the answer) are asked for once the edit is drawn.
  check(JSON.stringify(merged.asked) === JSON.stringify(['/api/edit', '/api/layout', '/api/fit/limits']),
    `after the merge the page fetched only the layout, then the fit limits (${merged.asked.join(', ')})`);
  check((await api(`/api/patches/${merged.b}`)).status === 404 && JSON.parse((await api(`/api/patches/${merged.a}`)).text).kind === 'quad',
    `patch ${merged.a} is the quad, patch ${merged.b} is gone`);

  // Drag a corner: press on a corner placed by the segmentation, move over the surface, release.
  // A move the library refuses (a curve it cannot route) shows why; another corner or direction is tried.
  await page.click('#tool-move');
  g = await geometry();
  const candidates = [];
  for (const c of g.lay.corners) {
    const from = g.cornerTarget(c);
    if (!from) continue;
    for (const [dx, dy] of [[18, 0], [0, 18], [-18, 0], [0, -18]]) {
      const to = [from[0] + dx, from[1] + dy];
      if (to[0] > 5 && to[1] > 5 && to[0] < box.width - 5 && to[1] < box.height - 5 && g.hitAt(...to, true)?.kind === 'surface') candidates.push({ id: c.id, vertex: c.vertex, position: c.position, from, to });
    }
  }
  check(candidates.length > 0, `corners to drag are visible (${candidates.length} tries possible)`);
  // While a corner is dragged, the page shows where it may go (the region the server gives) and
  // the preview snaps to the region's vertex nearest the pointer; the move asks for that vertex.
  const meshPositions = decode(JSON.parse((await api('/api/mesh')).text).positions, Float32Array);
  const meshVertex = (v) => [meshPositions[3 * v], meshPositions[3 * v + 1], meshPositions[3 * v + 2]];
  let dragged = null, regionShown = null;
  const refusedMoves = [];
  for (const c of candidates.slice(0, 12)) {
    await g.onPage(`corner ${c.id}`, c.position, c.from, { kind: 'corner', id: c.id });
    const before = await session();
    const n = await changes();
    const region = JSON.parse((await api(`/api/corners/${c.id}/region`)).text);
    const regionIds = Array.from(decode(region.vertices, Uint32Array));
    await page.mouse.move(box.x + c.from[0], box.y + c.from[1]);
    await page.mouse.down();
    await page.waitForFunction((id) => window.meshfit.view.objects.region?.userData.corner === id, c.id, { timeout: 10000 });
    await page.mouse.move(box.x + c.to[0], box.y + c.to[1], { steps: 6 });
    await page.waitForTimeout(100);
    const shown = await page.evaluate(() => {
      const v = window.meshfit.view, r = v.objects.region;
      return { corner: r.userData.corner, vertices: Array.from(r.userData.vertices), visible: r.visible, faces: r.geometry.index.count / 3,
               preview: v.objects.selectionPoints?.userData.dots.points.at(-1) ?? null };
    });
    await page.mouse.up();
    await waitChanges(n + 1);
    regionShown ??= { c, region, regionIds, shown };
    const preview = shown.preview;
    const snapped = preview && regionIds.find((v) => V.dist(meshVertex(v), preview) === 0);
    check(snapped !== undefined, `the drag preview of corner ${c.id} is snapped to a vertex of its region (${JSON.stringify(preview)})`);
    if ((await session()).revision === before.revision + 1) {
      dragged = { ...c, snapped, regionIds };
      break;
    }
    refusedMoves.push(await lastMessage());
  }
  {
    const { c, region, regionIds, shown } = regionShown;
    check(shown.corner === c.id && shown.visible && shown.vertices.length === region.count && shown.vertices.every((v, i) => v === regionIds[i]) && shown.faces > 0,
      `while corner ${c.id} is dragged its region is shown: ${shown.vertices.length} vertices (the server's ${region.count}), ${shown.faces} faces`);
  }
  check(dragged !== null, `dragging a corner moves it (refused before: ${refusedMoves.join(' | ')})`);
  {
    const moveEdit = JSON.parse((await api('/api/edits.json')).text).edits.at(-1);
    check(moveEdit.op === 'move_corner' && V.dist(moveEdit.to, meshVertex(dragged.snapped)) === 0,
      `the move asks for the snapped vertex ${dragged.snapped} (${JSON.stringify(moveEdit.to)})`);
    check(await page.evaluate(() => !window.meshfit.view.objects.region), 'the region is hidden once the corner is dropped');
  }
  const movedCorner = (await layout()).corners.find((c) => c.id === dragged.id);
  check(movedCorner && movedCorner.vertex !== dragged.vertex, `corner ${dragged.id} is on another vertex (${dragged.vertex} -> ${movedCorner?.vertex})`);
  let n;
  const script = JSON.parse((await api('/api/edits.json')).text);
  const ops = script.edits.map((e) => e.op);
  check(ops.includes('merge') && ops[ops.length - 1] === 'move_corner', `the edit script records the merge and the move (${ops.join(', ')})`);

  // A drag to a far vertex of the region, where the corner's curves cannot be routed: the corner
  // lands short of it, and the page marks where (blue) and says why. The target is found through
  // the API first (and undone): a vertex on the screen that the snap picks at its own pixel.
  const post = async (path, body = {}) => {
    const r = await fetch(new URL(path, url), { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
    return { status: r.status, text: await r.text() };
  };
  g = await geometry();
  const beforeShort = (await api('/api/layout.json')).text;
  let short = null, shortTries = 0;
  for (const c of g.lay.corners) {
    if (short || shortTries >= 40) break;
    const from = g.cornerTarget(c);
    if (!from) continue;
    const ids = Array.from(decode(JSON.parse((await api(`/api/corners/${c.id}/region`)).text).vertices, Uint32Array));
    const far = [...ids].sort((a, b) => V.dist(meshVertex(b), c.position) - V.dist(meshVertex(a), c.position)).slice(0, 8);
    for (const v of far) {
      const [x, y] = g.project(meshVertex(v));
      if (x < 5 || y < 5 || x > box.width - 5 || y > box.height - 5) continue;
      const hit = g.hitAt(x, y, true);
      if (hit?.kind !== 'surface' || V.dist(hit.point, meshVertex(v)) > 0.5 * g.pixel(hit.point)) continue;
      const nearest = ids.reduce((a, b) => (V.dist(meshVertex(b), hit.point) < V.dist(meshVertex(a), hit.point) ? b : a));
      if (nearest !== v) continue;
      if (++shortTries > 40) break;
      const r = await post('/api/edit', { op: 'move_corner', corner: c.id, to: meshVertex(v) });
      if (r.status !== 200) continue;
      check((await post('/api/undo')).status === 200 && (await api('/api/layout.json')).text === beforeShort, 'the move tried through the API is undone');
      const applied = JSON.parse(r.text).applied;
      if (!applied.exact) {
        short = { c, from, to: [x, y], v, applied };
        break;
      }
    }
  }
  check(short !== null, `a drag to a far vertex of a corner's region lands short of it (tried ${shortTries} through the API)`);
  n = await changes();
  await page.mouse.move(box.x + short.from[0], box.y + short.from[1]);
  await page.mouse.down();
  await page.waitForFunction((id) => window.meshfit.view.objects.region?.userData.corner === id, short.c.id, { timeout: 10000 });
  await page.mouse.move(box.x + short.to[0], box.y + short.to[1], { steps: 6 });
  await page.mouse.up();
  await waitChanges(n + 1);
  const shortMark = await page.evaluate(() => {
    const m = window.meshfit.view.objects.mark;
    return m ? { kind: m.userData.kind, point: m.userData.dots.points[0] } : null;
  });
  const shortEdit = JSON.parse((await api('/api/edits.json')).text).edits.at(-1);
  check((await status()) === '200' && V.dist(shortEdit.to, meshVertex(short.v)) === 0 && shortMark?.kind === 'landed' &&
    V.dist(shortMark.point, short.applied.position) === 0 && /landed at .* not where asked/.test(await lastMessage()),
    `the page marks where corner ${short.c.id} landed short of vertex ${short.v} (${JSON.stringify(shortMark)}): "${await lastMessage()}"`);
  n = await changes();
  await page.click('#command-undo');
  await waitChanges(n + 1);
  check((await api('/api/layout.json')).text === beforeShort, 'undo takes the short move back');

  // Split and re-route, each on a target the server accepts: the operation the two clicks will
  // make is tried through the API first (and undone), then made by clicking, and must be applied
  // with the same result.
  const layoutText = async () => (await api('/api/layout.json')).text;
  const errorOf = (r) => { try { return JSON.parse(r.text).error; } catch { return r.text; } };
  // Tries `op` through the API: null when refused (its reason in `refused`), else the layout it
  // gives, after checking that it is undone.
  const tryOp = async (op, beforeText, refused) => {
    const r = await post('/api/edit', op);
    if (r.status !== 200) {
      refused.push(`HTTP ${r.status}: ${errorOf(r)}`);
      return null;
    }
    const result = { layout: await layout(), text: await layoutText() };
    check((await post('/api/undo')).status === 200 && (await layoutText()) === beforeText, `${op.op} tried through the API is undone`);
    return result;
  };
  const lastEdit = async () => JSON.parse((await api('/api/edits.json')).text).edits.at(-1);
  // Points of the cut mesh near the middle of curve c, each inside a face of one of `patches`
  // (half way between a point of the curve and the face's other corners): { point, face, at }.
  function* nearCurve(g, c, patches) {
    const pts = g.curves.get(c).pts, mid = Math.floor(pts.length / 2);
    for (let k = 0; k <= pts.length / 4; ++k)
      for (const i of k ? [mid - k, mid + k] : [mid]) {
        if (i < 1 || i > pts.length - 2) continue;
        for (const v of g.atPosition.get(g.key(pts[i])) ?? [])
          for (const f of g.facesOf[v]) {
            if (!patches.includes(g.facePatch[f])) continue;
            const others = [0, 1, 2].map((j) => g.tri[3 * f + j]).filter((u) => u !== v).map(g.vertex);
            const point = V.mix([g.vertex(v), ...others], [0.5, 0.25, 0.25]);
            const at = g.surfaceTarget(point, f);
            if (at) yield { point, face: f, at };
          }
      }
  }
  // The nearest of the given curves to p: [{ curve, point, d }, the second nearest].
  const nearestCurves = (g, p, ids) => ids.map((id) => ({ curve: id, ...nearestOnPolyline(p, g.curves.get(id).pts) })).sort((a, b) => a.d - b.d);

  // A split point for side `curve` of patch p: a click the page's split tool takes to a point of
  // that side, closer to one point of the side's path than to any other by two pixels (the
  // server snaps it to that point; a pixel of rounding cannot change which).
  const splitEnd = (g, p, curve) => {
    const sides = p.sides.map((s) => s.curve);
    for (const t of nearCurve(g, curve, [p.id])) {
      const [near] = nearestCurves(g, t.point, sides);
      if (near.curve !== curve) continue;
      const ds = g.curves.get(curve).pts.map((q) => V.dist(q, near.point)).sort((a, b) => a - b);
      if (ds[1] - ds[0] >= 2 * g.pixel(t.point)) return { ...t, on: near.point };
    }
    return null;
  };
  await page.click('#tool-split');
  g = await geometry();
  const beforeSplit = g.lay, beforeSplitText = await layoutText();
  let split = null, splitTries = 0;
  const refusedSplits = [];
  for (const p of [...beforeSplit.patches].sort((a, b) => b.area - a.area)) {
    if (splitTries >= 24) break;
    const ends = p.sides.map((s) => splitEnd(g, p, s.curve));
    const pairs = [];
    for (let i = 0; i < ends.length; ++i) for (let j = i + 1; j < ends.length; ++j) if (ends[i] && ends[j]) pairs.push([i, j]);
    pairs.sort((a, b) => (b[1] - b[0] === 2) - (a[1] - a[0] === 2));   // a quad's opposite sides first
    for (const [i, j] of pairs) {
      if (splitTries++ >= 24) break;
      const op = { op: 'split', patch: p.id, from: ends[i].on, to: ends[j].on };
      const result = await tryOp(op, beforeSplitText, refusedSplits);
      if (result) {
        split = { p, op, from: ends[i], to: ends[j], result };
        break;
      }
    }
    if (split) break;
  }
  check(split !== null, `a patch on the screen splits between two of its sides (tried ${splitTries} through the API; refused: ${refusedSplits.slice(0, 3).join(' | ')})`);
  // What a split does: one patch more, and two new corners, each at the point of the side's path
  // nearest to where the operation asked for it.
  const splitDid = (l, op) => {
    const sides = split.p.sides.map((s) => s.curve);
    const fresh = l.corners.filter((c) => !beforeSplit.corners.some((b) => b.id === c.id));
    const off = [op.from, op.to].map((x) => {
      const side = g.curves.get(nearestCurves(g, x, sides)[0].curve).pts;
      const at = side.reduce((a, b) => (V.dist(b, x) < V.dist(a, x) ? b : a));
      return Math.min(...fresh.map((c) => V.dist(c.position, at)));
    });
    return { ok: l.patches.length === beforeSplit.patches.length + 1 && fresh.length === 2 && Math.max(...off) <= 1e-6 * g.diagonal,
             text: `${beforeSplit.patches.length} -> ${l.patches.length} patches, ${fresh.length} new corners, ` +
                   `${off.map((d) => d.toExponential(1)).join(' and ')} from the sides' points nearest to the two points` };
  };
  const splitApi = splitDid(split.result.layout, split.op);
  check(splitApi.ok, `split through the API: ${splitApi.text}`);
  await g.onPage('the first split point', split.from.point, split.from.at, { kind: 'surface', patch: split.p.id });
  await g.onPage('the second split point', split.to.point, split.to.at, { kind: 'surface', patch: split.p.id });
  n = await changes();
  await page.mouse.click(box.x + split.from.at[0], box.y + split.from.at[1]);
  await page.mouse.click(box.x + split.to.at[0], box.y + split.to.at[1]);
  await waitChanges(n + 1);
  check((await status()) === '200', `clicking two sides of patch ${split.p.id} with the split tool splits it (HTTP ${await status()}: "${await lastMessage()}")`);
  const splitEdit = await lastEdit();
  const splitPage = splitDid(await layout(), splitEdit);
  check(splitEdit.op === 'split' && splitEdit.patch === split.p.id && splitPage.ok, `the page's split: ${JSON.stringify(splitEdit)}: ${splitPage.text}`);
  check((await layoutText()) === split.result.text, 'the page made the split tried through the API (the same layout)');
  n = await changes();
  await page.click('#command-undo');
  await waitChanges(n + 1);
  check((await layoutText()) === beforeSplitText, 'undo takes the split back');

  // Re-route: select an interior curve by clicking near its middle, then click a point in the
  // middle of one of its patches, off the curve; the curve then passes through the mesh vertex
  // there (the server snaps the point to the nearest vertex: the point is next to one).
  await page.click('#tool-reroute');
  g = await geometry();
  const beforeReroute = g.lay, beforeRerouteText = await layoutText();
  const allCurves = beforeReroute.curves.map((c) => c.id);
  const patchById = new Map(beforeReroute.patches.map((p) => [p.id, p]));
  // A click the reroute tool takes for curve c: c is the nearest curve by two pixels.
  const curvePick = (c) => {
    for (const t of nearCurve(g, c.id, [c.left, c.right])) {
      const [a, b] = nearestCurves(g, t.point, allCurves);
      if (a.curve === c.id && b.d - a.d >= 2 * g.pixel(t.point)) return t;
    }
    return null;
  };
  // Up to `count` clicks in the middle of patch q (next to its vertices farthest from its sides),
  // each at least 2 % of the diagonal from curve c: { point, vertex, off, face, at }.
  const middleOf = (q, c, count) => {
    const sides = patchById.get(q).sides.map((s) => s.curve);
    const seen = new Set(), far = [];
    for (let f = 0; f < g.nFaces; ++f) {
      if (g.facePatch[f] !== q) continue;
      for (let j = 0; j < 3; ++j) {
        const v = g.tri[3 * f + j];
        if (seen.has(v)) continue;
        seen.add(v);
        far.push({ v, d: nearestCurves(g, g.vertex(v), sides)[0].d });
      }
    }
    far.sort((a, b) => b.d - a.d);
    const out = [];
    for (const { v } of far.slice(0, 60)) {
      const vertex = g.vertex(v), off = nearestOnPolyline(vertex, g.curves.get(c.id).pts).d;
      if (off < 0.02 * g.diagonal) continue;
      for (const f of g.facesOf[v]) {
        const others = [0, 1, 2].map((j) => g.tri[3 * f + j]).filter((u) => u !== v).map(g.vertex);
        const point = V.mix([vertex, ...others], [0.7, 0.15, 0.15]);
        const at = g.surfaceTarget(point, f);
        if (at) {
          out.push({ point, vertex, off, face: f, at });
          break;
        }
      }
      if (out.length >= count) break;
    }
    return out;
  };
  // Whether curve c of layout l passes through the vertex (it is a point of its path).
  const passes = (l, c, vertex) => {
    const k = l.curves.find((x) => x.id === c);
    const p = k ? k.xyz : [];
    let d = Infinity;
    for (let i = 0; i + 2 < p.length; i += 3) d = Math.min(d, V.dist([p[i], p[i + 1], p[i + 2]], vertex));
    return d;
  };
  let reroute = null, rerouteTries = 0;
  const refusedReroutes = [];
  for (const c of beforeReroute.curves.filter((c) => !c.boundary && c.left !== null && c.right !== null).sort((a, b) => b.length - a.length)) {
    if (rerouteTries >= 20) break;
    const pick = curvePick(c);
    if (!pick) continue;
    for (const q of [c.left, c.right]) {
      for (const through of middleOf(q, c, 2)) {
        if (rerouteTries++ >= 20) break;
        const op = { op: 'reroute_curve', curve: c.id, through: through.point };
        const result = await tryOp(op, beforeRerouteText, refusedReroutes);
        if (result) {
          reroute = { c, pick, through, op, result };
          break;
        }
      }
      if (reroute) break;
    }
    if (reroute) break;
  }
  check(reroute !== null, `an interior curve re-routes through the middle of one of its patches (tried ${rerouteTries} through the API; refused: ${refusedReroutes.slice(0, 3).join(' | ')})`);
  const rerouteApi = passes(reroute.result.layout, reroute.c.id, reroute.through.vertex);
  check(rerouteApi <= 1e-6 * g.diagonal, `re-routed through the API, curve ${reroute.c.id} passes through the vertex (${rerouteApi.toExponential(1)} from it), ` +
    `${(reroute.through.off / g.diagonal * 100).toFixed(1)} % of the diagonal off its old path`);
  await g.onPage(`a point near curve ${reroute.c.id}`, reroute.pick.point, reroute.pick.at, { kind: 'surface', patch: g.facePatch[reroute.pick.face] });
  await g.onPage('the point to pass through', reroute.through.point, reroute.through.at, { kind: 'surface', patch: g.facePatch[reroute.through.face] });
  n = await changes();
  await page.mouse.click(box.x + reroute.pick.at[0], box.y + reroute.pick.at[1]);
  await page.mouse.click(box.x + reroute.through.at[0], box.y + reroute.through.at[1]);
  await waitChanges(n + 1);
  check((await status()) === '200', `clicking curve ${reroute.c.id}, then a point off it re-routes it (HTTP ${await status()}: "${await lastMessage()}")`);
  const rerouteEdit = await lastEdit();
  const reroutePage = passes(await layout(), reroute.c.id, reroute.through.vertex);
  const clickedOff = V.dist(rerouteEdit.through, reroute.through.point) / g.pixel(reroute.through.point);
  check(rerouteEdit.op === 'reroute_curve' && rerouteEdit.curve === reroute.c.id && clickedOff <= 1 && reroutePage <= 1e-6 * g.diagonal,
    `the page's re-route: ${JSON.stringify(rerouteEdit)}, ${clickedOff.toFixed(2)} px from the point clicked; the curve passes ${reroutePage.toExponential(1)} from the vertex`);
  check((await layoutText()) === reroute.result.text, 'the page made the re-route tried through the API (the same layout)');
  n = await changes();
  await page.click('#command-undo');
  await waitChanges(n + 1);
  check((await layoutText()) === beforeRerouteText, 'undo takes the re-route back');

  // Where an edit lands other than asked, and the place a refusal names: a re-route through the
  // middle of a patch beside the curve's two is applied through their vertex nearest it (the page
  // marks it blue and says so), and one the server refuses naming a place (422 with "at") is
  // marked red there. Targets are found through the API first (and undone), then clicked.
  let landed = null, placed = null, markTries = 0;
  const refusedPlaces = [], markCounts = { exact: 0, landed: 0, placed: 0 };
  for (const c of beforeReroute.curves.filter((c) => !c.boundary && c.left !== null && c.right !== null).sort((a, b) => b.length - a.length)) {
    if ((landed && placed) || markTries >= 60) break;
    const pick = curvePick(c);
    if (!pick) continue;
    // Its two patches, then their neighbours.
    const beside = [c.left, c.right].flatMap((q) => patchById.get(q).neighbours).filter((q) => q !== null && q !== c.left && q !== c.right);
    for (const q of [c.left, c.right, ...new Set(beside)]) {
      if ((landed && placed) || markTries >= 60) break;
      for (const through of middleOf(q, c, 1)) {
        ++markTries;
        const r = await post('/api/edit', { op: 'reroute_curve', curve: c.id, through: through.point });
        const j = JSON.parse(r.text);
        if (r.status === 200) {
          check((await post('/api/undo')).status === 200 && (await layoutText()) === beforeRerouteText, 'the re-route tried through the API is undone');
          if (!landed && !j.applied.exact) landed = { c, pick, through, applied: j.applied };
          markCounts[j.applied.exact ? 'exact' : 'landed'] += 1;
        } else if (r.status === 422 && j.at) {
          placed ??= { c, pick, through, at: j.at, error: j.error };
          markCounts.placed += 1;
        } else {
          refusedPlaces.push(`HTTP ${r.status}: ${j.error}`);
        }
      }
    }
  }
  const markOnPage = () => page.evaluate(() => {
    const m = window.meshfit.view.objects.mark;
    return m ? { kind: m.userData.kind, point: m.userData.dots.points[0] } : null;
  });
  const markTried = `tried ${markTries} through the API: ${JSON.stringify(markCounts)}, refused without a place: ${refusedPlaces.slice(0, 3).join(' | ')}`;
  check(landed !== null, `a re-route through a point outside the curve's patches lands beside it (${markTried})`);
  n = await changes();
  await page.mouse.click(box.x + landed.pick.at[0], box.y + landed.pick.at[1]);
  await page.mouse.click(box.x + landed.through.at[0], box.y + landed.through.at[1]);
  await waitChanges(n + 1);
  const landedMark = await markOnPage();
  check((await status()) === '200' && landedMark?.kind === 'landed' && V.dist(landedMark.point, landed.applied.position) === 0 &&
    /not where asked/.test(await lastMessage()),
    `the page marks where curve ${landed.c.id} passes, not where asked (${JSON.stringify(landedMark)}, the server's ${JSON.stringify(landed.applied.position)}): "${await lastMessage()}"`);
  n = await changes();
  await page.click('#command-undo');
  await waitChanges(n + 1);
  check((await markOnPage()) === null && (await layoutText()) === beforeRerouteText, 'the next change clears the mark; undo takes the re-route back');
  check(placed !== null, `a re-route is refused naming a place (${markTried})`);
  n = await changes();
  await page.mouse.click(box.x + placed.pick.at[0], box.y + placed.pick.at[1]);
  await page.mouse.click(box.x + placed.through.at[0], box.y + placed.through.at[1]);
  await waitChanges(n + 1);
  const placeMark = await markOnPage();
  check((await status()) === '422' && placeMark?.kind === 'refused' && V.dist(placeMark.point, placed.at) === 0 && (await layoutText()) === beforeRerouteText &&
    (await lastMessage()).includes('marked red'),
    `a refusal's place is marked red (${JSON.stringify(placeMark)}, the server's ${JSON.stringify(placed.at)}): "${await lastMessage()}"`);

  // Fit with 6 control points; the surfaces can be shown by deviation; a patch's statistics on hover.
  await page.fill('#fit-control-points', '6');
  await page.fill('#fit-corrections', '3');
  await page.fill('#fit-relaxation', '1.5');
  await page.fill('#fit-fairness-rounds', '2');
  n = await changes();
  await page.click('#fit-run');
  await waitChanges(n + 1);
  check((await page.evaluate(() => document.body.dataset.fit)) === 'fresh', `the fit is done: "${await lastMessage()}"`);
  const fitText = (await api('/api/fit')).text;
  const fit = JSON.parse(fitText);
  check(fit.options.corrections === 3 && fit.corrections >= 1 && fit.corrections <= 3,
    `the panel's parameter corrections reach the fit: at most ${fit.options.corrections}, ${fit.corrections} done`);
  check(fit.options.relaxation === 1.5, `the panel's relaxation reaches the fit: ${fit.options.relaxation}`);
  check(fit.options.fairness_rounds === 2 && fit.fairness.rounds <= 2 &&
    (fit.fairness.rounds === 0 || (await page.textContent('#fit-summary')).includes(`fairness: ${fit.fairness.rounds} rounds`)),
    `the panel's fairness rounds reach the fit and its summary: ${JSON.stringify(fit.fairness)}`);
  await page.fill('#fit-fairness-rounds', '0');
  check(fit.options.walk === true && (await page.textContent('#fit-summary')).includes('triangles joined through quads'),
    `the panel's walk option reaches the fit and its summary: ${JSON.stringify(fit.quadrangulation)}`);
  check(fit.control_points === 6 && fit.per_patch.length === fit.patches && fit.c0_gap === 0,
    `the fit has statistics for each of its ${fit.patches} patches, max deviation ${fit.deviation.max.toPrecision(3)}`);
  // After the fit the view shows the fitted surfaces with their quads' boundaries (the edges of
  // the fitted surfaces' mesh between two fitted patches, or of one triangle), wide lines in place
  // of the layout's curves and corners; the legend lists every fitted patch, the worst first.
  const shownFit = await page.evaluate(() => {
    const o = window.meshfit.view.objects;
    return { checked: document.getElementById('show-fit').checked, fit: o.fit?.visible, curves: o.curves?.visible, corners: o.corners?.visible,
             boundaries: o.fitBoundaries?.visible, wide: o.fitBoundaries?.material.isScreenLines === true && o.fitBoundaries.material.uniforms.linewidth.value,
             segments: o.fitBoundaries?.geometry.userData.segments };
  });
  const fitSurface = JSON.parse((await api('/api/fit/surface')).text);
  const surfaceTri = decode(fitSurface.triangles, Uint32Array), surfacePatch = decode(fitSurface.face_patch, Int32Array);
  const edgePatches = new Map();
  for (let f = 0; 3 * f < surfaceTri.length; ++f)
    for (let k = 0; k < 3; ++k) {
      const a = surfaceTri[3 * f + k], b = surfaceTri[3 * f + ((k + 1) % 3)];
      const e = a < b ? `${a},${b}` : `${b},${a}`;
      edgePatches.set(e, [...(edgePatches.get(e) ?? []), surfacePatch[f]]);
    }
  const boundaryEdges = [...edgePatches.values()].filter((p) => p.length === 1 || p[0] !== p[1]).length;
  check(shownFit.checked && shownFit.fit && shownFit.boundaries && !shownFit.curves && !shownFit.corners && shownFit.wide === 2.5 &&
    shownFit.segments === boundaryEdges && boundaryEdges > 0,
    `after the fit the view shows the fitted surfaces and their quads' ${shownFit.segments} boundary edges (${boundaryEdges} between two fitted patches), 2.5 px wide, not the layout's curves: ${JSON.stringify(shownFit)}`);
  const rows = await page.$$eval('#fit-patches tbody tr', (trs) => trs.map((tr) => [...tr.cells].slice(1).map((td) => td.textContent)));
  const worst = [...fit.per_patch].sort((a, b) => b.max - a.max || a.id - b.id);
  check(await page.isVisible('#fit-patches') && rows.length === fit.patches &&
    rows.every((r, i) => r[0] === String(worst[i].id) && r[1] === worst[i].max.toPrecision(3) && r[2] === worst[i].rms.toPrecision(3) && r[3] === String(worst[i].points) &&
                         r[4] === worst[i].surface_to_mesh_max.toPrecision(3)),
    `beside the legend, the ${rows.length} fitted patches' statistics (with how far each surface comes from the mesh), the worst first (${JSON.stringify(rows.slice(0, 2))})`);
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
  // The IGES download too: B-rep entities, so the closed mesh's fit reads back as a closed solid
  // without free edges.
  const [igesDownload] = await Promise.all([page.waitForEvent('download'), page.click('#command-download-iges')]);
  const igesPath = join(work, 'fit.iges');
  await igesDownload.saveAs(igesPath);
  const igesChecked = spawnSync(args['cad-check'], [igesPath, args.mesh, join(work, 'fit.json')], { encoding: 'utf8' });
  process.stdout.write(igesChecked.stdout);
  check(igesChecked.status === 0 && igesChecked.stdout.includes('ok: no free edges (0)'),
    `the downloaded IGES file reads back as a closed solid without free edges, within the fit's deviation ${igesChecked.stderr}`);

  // Fits run in the background: the panel bounds the control points by the server's memory budget
  // (a fit over it is refused with what it would need), shows a running fit's stage and progress;
  // the server keeps answering while edits wait; Cancel stops the fit within half a second.
  const limits = (await session()).fit_limits;
  const most = Math.max(4, Math.min(200, limits.largest_control_points));
  // (the page asks for them after each edit and shows them when they come)
  await page.waitForFunction((m) => document.getElementById('fit-limit').textContent.includes(`at most ${m} control points`), most, { timeout: 30000 }).catch(() => {});
  check(most < 200 && Number(await page.getAttribute('#fit-control-points', 'max')) === most &&
    (await page.textContent('#fit-limit')).includes(`at most ${most} control points`),
    `the panel bounds the control points by the memory budget: at most ${most} (${JSON.stringify(limits)})`);
  await page.fill('#fit-control-points', String(most + 1));
  await page.click('#fit-run');
  check((await lastMessage()).includes('memory budget'), `more than that is refused on the page: "${await lastMessage()}"`);
  const overBudget = await fetch(new URL('/api/fit', url), { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ control_points: most + 1 }) });
  const overText = await overBudget.text();
  check(overBudget.status === 422 && overText.includes('would need about') && overText.includes('budget is 4.0 GB'), `and by the server, saying what it would need: ${overText}`);
  await page.fill('#fit-control-points', String(Math.min(most, 60)));
  await page.fill('#fit-corrections', '20');
  n = await changes();
  const fitBefore = (await api('/api/fit')).text;
  await page.click('#fit-run');
  await page.waitForSelector('#fit-progress:not([hidden])', { timeout: 30000 });
  // Into the parameter corrections (the fit stage past 0 %).
  await page.waitForFunction(() => /^fit [1-9]\d* %/.test(document.getElementById('fit-progress-text').textContent), null, { timeout: 120000 });
  const progressText = await page.textContent('#fit-progress-text');
  check(/^fit \d+ % · \d+ % in all · [\d.]+ s$/.test(progressText) && Number(await page.getAttribute('#fit-progress-bar', 'value')) > 0,
    `the page shows the running fit's stage and progress: "${progressText}"`);
  const asked = Date.now();
  const during = await api('/api/session');
  const answeredMs = Date.now() - asked;
  check(during.status === 200 && JSON.parse(during.text).fit_job.state === 'running' && answeredMs < 1000,
    `the server answers while the fit runs (the session in ${answeredMs} ms)`);
  const waiting = await fetch(new URL('/api/undo', url), { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' });
  const waitingText = await waiting.text();
  check(waiting.status === 409 && waitingText.includes('a fit is running'), `edits wait while it runs: ${waitingText}`);
  await page.click('#fit-cancel');
  await waitChanges(n + 1);
  const endedFit = JSON.parse((await api('/api/fit/progress')).text);
  check(endedFit.state === 'cancelled' && endedFit.cancel_seconds < 0.5,
    `Cancel stops the fit within half a second: ${endedFit.state} in ${(1000 * endedFit.cancel_seconds).toFixed(0)} ms`);
  check((await lastMessage()).includes('fit cancelled') && (await page.isHidden('#fit-progress')) && (await api('/api/fit')).text === fitBefore,
    `the page says so, hides the progress and keeps the last fit: "${await lastMessage()}"`);

  // The panel at 1280 × 800: Fit, Undo, Redo and the status line stay in sight with the panel
  // scrolled to its end; the keys undo, redo, cancel a pending selection and frame the model.
  const small = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  small.on('pageerror', (e) => pageErrors.push(e.message));
  await small.goto(url);
  await small.waitForSelector('body[data-state="ready"]', { timeout: 60000 });
  await small.evaluate(() => document.getElementById('panel').scrollTo(0, 1e6));
  for (const sel of ['#fit-run', '#command-undo', '#command-redo', '#message']) {
    const b = await small.locator(sel).boundingBox();
    check(b !== null && b.y >= 0 && b.y + b.height <= 800 && b.x >= 0 && b.x + b.width <= 1280,
      `${sel} is in sight at 1280 × 800 with the panel scrolled to its end (${JSON.stringify(b)})`);
  }
  const smallChanges = async () => Number(await small.evaluate(() => document.body.dataset.changes));
  const pressAndWait = async (keys) => {
    const k = await smallChanges();
    await small.keyboard.press(keys);
    await small.waitForSelector(`body[data-state="ready"][data-changes="${k + 1}"]`, { timeout: 60000 });
    return (await session()).history.position;
  };
  await small.locator('#canvas').hover();
  let position = (await session()).history.position;
  if (!(await session()).history.can_undo) position = await pressAndWait('Control+y');
  check((await pressAndWait('Control+z')) === position - 1, 'Ctrl+Z undoes');
  check((await pressAndWait('Control+y')) === position, 'Ctrl+Y redoes');
  check((await pressAndWait('Control+z')) === position - 1 && (await pressAndWait('Control+Shift+Z')) === position, 'Ctrl+Shift+Z redoes too');
  const smallBox = await small.locator('#canvas').boundingBox();
  const smallMessage = () => small.locator('#message').textContent();
  await small.click('#tool-merge');
  let picked = false;
  for (let i = 0; i < 25 && !picked; ++i) {
    await small.mouse.click(smallBox.x + smallBox.width / 2 + (i % 5) * 12 - 24, smallBox.y + smallBox.height / 2 + Math.floor(i / 5) * 12 - 24);
    picked = /merge: patch \d+ selected/.test(await smallMessage());
  }
  check(picked, `a first pick of the merge tool is pending: "${await smallMessage()}"`);
  await small.keyboard.press('Escape');
  check((await smallMessage()).includes('selection cancelled'), `Escape cancels it: "${await smallMessage()}"`);
  const cameraDistance = () => small.evaluate(() => {
    const v = window.meshfit.view;
    return v.camera.position.distanceTo(v.controls.target) / v.diagonal;
  });
  await small.mouse.move(smallBox.x + smallBox.width / 2, smallBox.y + smallBox.height / 2);
  for (let i = 0; i < 5; ++i) await small.mouse.wheel(0, -300);
  await small.waitForTimeout(300);
  const zoomed = await cameraDistance();
  // Corner dots keep their size on the screen when zoomed: 10 px across.
  const dotPixels = await small.evaluate(() => {
    const v = window.meshfit.view, d = v.objects.corners, m = new v.camera.matrixWorld.constructor();
    d.getMatrixAt(0, m);
    const s = Math.hypot(m.elements[0], m.elements[1], m.elements[2]);
    const p = d.userData.dots.points[0], e = v.camera.position;
    const perPixel = (2 * Math.tan((v.camera.fov * Math.PI) / 360)) / v.canvas.getBoundingClientRect().height;
    return (2 * s) / (perPixel * Math.hypot(p[0] - e.x, p[1] - e.y, p[2] - e.z));
  });
  check(Math.abs(dotPixels - 10) < 1e-3, `corner dots stay 10 px across when zoomed (${dotPixels.toFixed(3)} px)`);
  await small.keyboard.press('f');
  const framed = await cameraDistance();
  check(Math.abs(zoomed - 1.4) > 0.05 && Math.abs(framed - 1.4) < 1e-6, `F frames the model again (camera at ${zoomed.toFixed(3)} diagonals after zooming, ${framed.toFixed(3)} after F)`);
  // Hovering a patch highlights it and names it.
  let hovered = null;
  for (let i = 0; i < 25 && !hovered; ++i) {
    await small.mouse.move(smallBox.x + smallBox.width / 2 + (i % 5) * 12 - 24, smallBox.y + smallBox.height / 2 + Math.floor(i / 5) * 12 - 24);
    await small.waitForTimeout(50);
    const text = await small.locator('#hover').textContent();
    const id = /^patch (\d+)/.exec(text)?.[1];
    const lit = await small.evaluate(() => window.meshfit.view.objects.hover?.userData.patch ?? null);
    if (id !== undefined) hovered = { id: Number(id), lit, text };
  }
  check(hovered !== null && hovered.lit === hovered.id, `hovering a patch highlights it and names it: ${JSON.stringify(hovered)}`);
  await small.close();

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
