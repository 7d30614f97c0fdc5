// The side panel: tool and command buttons, counts, messages, per-patch information on hover.
import { tools, commands } from './tools.js';

const $ = (id) => document.getElementById(id);

export class Panel {
  constructor(ctx) {
    this.ctx = ctx;
    this.tool = tools[0];
    this.toolButtons = tools.map((t) => this.button($('tools'), t.label, `tool-${t.id}`, () => this.setTool(t)));
    this.commandButtons = commands.map((c) => ({ command: c, button: this.button($('commands'), c.label, `command-${c.id}`, () => c.run(ctx)) }));
    this.setTool(this.tool);
  }

  button(parent, label, id, onClick) {
    const b = document.createElement('button');
    b.textContent = label;
    b.id = id;
    b.addEventListener('click', onClick);
    parent.appendChild(b);
    return b;
  }

  setTool(tool) {
    this.tool = tool;
    tools.forEach((t, i) => this.toolButtons[i].classList.toggle('active', t === tool));
    $('tool-help').textContent = tool.help;
  }

  showSession(s) {
    $('title').textContent = s.title;
    for (const { command, button } of this.commandButtons) button.disabled = !command.enabled(s);
    const p = s.layout.patches;
    $('counts').textContent =
      `${s.mesh.faces} faces${s.mesh.refined ? ' (refined by the segmentation)' : ''} · ${s.tiles ?? 'no'} tiles · ` +
      `${p.quads} quads, ${p.triangles} triangles · ${s.layout.curves} curves · ${s.layout.corners} corners ` +
      `(${s.user_corners} user) · ${s.edits} edits`;
    document.body.dataset.revision = String(s.revision);
  }

  message(text, isError = false) {
    const m = $('message');
    m.textContent = text;
    m.classList.toggle('error', isError);
  }

  hover(hit) {
    const h = $('hover');
    if (!hit) return void (h.textContent = '');
    if (hit.kind === 'user_corner') return void (h.textContent = `user corner ${hit.index}` + (hit.corner != null ? ` (layout corner ${hit.corner})` : ''));
    if (hit.kind === 'corner') return void (h.textContent = `corner ${hit.id} at vertex ${hit.vertex}${hit.user ? ' (user)' : ' (placed by the segmentation)'}`);
    const p = hit.patch;
    if (!p) return void (h.textContent = '');
    h.textContent =
      `patch ${p.id}: ${p.kind}\n${p.faces} faces, area ${p.area.toPrecision(4)}\n` +
      `curves ${p.sides.map((s) => s.curve).join(', ')}\ncorners ${p.corners.join(', ')}\n` +
      `neighbours ${p.neighbours.map((n) => n ?? 'boundary').join(', ')}`;
  }
}
