// The page's materials, made once per kind and kept: View.replace does not dispose them, since
// disposing a material's last user deletes its compiled shader program, and compiling it again
// takes a software rasterizer 40–100 ms, at every edit.
const materials = new Map();

// The material of this key, made by make() the first time.
export function sharedMaterial(key, make) {
  let m = materials.get(key);
  if (!m) {
    m = make();
    m.userData.shared = true;
    materials.set(key, m);
  }
  return m;
}
