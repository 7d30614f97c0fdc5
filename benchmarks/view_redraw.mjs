// How long the page of `meshfit view` takes to show an edit: from the server's answer to the first
// frame drawn with the edit, in a real browser (Debian's chromium, software WebGL: SwiftShader).
// For each kind of change it times, per repetition, the server's answer (POST to answered) and the
// page (fetching what changed, rebuilding the scene, the frame drawn, GPU work finished), the way
// the page's own change() does it. Prints one line per kind: median and range.
//
// node view_redraw.mjs --meshfit EXE --web WEB_DIR --mesh MESH [--repeat N] [--chromium PATH]
//
// Kinds: "undo/redo quadrangulate" (every patch changes: a global edit and back), "undo/redo
// merge" (two triangles become a quad: a local edit and back), "frame" (a frame of the unchanged
// scene, for scale).

import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: {
    meshfit: { type: 'string' }, web: { type: 'string' }, mesh: { type: 'string' },
    repeat: { type: 'string', default: '8' }, chromium: { type: 'string', default: '/usr/bin/chromium' },
  },
});
for (const key of ['meshfit', 'web', 'mesh']) if (!args[key]) throw new Error(`missing --${key}`);
const { chromium } = createRequire(resolve(args.web, 'package.json'))('playwright-core');

const child = spawn(args.meshfit, ['view', args.mesh, '--port', '0', '--open-timeout', '120'], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((res, rej) => {
  let out = '';
  child.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
    if (m) res(m[1]);
  });
  child.on('exit', (code) => rej(new Error(`meshfit view exited (${code})`)));
});
const browser = await chromium.launch({
  executablePath: args.chromium,
  args: ['--no-sandbox', '--headless=new', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1100, height: 750 } });
  await page.goto(url);
  await page.waitForSelector('body[data-state="ready"]', { timeout: 120000 });
  const post = (path, body = {}) => fetch(new URL(path, url), { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  // One change through the page: [server ms, page ms].
  const timed = (path) => page.evaluate(async (path) => {
    const gl = window.meshfit.view.renderer.getContext(), px = new Uint8Array(4);
    const frame = async () => {
      await new Promise((r) => requestAnimationFrame(() => r()));
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);  // waits for the GPU's work
    };
    await frame();
    const t0 = performance.now();
    const answer = await fetch(path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' });
    const summary = await answer.json();
    const t1 = performance.now();
    await window.meshfit.refresh(false, summary);
    await frame();
    return [t1 - t0, performance.now() - t1];
  }, path);
  const repeat = Number(args.repeat);
  const rows = [];
  const report = (kind, samples) => {
    const stat = (i) => {
      const v = samples.map((s) => s[i]).sort((a, b) => a - b);
      return `${v[Math.floor(v.length / 2)].toFixed(0)} ms (${v[0].toFixed(0)}–${v.at(-1).toFixed(0)})`;
    };
    rows.push(`${kind}: server ${stat(0)}, page ${stat(1)}, n=${samples.length}`);
  };
  const session = await (await fetch(new URL('/api/session', url))).json();
  const layout = await (await fetch(new URL('/api/layout.json', url))).json();
  // A merge the library accepts: the two triangles on either side of a curve (the layout file).
  const triangle = new Set(layout.patches.filter((p) => p.sides.length === 3).map((p) => p.id));
  let merge = null;
  for (const c of layout.curves) {
    if (!triangle.has(c.left) || !triangle.has(c.right)) continue;
    if ((await post('/api/edit', { op: 'merge', patches: [c.left, c.right] })).status === 200) {
      merge = [c.left, c.right];
      break;
    }
  }
  for (const [kind, op] of [['merge', merge && { op: 'merge', patches: merge }], ['quadrangulate', { op: 'quadrangulate' }]]) {
    if (!op) {
      rows.push(`undo/redo ${kind}: no such edit on this mesh`);
      continue;
    }
    if (kind !== 'merge') {
      const r = await post('/api/edit', op);
      if (r.status !== 200) throw new Error(`${kind}: HTTP ${r.status} ${await r.text()}`);
    }
    const samples = [];
    for (let i = 0; i < repeat; ++i) samples.push(await timed('/api/undo'), await timed('/api/redo'));
    report(`undo/redo ${kind}`, samples);
    await post('/api/undo');
  }
  const frames = await page.evaluate(async (n) => {
    const v = window.meshfit.view, gl = v.renderer.getContext(), px = new Uint8Array(4), out = [];
    for (let i = 0; i < n; ++i) {
      const t = performance.now();
      v.renderer.render(v.scene, v.camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
      out.push([0, performance.now() - t]);
    }
    return out;
  }, repeat);
  report('frame', frames);
  console.log(`${args.mesh}: ${session.mesh.faces} faces, ${session.layout.patches.triangles + session.layout.patches.quads} patches, ${session.layout.curves} curves`);
  for (const r of rows) console.log(r);
} finally {
  await browser.close();
  child.kill('SIGTERM');
}
