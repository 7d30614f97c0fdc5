// The server's JSON API (src/viewer/view_api.h lists the routes).

// A refusal: the HTTP status, the server's reason, and the place it names ([x, y, z] or null).
export class ApiError extends Error {
  constructor(status, message, at = null) {
    super(message);
    this.status = status;
    this.at = at;
  }
}

async function answer(response) {
  const text = await response.text();
  let body;
  try {
    body = text ? JSON.parse(text) : {};
  } catch {
    throw new ApiError(response.status, `the server sent something that is not JSON (HTTP ${response.status})`);
  }
  if (!response.ok) throw new ApiError(response.status, body.error ?? `HTTP ${response.status}`, body.at ?? null);
  return body;
}

export async function get(path) {
  return answer(await fetch(path, { cache: 'no-store' }));
}

// An array bundle (src/viewer/array_bundle.h): its JSON, with "arrays" holding each array as a
// typed array over the bytes received (no copy).
export function readBundle(buffer) {
  const text = (at, n) => new TextDecoder().decode(new Uint8Array(buffer, at, n));
  if (buffer.byteLength < 12 || text(0, 8) !== 'MFBUNDLE') throw new ApiError(0, 'the server sent something that is not an array bundle');
  const n = new DataView(buffer).getUint32(8, true);
  const doc = JSON.parse(text(12, n));
  const start = 12 + 4 * Math.ceil(n / 4);
  const types = { float32: Float32Array, uint32: Uint32Array, int32: Int32Array };
  for (const [name, a] of Object.entries(doc.arrays)) doc.arrays[name] = new types[a.type](buffer, start + a.offset, a.count);
  return doc;
}

export async function bundle(path) {
  const response = await fetch(path, { cache: 'no-store' });
  if (!response.ok) return answer(response);
  return readBundle(await response.arrayBuffer());
}

// POST a JSON body (the server refuses anything but application/json).
export async function post(path, body = {}) {
  return answer(await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
  }));
}

function bytes(base64) {
  const s = atob(base64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
  return out.buffer;
}

// Base64 little-endian arrays as typed arrays (the machines browsers run on are little-endian).
export const float32 = (b64) => new Float32Array(bytes(b64));
export const uint32 = (b64) => new Uint32Array(bytes(b64));
export const int32 = (b64) => new Int32Array(bytes(b64));

// Saves what a download route sends under its file name.
export function download(path, fileName) {
  const a = document.createElement('a');
  a.href = path;
  a.download = fileName;
  document.body.appendChild(a);
  a.click();
  a.remove();
}
