// Writes the harnesses' seed corpora, made in code: meshes of the built-in shapes in every format the
// readers know, corner files, the fixed layout as a layout file, edit scripts on it and API request
// sequences. Usage: fuzz_make_seeds OUTPUT_DIR (one folder per harness below it).

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/write_mesh.h"

namespace fs = std::filesystem;
using namespace meshfit;
using nlohmann::json;

namespace {

void write_file(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

json position(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

void mesh_seeds(const fs::path& out) {
  const std::vector<std::pair<std::string, PolygonSoup>> shapes{
      {"icosphere1", shapes::icosphere(1)}, {"grid", shapes::plane_grid(2, 2)}, {"torus", shapes::torus(6, 4)},
      {"cylinder", shapes::open_cylinder(5, 2)}, {"plate", shapes::holed_plate(1, 2)}};
  struct Target {
    const char* harness;
    const char* extension;
    MeshFormat format;
  };
  const Target targets[] = {{"obj", "obj", MeshFormat::obj},
                            {"off", "off", MeshFormat::off},
                            {"ply_ascii", "ply", MeshFormat::ply_ascii},
                            {"ply_binary", "ply", MeshFormat::ply_binary_le},
                            {"ply_binary", "ply", MeshFormat::ply_binary_be},
                            {"stl_ascii", "stl", MeshFormat::stl_ascii},
                            {"stl_binary", "stl", MeshFormat::stl_binary}};
  for (const auto& [name, soup] : shapes) {
    for (const Target& t : targets) {
      MeshAttributes attributes;
      if (name == "grid" && std::string(t.extension) == "ply") {
        // Properties the reader skips: colours, a face int, a vertex double.
        attributes.vertex_colors.assign(soup.n_vertices(), {1, 2, 3});
        attributes.face_colors.assign(soup.n_faces(), {4, 5, 6});
        attributes.face_ints.emplace_back("label", std::vector<std::int32_t>(soup.n_faces(), 7));
        attributes.vertex_doubles.emplace_back("quality", std::vector<double>(soup.n_vertices(), 0.5));
      }
      const fs::path file = out / t.harness / (name + "-" + format_name(t.format) + "." + t.extension);
      fs::create_directories(file.parent_path());
      write_mesh(file, soup, {.format = t.format}, attributes);
    }
  }
  // Texts the writers do not make: OBJ's other statements and index forms, OFF's variants.
  write_file(out / "obj" / "forms.obj",
             "# c\nmtllib a.mtl\no a\nv 0 0 0\nv 1 0 0 1\nv 0 1 0\nv 0 0 1 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\n"
             "g g\nusemtl m\ns 1\nf 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -3//1\nf 1 \\\n 3 4\nl 1 2\n");
  write_file(out / "off" / "variants.off", "COFF\n# c\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n"
                                           "1 1 0 9 9 9 9\n3 0 1 2 1 2 3\n3 1 3 2\n");
  write_file(out / "off" / "quads.off", "OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
}

void corner_seeds(const fs::path& out) {
  const SurfaceMesh& mesh = *fuzz::fixed_mesh();
  std::string lines = "# corners\n";
  json list = json::array();
  for (std::size_t v = 0; v < mesh.n_vertices(); v += 97) {
    const Vec3 p = mesh.position(Vertex(v));
    lines += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "  # vertex\n\n";
    list.push_back(position(p));
  }
  write_file(out / "corners" / "lines.txt", lines);
  write_file(out / "corners" / "array.json", list.dump());
  write_file(out / "corners" / "object.json", json{{"corners", list}}.dump(1));
  write_file(out / "corners" / "empty.json", "[]");
}

// Edits with ids and points that fit the fixed layout, so that many of them apply.
std::vector<json> sample_edits(const PatchLayout& layout) {
  const SurfaceMesh& mesh = layout.base();
  const Vec3 c0 = layout.corners()[0].point.position(mesh);
  const Curve& curve = layout.curves()[0];
  const Vec3 mid = curve.path[curve.path.size() / 2].position(mesh);
  const Vec3 a = mesh.position(Vertex(5)), b = mesh.position(Vertex(300));
  std::vector<json> edits{
      {{"op", "move_corner"}, {"corner", 0}, {"to", position(0.9 * c0 + 0.1 * mid)}},
      {{"op", "reroute_curve"}, {"curve", 0}, {"through", position(mid)}},
      {{"op", "replace_segment"}, {"curve", 0}, {"from", position(curve.path[1].position(mesh))},
       {"to", position(curve.path[curve.path.size() - 2].position(mesh))}, {"via", json::array({position(mid)})}},
      {{"op", "add_corner"}, {"at", position(a)}},
      {{"op", "remove_corner"}, {"at", position(a)}},
      {{"op", "merge"}, {"patches", {curve.left.value(), curve.right.value()}}},
      {{"op", "split"}, {"patch", curve.left.value()}, {"from", position(c0)}, {"to", position(b)}},
      {{"op", "quadrangulate"}, {"walk", false}, {"comment", "all quads"}},
  };
  return edits;
}

void layout_seeds(const fs::path& out) {
  const PatchLayout& layout = fuzz::fixed_layout();
  write_file(out / "layout_json" / "fixed.json", layout_to_text(layout));
  for (const json& e : sample_edits(layout)) {
    const std::string op = e["op"];
    write_file(out / "edit_script" / (op + ".json"), json{{"format", edit_script_format}, {"edits", {e}}}.dump(1));
    PatchLayout edited = layout;
    try {
      apply_edit_script(edited, parse_edit_script(json{{"format", edit_script_format}, {"edits", {e}}}, op));
      write_file(out / "layout_json" / ("after-" + op + ".json"), layout_to_text(edited));
    } catch (const Error&) {
    }
  }
  json all = json::array();
  for (const json& e : sample_edits(layout)) all.push_back(e);
  write_file(out / "edit_script" / "all.json", json{{"format", edit_script_format}, {"comment", "c"}, {"edits", all}}.dump());
}

void api_seeds(const fs::path& out) {
  const std::vector<json> edits = sample_edits(fuzz::fixed_layout());
  std::string all;
  for (const json& e : edits) {
    const std::string op = e["op"];
    write_file(out / "view_api" / ("edit-" + op + ".txt"), "POST /api/edit\n" + e.dump());
    all += "POST /api/edit\n" + e.dump() + "\n--\n";
  }
  all += "POST /api/undo\n\n--\nPOST /api/redo\n{}\n--\nGET /api/session\n--\nGET /api/edits.json";
  write_file(out / "view_api" / "sequence.txt", all);
  const char* gets[] = {"/", "/main.js", "/api/session", "/api/mesh", "/api/tiles", "/api/layout", "/api/patches/3",
                        "/api/layout.json", "/api/edits.json", "/api/fit", "/api/fit/surface", "/api/fit.step"};
  std::string get_all;
  for (const char* g : gets) get_all += std::string(get_all.empty() ? "" : "\n--\n") + "GET " + g;
  write_file(out / "view_api" / "gets.txt", get_all);
  write_file(out / "view_api" / "fit-refused.txt",
             "POST /api/fit\n{\"control_points\": 3, \"tolerance\": -1, \"parametrization\": \"x\", \"walk\": 1}");
  write_file(out / "view_api" / "types.txt", "POST /api/edit text/plain\n{}\n--\nPUT /api/edit\n{}\n--\nPOST /api/undo");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_seeds OUTPUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  mesh_seeds(out);
  corner_seeds(out);
  layout_seeds(out);
  api_seeds(out);
  return 0;
}
