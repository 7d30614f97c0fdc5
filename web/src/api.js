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
