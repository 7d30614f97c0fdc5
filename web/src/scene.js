// The 3D view: the mesh (plain, by tile or by patch), curves, corners, picking.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { float32, uint32, int32 } from './api.js';
import { screenLines } from './lines.js';
import { sharedMaterial } from './materials.js';

const plainColor = [0.72, 0.75, 0.8];
const userCornerColor = new THREE.Color(0xe0201a);
const autoCornerColor = new THREE.Color(0x222222);

// Indexed triangles coloured by region (faceRegion[f]: the region of face f, or none: one region),
// flat-shaded. A vertex shared by faces of several regions is copied once per further region, so
// each face shows its region's colour while the vertices inside a region stay shared: a fifth of
// the vertices that non-indexed triangles would draw and upload (the elephant's layout: 69,589 for
// 112,700 faces). Faces keep their order (a pick's faceIndex is the face).
function regionColoredGeometry(positions, triangles, faceRegion, colorOf) {
  const nv = positions.length / 3, nf = triangles.length / 3;
  const region = new Int32Array(nv).fill(-1);  // the region of a vertex's first face, -1 before any
  // Per vertex its copies for further regions, as lists: firstCopy[v], then nextCopy[c]; copy c
  // (vertex nv + c) is of vertex copyOf[c] for region copyRegion[c].
  const firstCopy = new Int32Array(nv).fill(-1);
  let nextCopy = new Int32Array(1024), copyOf = new Int32Array(1024), copyRegion = new Int32Array(1024);
  let copies = 0;
  const index = new Uint32Array(3 * nf);
  for (let f = 0; f < nf; ++f) {
    const r = faceRegion ? faceRegion[f] : 0;
    for (let k = 0; k < 3; ++k) {
      const v = triangles[3 * f + k];
      if (region[v] === -1) region[v] = r;
      if (region[v] === r) {
        index[3 * f + k] = v;
        continue;
      }
      let c = firstCopy[v];
      while (c !== -1 && copyRegion[c] !== r) c = nextCopy[c];
      if (c === -1) {
        if (copies === copyOf.length) {
          const grow = (a) => { const b = new Int32Array(2 * a.length); b.set(a); return b; };
          nextCopy = grow(nextCopy), copyOf = grow(copyOf), copyRegion = grow(copyRegion);
        }
        c = copies++;
        copyOf[c] = v, copyRegion[c] = r, nextCopy[c] = firstCopy[v], firstCopy[v] = c;
      }
      index[3 * f + k] = nv + c;
    }
  }
  const n = nv + copies;
  const pos = new Float32Array(3 * n);
  pos.set(positions.subarray(0, 3 * nv));
  const col = new Uint8Array(3 * n);
  const byRegion = new Map();
  const paint = (at, r) => {
    let c = byRegion.get(r);
    if (!c) byRegion.set(r, (c = Uint8Array.from(colorOf(r), (x) => Math.round(255 * x))));
    col[3 * at] = c[0], col[3 * at + 1] = c[1], col[3 * at + 2] = c[2];
  };
  for (let v = 0; v < nv; ++v) if (region[v] !== -1) paint(v, region[v]);
  for (let c = 0; c < copies; ++c) {
    const v = copyOf[c], at = 3 * (nv + c);
    pos[at] = positions[3 * v], pos[at + 1] = positions[3 * v + 1], pos[at + 2] = positions[3 * v + 2];
    paint(nv + c, copyRegion[c]);
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3, true));
  g.setIndex(new THREE.BufferAttribute(index, 1));
  g.computeBoundingSphere();
  return g;
}

// The cut mesh's triangles (`faces` of them): the mesh's, in order, with each face in `split`
// (ascending) replaced by its pieces, those of split face k ending at ends[k] in `pieces`.
function cutTriangles(meshTriangles, faces, split, ends, pieces) {
  const out = new Uint32Array(3 * faces);
  let at = 0, from = 0, piece = 0;  // next output face, next mesh face, next piece
  for (let k = 0; k <= split.length; ++k) {
    const to = k < split.length ? split[k] : meshTriangles.length / 3;
    out.set(meshTriangles.subarray(3 * from, 3 * to), 3 * at);
    at += to - from;
    if (k === split.length) break;
    out.set(pieces.subarray(3 * piece, 3 * ends[k]), 3 * at);
    at += ends[k] - piece;
    piece = ends[k];
    from = to + 1;
  }
  if (at !== faces) throw new Error(`the layout's cut has ${faces} faces, its arrays make ${at}`);
  return out;
}

// The faces for which keep(f) holds, as their own small geometry (non-indexed positions).
function facesGeometry(positions, triangles, keep) {
  const out = [];
  for (let f = 0; 3 * f < triangles.length; ++f) {
    if (!keep(f)) continue;
    for (let k = 0; k < 3; ++k) {
      const v = triangles[3 * f + k];
      out.push(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(out), 3));
  return g;
}

const rgb = (c) => [c[0] / 255, c[1] / 255, c[2] / 255];
const selectionColor = new THREE.Color(0xffb000);
const regionColor = new THREE.Color(0x20b050);
// Where an edit landed other than asked (blue), and the place a refusal names (red).
const markColors = { landed: new THREE.Color(0x1060ff), refused: new THREE.Color(0xff1010) };
// Corner dots' diameter on the screen in CSS pixels (user corners 35 % larger).
const cornerPixels = 10;
// Curves' width on the screen in CSS pixels (selected ones wider).
export const curvePixels = 2.5;

// The patches' boundaries in a triangle mesh with a patch per face: the edges between faces of
// two patches and the edges of one face, as segments of `positions`.
function boundarySegments(positions, triangles, facePatch) {
  const patches = new Map();  // per edge, the patches of its faces
  for (let f = 0; 3 * f < triangles.length; ++f)
    for (let k = 0; k < 3; ++k) {
      const a = triangles[3 * f + k], b = triangles[3 * f + ((k + 1) % 3)];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      if (!patches.has(key)) patches.set(key, []);
      patches.get(key).push(facePatch[f]);
    }
  const segments = [];
  for (const [key, p] of patches) {
    if (p.length === 2 && p[0] === p[1]) continue;
    const [a, b] = key.split(',').map(Number);
    segments.push(positions[3 * a], positions[3 * a + 1], positions[3 * a + 2], positions[3 * b], positions[3 * b + 1], positions[3 * b + 2]);
  }
  return segments;
}

// The deviation colour scale of `meshfit fit --deviation` (deviation_color in
// src/meshfit/export/deviation.h): blue at 0, cyan, green, yellow, red at the scale; magenta above.
const rampStops = [[0, 0, 1], [0, 1, 1], [0, 1, 0], [1, 1, 0], [1, 0, 0]];
export function deviationColor(distance, scale) {
  const t = distance / scale;
  if (!(t <= 1)) return [1, 0, 1];
  const x = Math.max(t, 0) * 4;
  const i = Math.min(Math.floor(x), 3);
  const w = x - i;
  return [0, 1, 2].map((k) => (1 - w) * rampStops[i][k] + w * rampStops[i + 1][k]);
}

// The sides of the mesh's faces drawn, by GET /api/mesh's "facing": only those seen from outside
// a closed mesh (the others would be hidden behind them; not rasterizing them makes a frame a
// quarter cheaper on a software rasterizer), both otherwise.
const sides = { outward: THREE.FrontSide, inward: THREE.BackSide, both: THREE.DoubleSide };

// Offset so that curves drawn on the surface are not hidden by it.
const surfaceMaterial = (facing) => sharedMaterial(`surface ${facing}`, () => new THREE.MeshLambertMaterial({
  vertexColors: true, flatShading: true, side: sides[facing] ?? THREE.DoubleSide,
  polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
}));

// A see-through highlight over the surface (selection, hover, move region).
const overlayMaterial = (color, opacity) => sharedMaterial(`overlay ${color} ${opacity}`, () => new THREE.MeshBasicMaterial({
  color, transparent: true, opacity, side: THREE.DoubleSide, depthWrite: false,
}));

// Whether WebGL runs on a software rasterizer (SwiftShader, llvmpipe): multisampling costs one
// there about twice the rest of a frame (a 112k-triangle layout: 320 ms a frame with it, 110 ms
// without), so the view draws without it.
function softwareRenderer() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return false;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|softpipe|software/i.test(name);
}

export class View {
  constructor(canvas) {
    this.canvas = canvas;
    this.software = softwareRenderer();
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: !this.software });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(0xffffff);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 1.6));
    this.light = new THREE.DirectionalLight(0xffffff, 1.6);
    this.camera.add(this.light);
    this.scene.add(this.camera);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.addEventListener('change', () => this.render());
    this.raycaster = new THREE.Raycaster();
    this.coloring = 'patches';
    this.show = { curves: true, corners: true, fit: false };
    this.objects = {};   // base (plain), tiles, patches, fit, curves, corners, userCorners, selection*
    this.fit = null;
    this.layout = null;
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
  }

  resize() {
    const el = this.canvas.parentElement;
    this.renderer.setSize(el.clientWidth, el.clientHeight, false);
    this.camera.aspect = el.clientWidth / Math.max(1, el.clientHeight);
    this.camera.updateProjectionMatrix();
    this.sizeLines(Object.values(this.objects));
    this.render();
  }

  // Wide lines' widths are in pixels of their material's resolution: the canvas's CSS pixels.
  sizeLines(objects) {
    const r = this.canvas.getBoundingClientRect();
    for (const o of objects) if (o?.material?.isScreenLines) o.material.uniforms.resolution.value.set(r.width, r.height);
  }

  render() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.scaleDots();
      this.renderer.render(this.scene, this.camera);
    });
  }

  replace(name, object) {
    const old = this.objects[name];
    if (old) {
      this.scene.remove(old);
      old.traverse((o) => { if (o !== old) o.geometry?.dispose(); });  // the move region's dots
      old.geometry?.dispose();
      if (!old.material?.userData.shared) old.material?.dispose();
    }
    this.objects[name] = object;
    this.sizeLines([object]);
    if (object) this.scene.add(object);
    this.updateVisibility();
  }

  // The mesh of the session (/api/mesh). Frames it when `frame`.
  setMesh(mesh, frame) {
    this.mesh = { positions: float32(mesh.positions), triangles: uint32(mesh.triangles), hash: mesh.hash, facing: mesh.facing };
    this.diagonal = mesh.bbox.diagonal || 1;
    const g = regionColoredGeometry(this.mesh.positions, this.mesh.triangles, null, () => plainColor);
    this.replace('base', new THREE.Mesh(g, surfaceMaterial(this.mesh.facing)));
    this.bbox = mesh.bbox;
    if (frame) this.frame();
    this.render();
  }

  // The whole model in view, from the default direction (key F).
  frame() {
    if (!this.bbox) return;
    const [lo, hi] = [new THREE.Vector3(...this.bbox.min), new THREE.Vector3(...this.bbox.max)];
    const center = lo.clone().add(hi).multiplyScalar(0.5);
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(new THREE.Vector3(0.35, 0.45, 1).normalize().multiplyScalar(1.4 * this.diagonal));
    this.camera.near = this.diagonal / 1000;
    this.camera.far = this.diagonal * 20;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.render();
  }

  // Tiles (/api/tiles) on the session's mesh, or null; `tilesHash` says which are shown.
  setTiles(tiles) {
    this.tilesHash = tiles?.tiles_hash ?? null;
    if (!tiles) return this.replace('tiles', null);
    const colors = tiles.colors.map(rgb);
    const g = regionColoredGeometry(this.mesh.positions, this.mesh.triangles, int32(tiles.face_tile), (t) => colors[t]);
    this.replace('tiles', new THREE.Mesh(g, surfaceMaterial(this.mesh.facing)));
  }

  // The layout (/api/layout, an array bundle read by api.bundle): the cut mesh by patch, curves,
  // corners. The cut shares the vertices of the mesh shown (setMesh) and adds its own.
  setLayout(layout) {
    if (layout.hash !== this.mesh?.hash) throw new Error(`the layout is on mesh ${layout.hash}, the page has ${this.mesh?.hash}`);
    this.layout = layout;
    this.patchById = new Map(layout.patches.map((p) => [p.id, p]));
    const a = layout.arrays;
    const base = this.mesh.positions;
    const positions = new Float32Array(base.length + a.cut_added_positions.length);
    positions.set(base);
    positions.set(a.cut_added_positions, base.length);
    const triangles = cutTriangles(this.mesh.triangles, layout.cut.faces, a.cut_split_faces, a.cut_split_ends, a.cut_split_triangles);
    this.cut = { positions, triangles };
    this.facePatch = a.cut_face_patch;
    const g = regionColoredGeometry(positions, triangles, this.facePatch, (p) => rgb(this.patchById.get(p)?.color ?? [128, 128, 128]));
    this.replace('patches', new THREE.Mesh(g, surfaceMaterial(this.mesh.facing)));

    // Each curve's points: `xyz` (3 numbers each), and as [x, y, z] arrays (`positions`, made when
    // first asked for: the tools and the selection ask for a few curves).
    const p = a.curve_points;
    let n = 0;
    for (const curve of layout.curves) {
      const [first, count] = curve.points;
      const xyz = p.subarray(3 * first, 3 * (first + count));
      let positions = null;
      curve.xyz = xyz;
      Object.defineProperty(curve, 'positions', {
        configurable: true,
        get: () => (positions ??= Array.from({ length: count }, (_, i) => [xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]])),
      });
      n += Math.max(0, count - 1);
    }
    const segments = new Float32Array(6 * n);
    let at = 0;
    for (const { xyz } of layout.curves)
      for (let i = 0; i + 3 < xyz.length; i += 3, at += 6) segments.set(xyz.subarray(i, i + 6), at);
    this.replace('curves', screenLines(segments, 0x111111, curvePixels));

    this.replace('corners', this.dots(layout.corners.map((c) => c.position), cornerPixels, (i) => (layout.corners[i].user ? userCornerColor : autoCornerColor)));
    this.replace('userCorners', this.dots(layout.user_corners.map((c) => c.at), 1.35 * cornerPixels, () => userCornerColor));
    this.replace('hover', null);
    this.select(null);
    this.render();
  }

  // The fitted surfaces (/api/fit/surface) coloured by deviation, with `summary` (/api/fit) for
  // the per-patch statistics; null removes them.
  setFit(surface, summary) {
    if (!surface) {
      this.fit = null;
      this.replace('fitBoundaries', null);
      return this.replace('fit', null);
    }
    const positions = float32(surface.positions);
    const deviation = float32(surface.deviation);
    const scale = surface.scale > 0 ? surface.scale : 1;
    const colors = new Float32Array(positions.length);
    for (let v = 0; v < deviation.length; ++v) colors.set(deviationColor(deviation[v], scale), 3 * v);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    g.setIndex(new THREE.BufferAttribute(uint32(surface.triangles), 1));
    g.computeVertexNormals();
    g.computeBoundingSphere();
    const material = sharedMaterial('fit', () => new THREE.MeshLambertMaterial({
      vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    }));
    this.fit = { facePatch: int32(surface.face_patch), deviation, scale, summary };
    this.replace('fit', new THREE.Mesh(g, material));
    this.replace('fitBoundaries', screenLines(boundarySegments(positions, uint32(surface.triangles), this.fit.facePatch), 0x111111, curvePixels));
  }

  // What a tool has picked so far, drawn over the layout: { patches: [ids], points: [[x,y,z]], curves: [ids] } or null.
  select(selection) {
    const sel = selection ?? {};
    let patchMesh = null;
    if (sel.patches?.length && this.layout) {
      const chosen = new Set(sel.patches);
      const g = facesGeometry(this.cut.positions, this.cut.triangles, (f) => chosen.has(this.facePatch[f]));
      patchMesh = new THREE.Mesh(g, overlayMaterial(selectionColor, 0.45));
    }
    this.replace('selectionPatches', patchMesh);
    this.replace('selectionPoints', sel.points?.length ? this.dots(sel.points, 1.4 * cornerPixels, () => selectionColor) : null);
    let curveLines = null;
    if (sel.curves?.length && this.layout) {
      const segments = [];
      for (const c of this.layout.curves) {
        if (!sel.curves.includes(c.id)) continue;
        for (let i = 0; i + 1 < c.positions.length; ++i) segments.push(...c.positions[i], ...c.positions[i + 1]);
      }
      curveLines = screenLines(segments, selectionColor, 1.6 * curvePixels, true);
    }
    this.replace('selectionCurves', curveLines);
    this.render();
  }

  // Where a corner may be moved to (GET /api/corners/ID/region: its vertices of the mesh), shown
  // as the faces between them and a dot at each; null hides it.
  showRegion(region) {
    let object = null;
    if (region && this.mesh) {
      const ids = uint32(region.vertices);
      const inRegion = new Uint8Array(this.mesh.positions.length / 3);
      for (const v of ids) inRegion[v] = 1;
      const t = this.mesh.triangles, keep = [];
      for (let f = 0; 3 * f < t.length; ++f) if (inRegion[t[3 * f]] && inRegion[t[3 * f + 1]] && inRegion[t[3 * f + 2]]) keep.push(t[3 * f], t[3 * f + 1], t[3 * f + 2]);
      const position = new THREE.BufferAttribute(this.mesh.positions, 3);
      const faces = new THREE.BufferGeometry();
      faces.setAttribute('position', position);
      faces.setIndex(keep);
      object = new THREE.Mesh(faces, overlayMaterial(regionColor, 0.35));
      const dots = new THREE.BufferGeometry();
      dots.setAttribute('position', position);
      dots.setIndex(Array.from(ids));
      object.add(new THREE.Points(dots, sharedMaterial('region points', () => new THREE.PointsMaterial({ color: regionColor, size: 4, sizeAttenuation: false }))));
      object.userData = { corner: region.corner, vertices: ids };
    }
    this.replace('region', object);
    this.render();
  }

  // The point of the shown region nearest to p (p itself when no region is shown).
  snapToRegion(p) {
    const ids = this.objects.region?.userData.vertices;
    if (!ids?.length) return p;
    const x = this.mesh.positions;
    let best = ids[0], bestD = Infinity;
    for (const v of ids) {
      const d = (x[3 * v] - p[0]) ** 2 + (x[3 * v + 1] - p[1]) ** 2 + (x[3 * v + 2] - p[2]) ** 2;
      if (d < bestD) bestD = d, best = v;
    }
    return [x[3 * best], x[3 * best + 1], x[3 * best + 2]];
  }

  // A mark at `point`: 'landed' (where an edit put a point, other than asked) or 'refused' (the
  // place a refusal names); null removes it.
  mark(kind, point) {
    const dot = kind ? this.dots([point], 1.8 * cornerPixels, () => markColors[kind], true) : null;
    if (dot) {
      dot.renderOrder = 10;
      dot.userData.kind = kind;
    }
    this.replace('mark', dot);
    this.render();
  }

  // Spheres at `points` that keep `pixels` across on the screen whatever the zoom: scaleDots
  // sizes each by its distance to the camera before every frame and pick.
  // The patch under the pointer drawn lighter over the layout (id, or null for none).
  hoverPatch(id) {
    if ((this.objects.hover?.userData.patch ?? null) === id) return;
    let mesh = null;
    if (id !== null && this.layout) {
      const g = facesGeometry(this.cut.positions, this.cut.triangles, (f) => this.facePatch[f] === id);
      mesh = new THREE.Mesh(g, overlayMaterial(0xffffff, 0.35));
      mesh.userData.patch = id;
    }
    this.replace('hover', mesh);
    this.render();
  }

  dots(points, pixels, color, onTop = false) {
    if (!points.length) return null;
    const material = sharedMaterial(`dots ${onTop}`, () => new THREE.MeshLambertMaterial({ depthTest: !onTop }));
    const mesh = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 12, 8), material, points.length);
    points.forEach((p, i) => mesh.setColorAt(i, color(i)));
    mesh.userData.dots = { points, pixels };
    this.scaleDots([mesh]);
    return mesh;
  }

  // A sphere of radius (pixels / 2) × the world size of a pixel at its distance from the eye.
  scaleDots(meshes = [this.objects.corners, this.objects.userCorners, this.objects.selectionPoints, this.objects.mark]) {
    const perPixel = (2 * Math.tan((this.camera.fov * Math.PI) / 360)) / Math.max(1, this.canvas.getBoundingClientRect().height);
    const eye = this.camera.position, m = new THREE.Matrix4();
    for (const mesh of meshes) {
      if (!mesh?.userData.dots) continue;
      const { points, pixels } = mesh.userData.dots;
      points.forEach((p, i) => {
        const r = (pixels / 2) * perPixel * Math.hypot(p[0] - eye.x, p[1] - eye.y, p[2] - eye.z);
        mesh.setMatrixAt(i, m.makeScale(r, r, r).setPosition(p[0], p[1], p[2]));
      });
      mesh.instanceMatrix.needsUpdate = true;
      mesh.boundingSphere = null;  // recomputed by the next raycast
    }
  }

  setColoring(mode) {
    this.coloring = mode;
    this.updateVisibility();
  }

  setShown(what, on) {
    this.show[what] = on;
    this.updateVisibility();
  }

  updateVisibility() {
    const o = this.objects;
    const surface = this.show.fit && o.fit ? 'fit'
      : this.coloring === 'tiles' && o.tiles ? 'tiles' : this.coloring === 'patches' && o.patches ? 'patches' : 'base';
    for (const name of ['base', 'tiles', 'patches', 'fit']) if (o[name]) o[name].visible = name === surface;
    // Over the fitted surfaces, their quads' boundaries take the place of the layout's curves and corners.
    const fitted = surface === 'fit';
    if (o.curves) o.curves.visible = this.show.curves && !fitted;
    if (o.fitBoundaries) o.fitBoundaries.visible = this.show.curves && fitted;
    for (const name of ['corners', 'userCorners']) if (o[name]) o[name].visible = this.show.corners && !fitted;
    this.visibleSurface = o[surface];
    this.render();
  }

  // Where a point [x, y, z] is on the canvas, in CSS pixels (for tests and overlays).
  screenPosition(p) {
    const rect = this.canvas.getBoundingClientRect();
    const v = new THREE.Vector3(...p).project(this.camera);
    return [((v.x + 1) / 2) * rect.width, ((1 - v.y) / 2) * rect.height];
  }

  // What is under the canvas point (x, y) in CSS pixels: corners first (unless `surfaceOnly`),
  // then the surface. On the fitted surfaces: { kind: 'fit', point, patch: the fit's per-patch
  // statistics, deviation } (tools take no picks there).
  pick(x, y, surfaceOnly = false) {
    this.scaleDots();
    const rect = this.canvas.getBoundingClientRect();
    this.raycaster.setFromCamera(new THREE.Vector2((x / rect.width) * 2 - 1, -(y / rect.height) * 2 + 1), this.camera);
    const o = this.objects;
    const targets = [...(surfaceOnly ? [] : [o.userCorners, o.corners]), this.visibleSurface].filter((t) => t && t.visible);
    const hit = this.raycaster.intersectObjects(targets, false)[0];
    if (!hit) return null;
    if (hit.object === o.userCorners) return { kind: 'user_corner', ...this.layout.user_corners[hit.instanceId] };
    if (hit.object === o.corners) return { kind: 'corner', ...this.layout.corners[hit.instanceId] };
    const point = hit.point.toArray();
    if (hit.object === o.fit) {
      const stats = this.fit.summary?.per_patch[this.fit.facePatch[hit.faceIndex]] ?? null;
      const near = hit.face ? Math.max(this.fit.deviation[hit.face.a], this.fit.deviation[hit.face.b], this.fit.deviation[hit.face.c]) : null;
      return { kind: 'fit', point, patch: stats, deviation: near };
    }
    const patch = hit.object === o.patches ? this.patchById.get(this.facePatch[hit.faceIndex]) : null;
    return { kind: 'surface', point, patch };
  }
}
