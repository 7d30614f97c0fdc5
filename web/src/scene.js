// The 3D view: the mesh (plain, by tile or by patch), curves, corners, picking.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { float32, uint32, int32 } from './api.js';

const plainColor = [0.72, 0.75, 0.8];
const userCornerColor = new THREE.Color(0xe0201a);
const autoCornerColor = new THREE.Color(0x222222);

// Non-indexed triangles with a colour per face (flat shading shows the facets).
function faceColoredGeometry(positions, triangles, faceColor) {
  const n = triangles.length / 3;
  const pos = new Float32Array(9 * n);
  const col = new Float32Array(9 * n);
  for (let f = 0; f < n; ++f) {
    const c = faceColor(f);
    for (let k = 0; k < 3; ++k) {
      const v = triangles[3 * f + k];
      pos.set(positions.subarray(3 * v, 3 * v + 3), 9 * f + 3 * k);
      col.set(c, 9 * f + 3 * k);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3));
  g.computeVertexNormals();
  g.computeBoundingSphere();
  return g;
}

const rgb = (c) => [c[0] / 255, c[1] / 255, c[2] / 255];

function surfaceMaterial() {
  // Offset so that curves drawn on the surface are not hidden by it.
  return new THREE.MeshLambertMaterial({
    vertexColors: true, flatShading: true, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
  });
}

export class View {
  constructor(canvas) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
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
    this.show = { curves: true, corners: true };
    this.objects = {};   // base (plain), tiles, patches, curves, corners, userCorners
    this.layout = null;
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
  }

  resize() {
    const el = this.canvas.parentElement;
    this.renderer.setSize(el.clientWidth, el.clientHeight, false);
    this.camera.aspect = el.clientWidth / Math.max(1, el.clientHeight);
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
    });
  }

  replace(name, object) {
    const old = this.objects[name];
    if (old) {
      this.scene.remove(old);
      old.geometry?.dispose();
      old.material?.dispose();
    }
    this.objects[name] = object;
    if (object) this.scene.add(object);
    this.updateVisibility();
  }

  // The mesh of the session (/api/mesh). Frames it when `frame`.
  setMesh(mesh, frame) {
    this.mesh = { positions: float32(mesh.positions), triangles: uint32(mesh.triangles) };
    this.diagonal = mesh.bbox.diagonal || 1;
    const g = faceColoredGeometry(this.mesh.positions, this.mesh.triangles, () => plainColor);
    this.replace('base', new THREE.Mesh(g, surfaceMaterial()));
    if (frame) {
      const [lo, hi] = [new THREE.Vector3(...mesh.bbox.min), new THREE.Vector3(...mesh.bbox.max)];
      const center = lo.clone().add(hi).multiplyScalar(0.5);
      this.controls.target.copy(center);
      this.camera.position.copy(center).add(new THREE.Vector3(0.35, 0.45, 1).normalize().multiplyScalar(1.4 * this.diagonal));
      this.camera.near = this.diagonal / 1000;
      this.camera.far = this.diagonal * 20;
      this.camera.updateProjectionMatrix();
      this.controls.update();
    }
    this.render();
  }

  // Tiles (/api/tiles) on the session's mesh, or null.
  setTiles(tiles) {
    if (!tiles) return this.replace('tiles', null);
    const faceTile = int32(tiles.face_tile);
    const colors = tiles.colors.map(rgb);
    const g = faceColoredGeometry(this.mesh.positions, this.mesh.triangles, (f) => colors[faceTile[f]]);
    this.replace('tiles', new THREE.Mesh(g, surfaceMaterial()));
  }

  // The layout (/api/layout): the cut mesh by patch, curves, corners.
  setLayout(layout) {
    this.layout = layout;
    this.patchById = new Map(layout.patches.map((p) => [p.id, p]));
    const cut = layout.cut;
    this.facePatch = int32(cut.face_patch);
    const cutPositions = float32(cut.positions);
    const g = faceColoredGeometry(cutPositions, uint32(cut.triangles), (f) => rgb(this.patchById.get(this.facePatch[f])?.color ?? [128, 128, 128]));
    this.replace('patches', new THREE.Mesh(g, surfaceMaterial()));

    const segments = [];
    for (const curve of layout.curves) {
      const p = float32(curve.points);
      for (let i = 0; i + 5 < p.length; i += 3) segments.push(p[i], p[i + 1], p[i + 2], p[i + 3], p[i + 4], p[i + 5]);
    }
    const lines = new THREE.BufferGeometry();
    lines.setAttribute('position', new THREE.Float32BufferAttribute(segments, 3));
    this.replace('curves', new THREE.LineSegments(lines, new THREE.LineBasicMaterial({ color: 0x111111 })));

    const r = 0.008 * this.diagonal;
    this.replace('corners', this.dots(layout.corners.map((c) => c.position), r, (i) => (layout.corners[i].user ? userCornerColor : autoCornerColor)));
    this.replace('userCorners', this.dots(layout.user_corners.map((c) => c.at), 1.35 * r, () => userCornerColor));
    this.render();
  }

  dots(points, radius, color) {
    if (!points.length) return null;
    const mesh = new THREE.InstancedMesh(new THREE.SphereGeometry(radius, 12, 8), new THREE.MeshLambertMaterial(), points.length);
    const m = new THREE.Matrix4();
    points.forEach((p, i) => {
      mesh.setMatrixAt(i, m.makeTranslation(p[0], p[1], p[2]));
      mesh.setColorAt(i, color(i));
    });
    return mesh;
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
    const surface = this.coloring === 'tiles' && o.tiles ? 'tiles' : this.coloring === 'patches' && o.patches ? 'patches' : 'base';
    for (const name of ['base', 'tiles', 'patches']) if (o[name]) o[name].visible = name === surface;
    if (o.curves) o.curves.visible = this.show.curves;
    for (const name of ['corners', 'userCorners']) if (o[name]) o[name].visible = this.show.corners;
    this.visibleSurface = o[surface];
    this.render();
  }

  // Where a point [x, y, z] is on the canvas, in CSS pixels (for tests and overlays).
  screenPosition(p) {
    const rect = this.canvas.getBoundingClientRect();
    const v = new THREE.Vector3(...p).project(this.camera);
    return [((v.x + 1) / 2) * rect.width, ((1 - v.y) / 2) * rect.height];
  }

  // What is under the canvas point (x, y) in CSS pixels: corners first, then the surface.
  pick(x, y) {
    const rect = this.canvas.getBoundingClientRect();
    this.raycaster.setFromCamera(new THREE.Vector2((x / rect.width) * 2 - 1, -(y / rect.height) * 2 + 1), this.camera);
    const o = this.objects;
    const targets = [o.userCorners, o.corners, this.visibleSurface].filter((t) => t && t.visible);
    const hit = this.raycaster.intersectObjects(targets, false)[0];
    if (!hit) return null;
    if (hit.object === o.userCorners) return { kind: 'user_corner', ...this.layout.user_corners[hit.instanceId] };
    if (hit.object === o.corners) return { kind: 'corner', ...this.layout.corners[hit.instanceId] };
    const point = hit.point.toArray();
    const patch = hit.object === o.patches ? this.patchById.get(this.facePatch[hit.faceIndex]) : null;
    return { kind: 'surface', point, patch };
  }
}
