// Line segments drawn a fixed number of CSS pixels wide whatever the zoom. Each segment is a quad
// of two triangles widened in the vertex shader, and all of them are one non-instanced draw:
// three's LineSegments2 draws an instance per segment, which software WebGL (SwiftShader) runs at
// about 25 µs per segment, a third of a second for the 13k segments of a 100k-face layout.
import * as THREE from 'three';
import { sharedMaterial } from './materials.js';

const vertexShader = `
uniform vec2 resolution;
uniform float linewidth;
attribute vec3 other;
attribute float side;
void main() {
  vec4 a = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
  vec4 b = projectionMatrix * modelViewMatrix * vec4(other, 1.0);
  // A segment crossing the near plane is cut there; one wholly behind it is not drawn.
  float da = a.z + a.w, db = b.z + b.w;
  if (da < 0.0 && db < 0.0) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); return; }
  if (da < 0.0) a = mix(a, b, da / (da - db));
  if (db < 0.0) b = mix(b, a, db / (db - da));
  vec2 half_size = 0.5 * resolution;
  vec2 d = (b.xy / b.w - a.xy / a.w) * half_size;
  float len = length(d);
  vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  // Across by half the width, and out past this end by as much (square ends close the joins).
  vec2 offset = (vec2(-dir.y, dir.x) * side - dir) * 0.5 * linewidth;
  a.xy += offset / half_size * a.w;
  gl_Position = a;
}`;

const fragmentShader = `
uniform vec3 color;
void main() {
  gl_FragColor = vec4(color, 1.0);
  #include <colorspace_fragment>
}`;

// Segments as a flat array of x, y, z pairs (6 numbers each). The material's uniforms hold the
// width (`linewidth`, CSS pixels) and the canvas size it is measured in (`resolution`, set by the
// view whenever the canvas changes size); `onTop` draws them over everything.
export function screenLines(segments, color, pixels, onTop = false) {
  const m = Math.floor(segments.length / 6);
  const position = new Float32Array(12 * m), other = new Float32Array(12 * m), side = new Float32Array(4 * m);
  const index = new Uint32Array(6 * m);
  for (let s = 0; s < m; ++s) {
    for (let k = 0; k < 3; ++k) {
      const a = segments[6 * s + k], b = segments[6 * s + 3 + k];
      position[12 * s + k] = position[12 * s + 3 + k] = a;
      position[12 * s + 6 + k] = position[12 * s + 9 + k] = b;
      other[12 * s + k] = other[12 * s + 3 + k] = b;
      other[12 * s + 6 + k] = other[12 * s + 9 + k] = a;
    }
    side.set([1, -1, 1, -1], 4 * s);
    // Seen from A, vertices 0 and 3 lie on one side, 1 and 2 on the other.
    index.set([4 * s, 4 * s + 1, 4 * s + 2, 4 * s, 4 * s + 2, 4 * s + 3], 6 * s);
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(position, 3));
  g.setAttribute('other', new THREE.BufferAttribute(other, 3));
  g.setAttribute('side', new THREE.BufferAttribute(side, 1));
  g.setIndex(new THREE.BufferAttribute(index, 1));
  g.userData.segments = m;
  const material = sharedMaterial(`lines ${color} ${pixels} ${onTop}`, () => {
    const m = new THREE.ShaderMaterial({
      uniforms: {
        color: { value: new THREE.Color(color) },
        linewidth: { value: pixels },
        resolution: { value: new THREE.Vector2(1, 1) },
      },
      vertexShader,
      fragmentShader,
      depthTest: !onTop,
      side: THREE.DoubleSide,
    });
    m.isScreenLines = true;
    return m;
  });
  const lines = new THREE.Mesh(g, material);
  lines.userData.pixels = pixels;
  // Not a pick target: the raycaster would test the unwidened segments as triangles.
  lines.raycast = () => {};
  return lines;
}
