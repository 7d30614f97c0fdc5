#include "meshfit/export/network_obj.h"

#include <charconv>
#include <sstream>
#include <string>

#include "meshfit/core/atomic_file.h"
#include "meshfit/core/error.h"

namespace meshfit {
namespace {

[[noreturn]] void fail(const std::string& msg) { throw InvalidInputError("tessellation: " + msg); }

void check(const PatchNetwork& network, const PatchSides& sides, int resolution) {
  std::ostringstream m;
  if (resolution < 1) {
    m << "resolution must be at least 1, not " << resolution;
    fail(m.str());
  }
  if (sides.size() != network.patches.size()) {
    m << sides.size() << " patch side lists for " << network.patches.size() << " patches";
    fail(m.str());
  }
  for (std::size_t p = 0; p < sides.size(); ++p)
    for (const PatchSide& s : sides[p])
      if (!s.curve.valid() || s.curve.index() >= network.map.curve.size() || network.map.curve[s.curve.index()].empty()) {
        m << "patch " << p << ": curve " << s.curve.value() << " has no control points";
        fail(m.str());
      }
}

}  // namespace

NetworkTessellation tessellate_network(const PatchNetwork& network, const PatchSides& sides, int resolution) {
  check(network, sides, resolution);
  const int r = resolution;
  const std::size_t n_curves = network.map.curve.size();
  NetworkTessellation t;
  t.soup.source = "tessellation";
  auto& pos = t.soup.positions;

  // Corners, by their unknown.
  std::vector<std::int64_t> corner_vertex(network.unknowns.size(), -1);
  auto corner = [&](std::int32_t unknown) {
    std::int64_t& v = corner_vertex[static_cast<std::size_t>(unknown)];
    if (v < 0) {
      v = static_cast<std::int64_t>(pos.size());
      pos.push_back(network.unknowns[static_cast<std::size_t>(unknown)]);
    }
    return v;
  };
  for (std::size_t c = 0; c < n_curves; ++c)
    if (!network.map.curve[c].empty()) corner(network.map.curve[c].front()), corner(network.map.curve[c].back());
  // Curve interiors: curve_first[c] + k - 1 is sample k of curve c, 0 < k < r.
  std::vector<std::int64_t> curve_first(n_curves, -1);
  for (std::size_t c = 0; c < n_curves; ++c) {
    if (network.map.curve[c].empty()) continue;
    const BSplineCurve curve = network.curve(c);
    curve_first[c] = static_cast<std::int64_t>(pos.size());
    for (int k = 1; k < r; ++k) pos.push_back(curve.evaluate(static_cast<double>(k) / r));
  }
  // The vertex of curve c's sample k (0..r).
  auto curve_vertex = [&](std::size_t c, int k) {
    if (k == 0) return corner(network.map.curve[c].front());
    if (k == r) return corner(network.map.curve[c].back());
    return curve_first[c] + k - 1;
  };

  std::vector<std::int64_t> grid(static_cast<std::size_t>((r + 1) * (r + 1)));
  auto at = [&](int i, int j) -> std::int64_t& { return grid[static_cast<std::size_t>(i * (r + 1) + j)]; };
  for (std::size_t p = 0; p < network.patches.size(); ++p) {
    const BSplineSurface& s = network.patches[p];
    for (int i = 0; i <= r; ++i)
      for (int j = 0; j <= r; ++j) {
        // Side and position along it in the patch's traversal (fit_input.h), or interior.
        int side = -1, along = 0;
        if (j == 0) side = 0, along = i;
        else if (i == r) side = 1, along = j;
        else if (j == r) side = 2, along = r - i;
        else if (i == 0) side = 3, along = r - j;
        if (side >= 0) {
          const PatchSide& ps = sides[p][static_cast<std::size_t>(side)];
          at(i, j) = curve_vertex(ps.curve.index(), ps.forward ? along : r - along);
        } else {
          at(i, j) = static_cast<std::int64_t>(pos.size());
          pos.push_back(s.evaluate(static_cast<double>(i) / r, static_cast<double>(j) / r));
        }
      }
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < r; ++j) {
        const std::int64_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
        const std::int64_t t1[3] = {a, b, c}, t2[3] = {a, c, d};
        t.soup.add_face(t1);
        t.soup.add_face(t2);
        t.face_patch.push_back(p);
        t.face_patch.push_back(p);
      }
  }
  return t;
}

void write_network_obj(const std::filesystem::path& path, const PatchNetwork& network, const PatchSides& sides,
                       int resolution) {
  const NetworkTessellation t = tessellate_network(network, sides, resolution);
  std::string out = "# meshfit patch network tessellation, " + std::to_string(network.patches.size()) + " patches\n";
  char buf[64];
  auto number = [&](auto v) {
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
  };
  for (const Vec3& x : t.soup.positions) {
    out += 'v';
    for (int k = 0; k < 3; ++k) out += ' ', number(x[k]);
    out += '\n';
  }
  for (std::size_t f = 0; f < t.soup.n_faces(); ++f) {
    if (f == 0 || t.face_patch[f] != t.face_patch[f - 1]) out += "g patch_", number(t.face_patch[f]), out += '\n';
    out += 'f';
    for (const std::int64_t v : t.soup.face(f)) out += ' ', number(v + 1);
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace meshfit
