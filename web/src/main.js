// The page of `meshfit view`: loads the session's state from the server and turns clicks into
// edit-script operations (see tools.js); fits the layout and shows the surfaces by deviation.
import * as api from './api.js';
import { View } from './scene.js';
import { Panel } from './panel.js';

const view = new View(document.getElementById('canvas'));
let meshHash = null;
let regionFor = null;  // the corner whose move region is shown or asked for
let panel;

function busy(on) {
  document.body.dataset.state = on ? 'busy' : 'ready';
}

// The fit's summary and its surfaces; `surface` reloads those too (after a fit).
async function refreshFit(session, surface) {
  if (session.fit === null) {
    view.setFit(null);
    panel.showFit(null);
    return;
  }
  const summary = await api.get('/api/fit');
  if (surface || !view.fit) view.setFit(await api.get('/api/fit/surface'), summary);
  else view.fit.summary = summary;
  panel.showFit(summary);
}

// Reloads what changed since the page last drew: the mesh and the tiles only when their hashes did
// (a segmentation may refine the mesh; edits other than adding or removing a corner keep the
// tiles), the layout (one array bundle) always. `session` is the summary a change was answered
// with (else it is fetched); the layout is fetched alongside the rest.
async function refresh(fitted = false, session = null) {
  const layout = api.bundle('/api/layout');
  layout.catch(() => {});  // awaited below; a failure is reported there
  session ??= await api.get('/api/session');
  if (session.mesh.hash !== meshHash) {
    view.setMesh(await api.get('/api/mesh'), meshHash === null);
    meshHash = session.mesh.hash;
    view.setTiles(null);
  }
  if ((session.tiles_hash ?? null) !== view.tilesHash) view.setTiles(session.tiles === null ? null : await api.get('/api/tiles'));
  const l = await layout;
  // Another page of the session may have changed it in between: the layout must be on this mesh.
  if (l.hash !== meshHash) return refresh(fitted);
  view.setLayout(l);
  await refreshFit(session, fitted);
  panel.showSession(session);
  // An edit's answer leaves the fit limits out (they quadrangulate the layout): asked for once the
  // edit is drawn, and shown when they come.
  if (!session.fit_limits) {
    const revision = String(session.revision);
    api.get('/api/fit/limits')
      .then((l) => { if (document.body.dataset.revision === revision) panel.showFitLimits(l); })
      .catch((e) => panel.message(e.message, true));
  }
  return session;
}

// Polls the fit that runs in the background (POST /api/fit answered 202) until it ends, showing
// its stage and progress; returns its summary, or throws its failure or cancel as an ApiError.
async function waitForFit() {
  document.body.dataset.state = 'fitting';
  for (;;) {
    const p = await api.get('/api/fit/progress');
    panel.showFitProgress(p);
    if (p.state === 'done') return api.get('/api/fit');
    if (p.state === 'failed' || p.state === 'cancelled') throw new api.ApiError(p.status, p.state === 'cancelled' ? `fit cancelled (stopped in ${(1000 * (p.cancel_seconds ?? 0)).toFixed(0)} ms)` : p.error);
    await new Promise((r) => setTimeout(r, 150));
  }
}

// How an edit applied (the server's "applied"): for add_corner and remove_corner, which patches
// were rebuilt or that the whole mesh was segmented again; for move_corner and reroute_curve,
// where a point other than the one asked for was taken, marked on the view.
function landing(op, applied) {
  if (!applied) return null;
  if (applied.whole !== undefined) {
    if (applied.whole) return `${op}: the whole mesh was segmented again, replacing earlier edits (no local edit: ${applied.why})`;
    const what = op === 'add_corner' ? `corner ${applied.corner} added` : `corner ${applied.corner} removed`;
    return `${op}: ${what}; patches ${applied.replaced.join(', ')} rebuilt as ${applied.rebuilt.join(', ')}, the rest kept`;
  }
  if (applied.exact) return null;
  view.mark('landed', applied.position);
  const where = `(${applied.position.map((x) => x.toPrecision(4)).join(', ')})`;
  return applied.corner !== undefined
    ? `move_corner: corner ${applied.corner} landed at ${where} (blue), not where asked: ${applied.why}`
    : `reroute_curve: curve ${applied.curve} passes through ${where} (blue), not where asked: ${applied.why}`;
}

// Posts a change (an edit, undo, redo, fit); a refusal shows the server's reason and changes
// nothing, and a place it names is marked red.
async function change(path, body, done) {
  busy(true);
  view.mark(null);
  try {
    let answer = await api.post(path, body);
    if (path === '/api/fit') {
      try {
        answer = await waitForFit();
      } finally {
        panel.showFitProgress(null);
      }
    }
    // Edits, undo and redo are answered with the session's summary.
    await refresh(path === '/api/fit', path === '/api/fit' ? null : answer);
    // After a fit the view shows the fitted surfaces and their quads' boundaries.
    const showFit = document.getElementById('show-fit');
    if (path === '/api/fit' && !showFit.checked) showFit.click();
    panel.message(done ? done(answer) : landing(body?.op, answer.applied) ?? (body?.op ? `${body.op}: done` : `${path.split('/').pop()}: done`));
    document.body.dataset.status = '200';
  } catch (e) {
    if (e.at) view.mark('refused', e.at);
    panel.message(e.at ? `${e.message} (marked red)` : e.message, true);
    document.body.dataset.status = String(e.status ?? 'failed');
  } finally {
    // Counts finished changes, applied or refused, and keeps the last one's HTTP status (for the
    // end-to-end test to wait on).
    document.body.dataset.changes = String(Number(document.body.dataset.changes ?? 0) + 1);
    busy(false);
  }
}

const ctx = {
  edit: (op) => change('/api/edit', op),
  change: (path) => change(path),
  cancelFit: () => api.post('/api/fit/cancel').catch((e) => panel.message(e.message, true)),
  fit: (options) => change('/api/fit', options, (f) => `fit: ${f.patches} patches, ${f.control_points}×${f.control_points} control points, ${f.refitted ? `${f.refitted} of ${f.patches} refitted` : 'unchanged, reused'} in ${f.seconds.toFixed(2)} s`),
  download: api.download,
  layout: () => view.layout,
  select: (selection) => view.select(selection),
  // Where the corner may go, from the server; the answer of a corner no longer selected is dropped.
  showRegion: (corner) => {
    regionFor = corner;
    if (corner === null) return view.showRegion(null);
    api.get(`/api/corners/${corner}/region`)
      .then((region) => { if (regionFor === corner) view.showRegion(region); })
      .catch((e) => panel.message(e.message, true));
  },
  snap: (point) => view.snapToRegion(point),
  note: (text) => panel.message(text),
};
panel = new Panel(ctx);
// For the console and the end-to-end test.
window.meshfit = { view, refresh };

document.querySelectorAll('input[name="coloring"]').forEach((r) => r.addEventListener('change', () => view.setColoring(r.value)));
document.getElementById('show-curves').addEventListener('change', (e) => view.setShown('curves', e.target.checked));
document.getElementById('show-corners').addEventListener('change', (e) => view.setShown('corners', e.target.checked));
document.getElementById('show-fit').addEventListener('change', (e) => {
  view.setShown('fit', e.target.checked);
  document.getElementById('fit-legend').hidden = !e.target.checked;
});

// A click is a press and release without dragging (dragging turns the view). With a tool that
// drags (move corner), a press on a corner drags it instead: the view stays, the release point on
// the surface is where it goes.
const canvas = document.getElementById('canvas');
let down = null;
let dragging = null;
canvas.addEventListener('pointerdown', (e) => {
  down = e.button === 0 ? [e.clientX, e.clientY] : null;
  if (!down || !panel.tool.onDrag || document.body.dataset.state !== 'ready') return;
  const hit = view.pick(e.offsetX, e.offsetY);
  if (hit?.kind === 'corner') {
    dragging = hit;
    ctx.showRegion(hit.id);
    view.controls.enabled = false;
    canvas.setPointerCapture(e.pointerId);
  }
});
canvas.addEventListener('pointerup', (e) => {
  if (dragging) {
    const from = dragging;
    dragging = null;
    view.controls.enabled = true;
    const moved = down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4;
    const drop = moved ? view.pick(e.offsetX, e.offsetY, true) : null;
    if (drop?.kind === 'fit') return panel.message('the fitted surfaces are shown: untick "fitted surfaces" to edit the layout');
    const op = moved ? panel.tool.onDrag(from, drop, ctx) : panel.tool.onPick(from, ctx);
    if (op) ctx.edit(op);
    return;
  }
  if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4 || document.body.dataset.state !== 'ready') return;
  const hit = view.pick(e.offsetX, e.offsetY);
  if (hit?.kind === 'fit') return panel.message('the fitted surfaces are shown: untick "fitted surfaces" to edit the layout');
  const op = hit && panel.tool.onPick(hit, ctx);
  if (op) ctx.edit(op);
});
canvas.addEventListener('pointerleave', () => {
  view.hoverPatch(null);
  panel.hover(null);
});
let hoverFrame = null;
canvas.addEventListener('pointermove', (e) => {
  if (hoverFrame) return;
  hoverFrame = requestAnimationFrame(() => {
    hoverFrame = null;
    const hit = view.pick(e.offsetX, e.offsetY, dragging !== null);
    if (dragging) view.select({ points: hit ? [dragging.position, ctx.snap(hit.point)] : [dragging.position] });
    view.hoverPatch(hit?.kind === 'surface' && hit.patch ? hit.patch.id : null);
    panel.hover(hit);
  });
});

// Keys (not while typing in the panel's fields): Ctrl+Z undo, Ctrl+Y or Ctrl+Shift+Z redo, Escape
// cancels a pending selection, F frames the model.
window.addEventListener('keydown', (e) => {
  if (e.target.closest?.('input, select, textarea')) return;
  const key = e.key.toLowerCase();
  const ready = document.body.dataset.state === 'ready';
  const command = (id) => {
    e.preventDefault();
    const b = document.getElementById(`command-${id}`);
    if (!ready) return panel.message(`${id}: wait until the page is ready`, true);
    if (b.disabled) return panel.message(`${id}: nothing to ${id}`, true);
    b.click();
  };
  if ((e.ctrlKey || e.metaKey) && key === 'z' && !e.shiftKey) return command('undo');
  if ((e.ctrlKey || e.metaKey) && (key === 'y' || (key === 'z' && e.shiftKey))) return command('redo');
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  if (key === 'escape') return panel.cancelSelection();
  if (key === 'f') return view.frame();
});

busy(true);
refresh()
  .then(() => busy(false))
  .catch((e) => {
    panel.message(`cannot load the session: ${e.message}`, true);
    document.body.dataset.state = 'failed';
  });
