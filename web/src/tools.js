// What clicking on the view does. A tool turns picks (what is under the pointer: the surface, a
// patch, a corner) into edit-script operations, which the page posts to /api/edit; the server
// applies or refuses them. Adding an edit to the page = adding a tool here (and the operation on
// the server, src/viewer/view_ops.cpp).
//
// A tool: { id, label, help, onPick(hit, ctx) -> operation or null, reset(ctx)?, onDrag? }. A pick `hit` is
//   { kind: 'surface', point: [x,y,z], patch }     the surface (patch id when the layout is shown)
//   { kind: 'corner', id, position, user }          a layout corner
//   { kind: 'user_corner', index, at }              a user corner point
// Tools that need several picks (merge: two patches; split: two boundary points) keep their own
// selection between calls and return the operation on the last pick; ctx.select shows it.
// A tool with onDrag(from, hit, ctx) takes a press on a corner, a drag and a release on the surface.
// ctx.layout() is the layout shown (/api/layout); ctx.showRegion(corner id or null) shows where a
// corner may be moved to, ctx.snap(point) is the point of that region nearest to a point.

const v3 = { sub: (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]], dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2] };

// The point of segment [a, b] nearest to p, and its squared distance.
function nearestOnSegment(p, a, b) {
  const ab = v3.sub(b, a);
  const len2 = v3.dot(ab, ab);
  const t = len2 > 0 ? Math.min(1, Math.max(0, v3.dot(v3.sub(p, a), ab) / len2)) : 0;
  const q = [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]];
  const d = v3.sub(p, q);
  return { point: q, d2: v3.dot(d, d) };
}

// The nearest point to p on the given curves (ids; all when null): { curve, point, d2 }.
export function nearestCurvePoint(layout, p, curveIds = null) {
  let best = null;
  for (const c of layout.curves) {
    if (curveIds && !curveIds.includes(c.id)) continue;
    const pts = c.positions;
    for (let i = 0; i + 1 < pts.length; ++i) {
      const n = nearestOnSegment(p, pts[i], pts[i + 1]);
      if (!best || n.d2 < best.d2) best = { curve: c.id, point: n.point, d2: n.d2 };
    }
  }
  return best;
}

export const tools = [
  {
    id: 'corners',
    label: 'Corners',
    help: 'Click the surface to add a user corner; click a red user corner to remove it. The segmentation runs again after each.',
    onPick(hit, ctx) {
      if (hit.kind === 'user_corner') return { op: 'remove_corner', at: hit.at };
      if (hit.kind === 'corner') {
        // The layout corner of a user corner stands for it; for a corner of its own the server
        // says why it cannot be removed.
        const user = hit.user && ctx.layout().user_corners.find((u) => u.corner === hit.id);
        return { op: 'remove_corner', at: user ? user.at : hit.position };
      }
      if (hit.kind === 'surface') return { op: 'add_corner', at: hit.point };
      return null;
    },
  },
  {
    id: 'merge',
    label: 'Merge',
    help: 'Click two neighbouring triangle patches: they become one quad.',
    reset(ctx) { this.first = null; ctx.select(null); },
    onPick(hit, ctx) {
      if (hit.kind !== 'surface' || !hit.patch) return null;
      if (this.first == null || this.first === hit.patch.id) {
        this.first = hit.patch.id;
        ctx.select({ patches: [this.first] });
        ctx.note(`merge: patch ${this.first} selected; click a neighbouring triangle patch`);
        return null;
      }
      const op = { op: 'merge', patches: [this.first, hit.patch.id] };
      this.reset(ctx);
      return op;
    },
  },
  {
    id: 'split',
    label: 'Split',
    help: 'Click inside a patch near its boundary twice (not on one side): a new curve between the two boundary points splits it.',
    reset(ctx) { this.first = null; ctx.select(null); },
    onPick(hit, ctx) {
      if (hit.kind !== 'surface' || !hit.patch) return null;
      const patch = this.first ? this.first.patch : hit.patch.id;
      const sides = ctx.layout().patches.find((p) => p.id === patch).sides.map((s) => s.curve);
      const on = nearestCurvePoint(ctx.layout(), hit.point, sides);
      if (!this.first) {
        this.first = { patch, point: on.point };
        ctx.select({ patches: [patch], points: [on.point] });
        ctx.note(`split: patch ${patch}, first point on curve ${on.curve}; click the second boundary point`);
        return null;
      }
      const op = { op: 'split', patch, from: this.first.point, to: on.point };
      this.reset(ctx);
      return op;
    },
  },
  {
    id: 'move',
    label: 'Move corner',
    help: 'Drag a corner over the surface to its new place (or click it, then click where it goes); the green region is where it may go, and it snaps to it; its curves are re-routed.',
    reset(ctx) { this.corner = null; ctx.select(null); ctx.showRegion(null); },
    onPick(hit, ctx) {
      if (hit.kind === 'corner') {
        this.corner = hit.id;
        ctx.select({ points: [hit.position] });
        ctx.showRegion(hit.id);
        ctx.note(`move: corner ${hit.id} selected; click where it goes (in the green region)`);
        return null;
      }
      if (hit.kind !== 'surface' || this.corner == null) return null;
      const op = { op: 'move_corner', corner: this.corner, to: ctx.snap(hit.point) };
      this.reset(ctx);
      return op;
    },
    onDrag(from, hit, ctx) {
      const op = from.kind === 'corner' && hit?.kind === 'surface' ? { op: 'move_corner', corner: from.id, to: ctx.snap(hit.point) } : null;
      this.reset(ctx);
      return op;
    },
  },
  {
    id: 'reroute',
    label: 'Reroute curve',
    help: 'Click near a curve to select it, then click the point it should pass through.',
    reset(ctx) { this.curve = null; ctx.select(null); },
    onPick(hit, ctx) {
      if (hit.kind !== 'surface') return null;
      if (this.curve == null) {
        const near = nearestCurvePoint(ctx.layout(), hit.point);
        if (!near) return null;
        this.curve = near.curve;
        ctx.select({ curves: [this.curve] });
        ctx.note(`reroute: curve ${this.curve} selected; click the point it should pass through`);
        return null;
      }
      const op = { op: 'reroute_curve', curve: this.curve, through: hit.point };
      this.reset(ctx);
      return op;
    },
  },
];

const fitFresh = (s) => s.fit !== null && !s.fit.stale;

// Buttons that are not picks: each posts to a route or downloads a file.
// { id, label, run(ctx), enabled(session) }
export const commands = [
  { id: 'undo', label: 'Undo', run: (ctx) => ctx.change('/api/undo'), enabled: (s) => s.history.can_undo },
  { id: 'redo', label: 'Redo', run: (ctx) => ctx.change('/api/redo'), enabled: (s) => s.history.can_redo },
  { id: 'quadrangulate', label: 'All quads', run: (ctx) => ctx.edit({ op: 'quadrangulate' }), enabled: (s) => s.layout.patches.triangles > 0 },
  { id: 'download-layout', label: 'Layout JSON', run: (ctx) => ctx.download('/api/layout.json', 'layout.json'), enabled: () => true },
  { id: 'download-edits', label: 'Edit script', run: (ctx) => ctx.download('/api/edits.json', 'edits.json'), enabled: () => true },
  { id: 'download-step', label: 'STEP', run: (ctx) => ctx.download('/api/fit.step', 'fit.step'), enabled: fitFresh },
  { id: 'download-iges', label: 'IGES', run: (ctx) => ctx.download('/api/fit.iges', 'fit.iges'), enabled: fitFresh },
];
