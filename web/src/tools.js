// What clicking on the view does. A tool turns picks (what is under the pointer: the surface, a
// patch, a corner) into edit-script operations, which the page posts to /api/edit; the server
// applies or refuses them. Adding an edit to the page = adding a tool here (and the operation on
// the server, src/viewer/view_ops.cpp).
//
// A tool: { id, label, help, onPick(hit, ctx) -> operation or null }. A pick `hit` is
//   { kind: 'surface', point: [x,y,z], patch }     the surface (patch id when the layout is shown)
//   { kind: 'corner', id, position, user }          a layout corner
//   { kind: 'user_corner', index, at }              a user corner point
// Tools that need several picks (merge: two patches; split: two boundary points) keep their own
// selection between calls and return the operation on the last pick. ctx.layout() is the layout
// shown (/api/layout).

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
];

// Buttons that are not picks: each posts to a route or downloads a file.
// { id, label, run(ctx), enabled(session) }
export const commands = [
  { id: 'undo', label: 'Undo', run: (ctx) => ctx.change('/api/undo'), enabled: (s) => s.history.can_undo },
  { id: 'redo', label: 'Redo', run: (ctx) => ctx.change('/api/redo'), enabled: (s) => s.history.can_redo },
  { id: 'download-layout', label: 'Layout JSON', run: (ctx) => ctx.download('/api/layout.json', 'layout.json'), enabled: () => true },
  { id: 'download-edits', label: 'Edit script', run: (ctx) => ctx.download('/api/edits.json', 'edits.json'), enabled: () => true },
];
