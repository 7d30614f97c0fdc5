// The side panel: tool and command buttons, counts, messages, per-patch information on hover.
import { tools, commands } from './tools.js';
import { deviationColor } from './scene.js';

const $ = (id) => document.getElementById(id);

export class Panel {
  constructor(ctx) {
    this.ctx = ctx;
    this.tool = tools[0];
    this.toolButtons = tools.map((t) => this.button($('tools'), t.label, `tool-${t.id}`, () => this.setTool(t)));
    // Undo and Redo beside Fit in the panel's top bar, which stays in sight; the rest below.
    this.commandButtons = commands.map((c) => ({
      command: c,
      button: this.button($(c.id === 'undo' || c.id === 'redo' ? 'action-buttons' : 'commands'), c.label, `command-${c.id}`, () => c.run(ctx)),
    }));
    this.setTool(this.tool);
    $('fit-run').addEventListener('click', () => this.runFit());
    $('fit-cancel').addEventListener('click', () => this.ctx.cancelFit());
  }

  // A running fit's progress (GET /api/fit/progress), or null once it has ended.
  showFitProgress(p) {
    const running = p !== null && (p.state === 'running' || p.state === 'cancelling');
    $('fit-progress').hidden = !running;
    $('fit-run').disabled = running;
    document.body.dataset.fitProgress = p === null ? '' : String(p.fraction);
    if (!running) return;
    $('fit-progress-bar').value = p.fraction;
    $('fit-progress-text').textContent =
      p.state === 'cancelling' ? 'cancelling…' : `${p.stage} ${Math.round(100 * p.stage_fraction)} % · ${Math.round(100 * p.fraction)} % in all · ${p.seconds.toFixed(1)} s`;
    $('fit-cancel').disabled = p.state === 'cancelling';
  }

  // The fit panel's options as the body of POST /api/fit.
  fitOptions() {
    const options = {
      control_points: Number($('fit-control-points').value),
      parametrization: $('fit-parametrization').value,
      corrections: Number($('fit-corrections').value),
      relaxation: Number($('fit-relaxation').value.trim()),
      smoothing: Number($('fit-smoothing').value.trim()),
      fairness_rounds: Number($('fit-fairness-rounds').value),
      walk: $('fit-walk').checked,
    };
    const t = $('fit-tolerance').value.trim();
    options.tolerance = t === '' ? null : Number(t);
    return options;
  }

  runFit() {
    const o = this.fitOptions();
    const most = Number($('fit-control-points').max);
    if (o.control_points > most) return this.message(`fit: at most ${most} control points per side fit the memory budget for this layout`, true);
    if (!Number.isInteger(o.control_points)) return this.message('fit: the control points must be a whole number', true);
    if (o.tolerance !== null && !(o.tolerance > 0)) return this.message('fit: the tolerance must be empty or a positive number', true);
    if (!Number.isInteger(o.corrections) || o.corrections < 0) return this.message('fit: the parameter corrections must be a whole number >= 0', true);
    if ($('fit-relaxation').value.trim() === '' || !(o.relaxation >= 1 && o.relaxation <= 2)) return this.message('fit: the relaxation must be a number from 1 to 2', true);
    if ($('fit-smoothing').value.trim() === '' || !(o.smoothing >= 0 && o.smoothing <= 1e6)) return this.message('fit: the smoothing must be a number from 0 to 1e6', true);
    if (!Number.isInteger(o.fairness_rounds) || o.fairness_rounds < 0 || o.fairness_rounds > 100) return this.message('fit: the fairness rounds must be a whole number from 0 to 100', true);
    this.ctx.fit(o);
  }

  // The last fit's summary (/api/fit), or null.
  showFit(f) {
    const show = $('show-fit');
    document.body.dataset.fit = f === null ? 'none' : f.stale ? 'stale' : 'fresh';
    show.disabled = f === null;
    if (f === null) {
      $('fit-summary').textContent = '';
      return;
    }
    const d = f.deviation;
    $('fit-summary').textContent =
      `${f.patches} quad patches, ${f.control_points}×${f.control_points} control points (${f.parametrization}, ${f.corrections} parameter corrections)\n` +
      `quadrangulation: ${f.quadrangulation.pairs_merged} triangle pairs merged, ${f.quadrangulation.triangles_walked} triangles joined through quads, ${f.quadrangulation.triangles_to_boundary} walked to the boundary, ${f.quadrangulation.triangles_split} split into three\n` +
      `deviation max ${d.max.toPrecision(3)} (${(100 * d.max_relative).toPrecision(3)}% of the diagonal), rms ${d.rms.toPrecision(3)}\n` +
      `surface to mesh max ${f.surface_to_mesh.max.toPrecision(3)} (${(100 * f.surface_to_mesh.max_relative).toPrecision(3)}%, patch ${f.surface_to_mesh.worst_patch})\n` +
      (f.fairness.rounds > 0 ? `fairness: ${f.fairness.rounds} rounds, round ${f.fairness.kept} kept, ${f.fairness.raised_patches} patches stiffer\n` : '') +
      (f.tolerance !== null ? `tolerance ${f.tolerance.toPrecision(3)} ${f.tolerance_met ? 'met' : 'NOT met'}\n` : '') +
      (f.stale ? 'the layout changed since this fit: fit again' : `${f.refitted ? (f.refitted < f.patches ? `${f.refitted} of ${f.patches} patches refitted (the others kept)` : `${f.refitted} patches fitted`) : 'reused'} in ${f.seconds.toFixed(2)} s`);
    $('fit-legend-max').textContent = (f.tolerance ?? d.max).toPrecision(3);
    this.showPatchStatistics(f, f.tolerance ?? d.max);
  }

  // Per fitted patch, its largest and rms deviation, its points and how far its surface comes from
  // the mesh (a bulge between the points), the worst first, each with its largest deviation's
  // colour on the legend's scale.
  showPatchStatistics(f, scale) {
    const table = $('fit-patches');
    table.querySelector('caption').textContent = `${f.per_patch.length} fitted patches, the worst first`;
    const body = table.querySelector('tbody');
    body.replaceChildren();
    const rgb = (c) => `rgb(${c.map((x) => Math.round(255 * x)).join(', ')})`;
    for (const p of [...f.per_patch].sort((a, b) => b.max - a.max || a.id - b.id)) {
      const row = body.insertRow();
      row.dataset.patch = String(p.id);
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = rgb(deviationColor(p.max, scale > 0 ? scale : 1));
      row.insertCell().appendChild(swatch);
      for (const text of [String(p.id), p.max.toPrecision(3), p.rms.toPrecision(3), String(p.points), p.surface_to_mesh_max.toPrecision(3)]) row.insertCell().textContent = text;
    }
  }

  button(parent, label, id, onClick) {
    const b = document.createElement('button');
    b.textContent = label;
    b.id = id;
    b.addEventListener('click', onClick);
    parent.appendChild(b);
    return b;
  }

  // Escape: the tool forgets a pending selection (the first of two picks).
  cancelSelection() {
    this.tool?.reset?.(this.ctx);
    this.message(`${this.tool.label}: selection cancelled`);
  }

  setTool(tool) {
    this.tool?.reset?.(this.ctx);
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
    if (s.fit_limits) this.showFitLimits(s.fit_limits);
  }

  // The control points a fit of this layout may have within the server's memory budget
  // (GET /api/fit/limits, or the session's "fit_limits").
  showFitLimits(l) {
    const most = Math.max(4, Math.min(200, l.largest_control_points));
    $('fit-control-points').max = String(most);
    $('fit-limit').textContent = `at most ${most} control points per side for ${l.quads} quads within the memory budget of ${(l.memory_budget / 1e9).toFixed(1)} GB`;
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
    if (hit.kind === 'fit') {
      const s = hit.patch;
      if (!s) return void (h.textContent = '');
      return void (h.textContent =
        `fitted patch ${s.id} (quad patch ${s.origin} of the fitted layout)\n${s.points} points\n` +
        `max deviation ${s.max.toPrecision(3)}, rms ${s.rms.toPrecision(3)}\nhere: ${hit.deviation.toPrecision(3)}` +
        (s.flipped_faces ? `\n${s.flipped_faces} folded faces in its parametrization` : ''));
    }
    const p = hit.patch;
    if (!p) return void (h.textContent = '');
    h.textContent =
      `patch ${p.id}: ${p.kind}\n${p.faces} faces, area ${p.area.toPrecision(4)}\n` +
      `curves ${p.sides.map((s) => s.curve).join(', ')}\ncorners ${p.corners.join(', ')}\n` +
      `neighbours ${p.neighbours.map((n) => n ?? 'boundary').join(', ')}`;
  }
}
