// The page of `meshfit view`: loads the session's state from the server and turns clicks into
// edit-script operations (see tools.js).
import * as api from './api.js';
import { View } from './scene.js';
import { Panel } from './panel.js';

const view = new View(document.getElementById('canvas'));
let meshHash = null;
let panel;

function busy(on) {
  document.body.dataset.state = on ? 'busy' : 'ready';
}

// Reloads what changed: the mesh only when its hash did (a segmentation may refine it).
async function refresh() {
  const session = await api.get('/api/session');
  if (session.mesh.hash !== meshHash) {
    view.setMesh(await api.get('/api/mesh'), meshHash === null);
    meshHash = session.mesh.hash;
  }
  view.setTiles(session.tiles === null ? null : await api.get('/api/tiles'));
  view.setLayout(await api.get('/api/layout'));
  panel.showSession(session);
  return session;
}

// Posts a change (an edit, undo, redo); a refusal shows the server's reason and changes nothing.
async function change(path, body) {
  busy(true);
  try {
    await api.post(path, body);
    await refresh();
    panel.message(body ? `${body.op}: done` : `${path.split('/').pop()}: done`);
  } catch (e) {
    panel.message(e.message, true);
  } finally {
    busy(false);
  }
}

const ctx = {
  edit: (op) => change('/api/edit', op),
  change: (path) => change(path),
  download: api.download,
  layout: () => view.layout,
};
panel = new Panel(ctx);
// For the console and the end-to-end test.
window.meshfit = { view, refresh };

document.querySelectorAll('input[name="coloring"]').forEach((r) => r.addEventListener('change', () => view.setColoring(r.value)));
document.getElementById('show-curves').addEventListener('change', (e) => view.setShown('curves', e.target.checked));
document.getElementById('show-corners').addEventListener('change', (e) => view.setShown('corners', e.target.checked));

// A click is a press and release without dragging (dragging turns the view).
const canvas = document.getElementById('canvas');
let down = null;
canvas.addEventListener('pointerdown', (e) => { down = e.button === 0 ? [e.clientX, e.clientY] : null; });
canvas.addEventListener('pointerup', (e) => {
  if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4 || document.body.dataset.state !== 'ready') return;
  const hit = view.pick(e.offsetX, e.offsetY);
  const op = hit && panel.tool.onPick(hit, ctx);
  if (op) ctx.edit(op);
});
let hoverFrame = null;
canvas.addEventListener('pointermove', (e) => {
  if (hoverFrame) return;
  hoverFrame = requestAnimationFrame(() => {
    hoverFrame = null;
    panel.hover(view.pick(e.offsetX, e.offsetY));
  });
});

busy(true);
refresh()
  .then(() => busy(false))
  .catch((e) => {
    panel.message(`cannot load the session: ${e.message}`, true);
    document.body.dataset.state = 'failed';
  });
