#pragma once
// What every successful `meshfit segment` run with layout outputs must satisfy, shared by the
// tests on shapes and on the dev corpus.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/patch_layout.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/mesh/read_mesh.h"
#include "support/test_support.h"

namespace meshfit::test {

//! The `l` lines of an OBJ file and the names of its `o` lines.
struct ObjLines {
  std::size_t l = 0;
  std::vector<std::string> names;
};

inline ObjLines obj_lines(const std::filesystem::path& path) {
  ObjLines r;
  std::istringstream in(read_file(path));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("l ", 0) == 0) ++r.l;
    if (line.rfind("o ", 0) == 0) r.names.push_back(line.substr(2));
  }
  return r;
}

//! Per face of a binary little-endian triangle PLY as `meshfit segment --colored` writes it
//! (double x y z; uchar count, int indices, uchar red green blue, int patch): colour and patch.
struct ColoredFaces {
  std::vector<std::array<std::uint8_t, 3>> colors;
  std::vector<std::int32_t> patch;
};

inline ColoredFaces read_colored_ply(const std::filesystem::path& path) {
  ColoredFaces r;
  const std::string data = read_file(path);
  const std::size_t end = data.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  const std::string header = data.substr(0, end);
  EXPECT_NE(header.find("format binary_little_endian"), std::string::npos);
  EXPECT_NE(header.find("property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                        "property int patch\n"),
            std::string::npos)
      << header;
  std::size_t n_vertices = 0, n_faces = 0;
  std::istringstream h(header);
  for (std::string line; std::getline(h, line);) {
    if (line.rfind("element vertex ", 0) == 0) n_vertices = std::stoul(line.substr(15));
    if (line.rfind("element face ", 0) == 0) n_faces = std::stoul(line.substr(13));
  }
  std::size_t at = end + 11 + n_vertices * 3 * sizeof(double);
  for (std::size_t f = 0; f < n_faces && at + 20 <= data.size(); ++f, at += 20) {
    EXPECT_EQ(static_cast<std::uint8_t>(data[at]), 3);
    std::array<std::uint8_t, 3> c;
    std::memcpy(c.data(), data.data() + at + 13, 3);
    std::int32_t p = 0;
    std::memcpy(&p, data.data() + at + 16, 4);
    r.colors.push_back(c);
    r.patch.push_back(p);
  }
  EXPECT_EQ(r.patch.size(), n_faces);
  return r;
}

//! HSV saturation of an 8-bit colour.
inline double saturation(const std::array<std::uint8_t, 3>& c) {
  const int hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
  return hi == 0 ? 0.0 : static_cast<double>(hi - lo) / hi;
}

//! Runs `meshfit segment INPUT -o --colored --curves --report [extra...]` and checks the outputs
//! against each other: the layout loads back against the mesh it belongs to and is valid, the
//! report agrees with it, the coloured PLY is its cut mesh, the OBJ has one polyline per live curve.
//! `mesh_file` is what the layout is loaded against (INPUT unless the mesh is refined).
//! Returns the report.
inline nlohmann::json expect_consistent_segment_outputs(const std::string& input, const std::vector<std::string>& extra = {}) {
  TempDir dir;
  std::vector<std::string> args{"segment", input,   "-o",       (dir / "l.json").string(), "--colored", (dir / "c.ply").string(),
                                "--curves", (dir / "k.obj").string(), "--tiles", (dir / "t.ply").string(), "--report",
                                (dir / "r.json").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};

  // The report: valid, and its layout keys all there.
  const auto j = nlohmann::json::parse(read_file(dir / "r.json"));
  for (const char* key : {"patches", "curves", "smoothed", "smoothing_fallbacks", "fallback_reasons", "valid", "violations",
                          "layout_mesh", "tiles", "corners", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"read", "build", "tiles", "layout", "validate", "write"}) EXPECT_TRUE(j["seconds"].contains(key)) << key;
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_TRUE(j["violations"].empty()) << j["violations"].dump();
  EXPECT_EQ(j["fallback_reasons"].size(), j["smoothing_fallbacks"].get<std::size_t>());

  // The layout loads back against the mesh it belongs to: the input, or the refined mesh in the tiles PLY.
  const bool refined = j["layout_mesh"]["refined"].get<bool>();
  EXPECT_EQ(refined, j["refinements"].get<int>() > 0);
  const std::string mesh_file = refined ? (dir / "t.ply").string() : input;
  EXPECT_EQ(j["layout_mesh"]["file"], refined ? nlohmann::json((dir / "t.ply").string()) : nlohmann::json(input));
  const auto mesh = std::make_shared<const SurfaceMesh>(load_mesh_or_throw(mesh_file).build.mesh);
  const PatchLayout layout = load_layout(dir / "l.json", mesh);  // validates, or throws with the violations
  EXPECT_TRUE(validate_layout(layout).empty());
  // One corner per tile (quadrangulation adds corners where it splits).
  const bool quadrangulated = j.contains("quadrangulate");
  if (quadrangulated) {
    EXPECT_GE(layout.n_alive_corners(), j["tiles"].get<std::size_t>());
  } else {
    EXPECT_EQ(layout.n_alive_corners(), j["tiles"].get<std::size_t>());
  }

  // The report agrees with the layout.
  std::size_t triangles = 0, quads = 0, interior = 0;
  for (const Patch& p : layout.patches())
    if (p.alive) (p.is_triangle() ? triangles : quads) += 1;
  for (const Curve& k : layout.curves())
    if (k.alive && !k.on_mesh_boundary()) ++interior;
  EXPECT_EQ(j["patches"]["triangles"].get<std::size_t>(), triangles);
  EXPECT_EQ(j["patches"]["quads"].get<std::size_t>(), quads);
  EXPECT_EQ(triangles + quads, layout.n_alive_patches());
  EXPECT_EQ(j["curves"].get<std::size_t>(), layout.n_alive_curves());
  // Smoothing counts are the rough layout's (before quadrangulation changed the curves).
  if (!quadrangulated) {
    EXPECT_EQ(j["smoothed"].get<std::size_t>() + j["smoothing_fallbacks"].get<std::size_t>(), j["smooth"].get<bool>() ? interior : 0);
  }

  // The coloured PLY is the cut mesh, with a patch id per face.
  const CutLayout cut = layout.cut();
  EXPECT_EQ(read_mesh(dir / "c.ply").n_faces(), cut.mesh.n_faces());
  EXPECT_EQ(j["cut_faces"].get<std::size_t>(), cut.mesh.n_faces());
  const std::string ply = read_file(dir / "c.ply");
  EXPECT_NE(ply.find("property int patch"), std::string::npos);
  EXPECT_NE(ply.find("property uchar red"), std::string::npos);
  const ColoredFaces colored = read_colored_ply(dir / "c.ply");
  std::map<std::int32_t, std::array<std::uint8_t, 3>> color_of_patch;
  for (std::size_t f = 0; f < colored.patch.size() && f < cut.face_patch.size(); ++f) {
    if (colored.patch[f] != cut.face_patch[f].value()) {
      ADD_FAILURE() << "face " << f << ": patch " << colored.patch[f] << " in the PLY, " << cut.face_patch[f].value() << " in the layout";
      break;
    }
    const auto [it, fresh] = color_of_patch.emplace(colored.patch[f], colored.colors[f]);
    EXPECT_EQ(it->second, colored.colors[f]) << "patch " << colored.patch[f] << " has two colours";
  }
  // One colour per patch, different patches different colours; triangles pastel, quads saturated.
  std::set<std::array<std::uint8_t, 3>> distinct;
  for (const auto& [p, c] : color_of_patch) {
    distinct.insert(c);
    if (layout.patch(PatchId(static_cast<std::size_t>(p))).is_triangle())
      EXPECT_LT(saturation(c), 0.4) << "triangle patch " << p;
    else
      EXPECT_GT(saturation(c), 0.6) << "quad patch " << p;
  }
  EXPECT_EQ(distinct.size(), color_of_patch.size());
  EXPECT_EQ(color_of_patch.size(), layout.n_alive_patches());

  // One polyline per live curve, named by its id.
  const ObjLines obj = obj_lines(dir / "k.obj");
  EXPECT_EQ(obj.l, layout.n_alive_curves());
  std::set<std::string> expected;
  for (std::size_t k = 0; k < layout.curves().size(); ++k)
    if (layout.curves()[k].alive) expected.insert("curve_" + std::to_string(k));
  EXPECT_EQ(std::set<std::string>(obj.names.begin(), obj.names.end()), expected);
  return j;
}

}  // namespace meshfit::test
