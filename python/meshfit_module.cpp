// The Python module `meshfit`: the library's one pipeline (fit_job.h, the job of `meshfit fit`)
// over numpy arrays. Arrays handed out are read-only views of the library's own storage where its
// layout allows (mesh vertices and faces, knots); the GIL is released while the library works
// (building a mesh, segmenting, editing, fitting, writing, evaluating).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/export/export_network.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/layout/patch_layout.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/load_mesh.h"
#include "meshfit/pipeline/fit_job.h"
#include "meshfit/segmentation/corners.h"

namespace py = pybind11;
using namespace meshfit;

namespace {

using MeshPtr = std::shared_ptr<const LoadedMesh>;

// --- conversions

//! JSON to Python objects (and back) through the json module's text: doubles round-trip exactly.
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

std::string json_text(py::handle o) { return py::module_::import("json").attr("dumps")(o).cast<std::string>(); }

//! A setting's value of the wrong kind.
[[noreturn]] void bad_kind(const std::string& option, const char* expected, py::handle value) {
  throw OptionError(option + ": expected " + expected + ", got " + py::repr(value).cast<std::string>());
}

bool is_bool(py::handle h) { return py::isinstance<py::bool_>(h) || py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>() == "bool_"; }

long long as_integer(const std::string& option, py::handle h) {
  if (is_bool(h) || !PyIndex_Check(h.ptr())) bad_kind(option, "a whole number", h);
  int overflow = 0;
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(h.ptr()));
  const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow || (v == -1 && PyErr_Occurred())) {
    PyErr_Clear();
    throw OptionError(option + " " + py::repr(h).cast<std::string>() + ": out of range");
  }
  return v;
}

int as_int(const std::string& option, py::handle h) {
  const long long v = as_integer(option, h);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw OptionError(option + " " + std::to_string(v) + ": out of range");
  return static_cast<int>(v);
}

double as_double(const std::string& option, py::handle h) {
  if (is_bool(h) || !(PyFloat_Check(h.ptr()) || PyIndex_Check(h.ptr()) || py::hasattr(h, "__float__"))) bad_kind(option, "a number", h);
  if (py::isinstance<py::str>(h)) bad_kind(option, "a number", h);
  return py::float_(py::reinterpret_borrow<py::object>(h)).cast<double>();
}

bool as_bool(const std::string& option, py::handle h) {
  if (!is_bool(h)) bad_kind(option, "True or False", h);
  return h.cast<bool>();
}

bool is_path(py::handle h) { return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"); }

std::string as_path(const std::string& option, py::handle h) {
  if (!is_path(h)) bad_kind(option, "a path", h);
  return py::module_::import("os").attr("fspath")(h).cast<std::string>();
}

std::string as_str(const std::string& option, py::handle h) {
  if (!py::isinstance<py::str>(h)) bad_kind(option, "a string", h);
  return h.cast<std::string>();
}

//! A choice of `names` (any case), as the command-line option takes it.
template <class T>
T as_choice(const std::string& option, py::handle h, std::initializer_list<std::pair<const char*, T>> names) {
  std::string s = as_str(option, h);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string known;
  for (const auto& [name, value] : names) {
    if (s == name) return value;
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  throw OptionError(option + " " + py::repr(h).cast<std::string>() + ": expected one of " + known);
}

//! An (n, k) array of `T` (a float64 or an integer array; other dtypes are refused, not cast).
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> as_matrix(const char* what, py::handle h, py::ssize_t columns,
                                                                    bool at_least = false) {
  if (!py::isinstance<py::array>(h)) {
    // Lists and tuples are welcome: numpy decides their dtype.
    if (!py::isinstance<py::list>(h) && !py::isinstance<py::tuple>(h))
      throw py::value_error(std::string(what) + ": expected an array, got " + py::repr(py::type::handle_of(h)).cast<std::string>());
  }
  py::module_ np = py::module_::import("numpy");
  py::array a = np.attr("asarray")(h);
  if (a.ndim() == 1 && a.shape(0) == 0) a = np.attr("zeros")(py::make_tuple(0, columns), py::dtype::of<T>());  // [] : no rows
  const char kind = a.dtype().kind();
  const bool integral = std::is_integral_v<T>;
  if (integral ? !(kind == 'i' || kind == 'u') : !(kind == 'f' || kind == 'i' || kind == 'u'))
    throw py::value_error(std::string(what) + ": expected " + (integral ? "integer" : "real") + " numbers, got dtype " +
                          py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 2 || (at_least ? a.shape(1) < columns : a.shape(1) != columns))
    throw py::value_error(std::string(what) + ": expected an (n, " + std::to_string(columns) + (at_least ? "+" : "") +
                          ") array, got shape " + py::str(py::tuple(a.attr("shape"))).cast<std::string>());
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

std::vector<Vec3> as_points(const char* what, py::handle h) {
  const auto a = as_matrix<double>(what, h, 3);
  const auto r = a.unchecked<2>();
  std::vector<Vec3> points(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) points[static_cast<std::size_t>(i)] = Vec3(r(i, 0), r(i, 1), r(i, 2));
  return points;
}

//! A read-only array viewing `data`, kept alive by `owner`.
template <class T>
py::array view(std::vector<py::ssize_t> shape, const T* data, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), {}, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

//! An array that owns `values` (moved, not copied).
template <class T>
py::array owning_array(std::vector<T> values, std::vector<py::ssize_t> shape) {
  auto* v = new std::vector<T>(std::move(values));
  py::capsule owner(v, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array(py::dtype::of<T>(), std::move(shape), {}, v->data(), owner);
}

// --- meshes

//! A checked mesh, read from a file or built from arrays.
struct Mesh {
  MeshPtr loaded;
  std::shared_ptr<const SurfaceMesh> surface() const { return {loaded, &loaded->build.mesh}; }
};

Mesh read_mesh_file(py::handle path_object, bool repair) {
  const std::string path = as_path("path", path_object);
  LoadOptions options;
  options.build.set_repair(repair);
  py::gil_scoped_release release;
  return {std::make_shared<const LoadedMesh>(load_mesh_or_throw(path, options))};
}

//! The mesh of arrays: vertices (n, 3) real, faces (m, k >= 3) integer (polygons are triangulated),
//! checked and repaired as a file's mesh is (its messages name "<arrays>").
Mesh mesh_from_arrays(py::handle vertices, py::handle faces, bool repair) {
  const auto v = as_matrix<double>("vertices", vertices, 3);
  const auto f = as_matrix<std::int64_t>("faces", faces, 3, true);
  PolygonSoup soup;
  soup.source = "<arrays>";
  soup.positions.resize(static_cast<std::size_t>(v.shape(0)));
  std::copy_n(v.data(), 3 * v.shape(0), soup.positions.empty() ? nullptr : soup.positions[0].data());
  const std::size_t k = static_cast<std::size_t>(f.shape(1));
  soup.face_indices.assign(f.data(), f.data() + f.size());
  soup.face_offsets.resize(static_cast<std::size_t>(f.shape(0)) + 1);
  for (std::size_t i = 0; i < soup.face_offsets.size(); ++i) soup.face_offsets[i] = i * k;
  soup.face_lines.assign(static_cast<std::size_t>(f.shape(0)), 0);
  py::gil_scoped_release release;
  auto loaded = std::make_shared<LoadedMesh>();
  loaded->source = soup.source;
  loaded->soup_vertices = soup.n_vertices();
  loaded->soup_faces = soup.n_faces();
  BuildOptions options;
  options.set_repair(repair);
  loaded->build = build_mesh_or_throw(std::move(soup), options);
  return {std::move(loaded)};
}

//! A Mesh, or vertices and faces arrays.
Mesh as_mesh(py::handle first, py::handle second, bool repair) {
  if (py::isinstance<Mesh>(first)) {
    if (!second.is_none()) throw py::value_error("faces: not wanted with a Mesh");
    return first.cast<Mesh>();
  }
  if (second.is_none()) throw py::value_error("expected a Mesh, or vertices and faces arrays");
  return mesh_from_arrays(first, second, repair);
}

nlohmann::json mesh_report(const LoadedMesh& m) {
  return {{"input", m.source},
          {"format", format_name(m.format)},
          {"input_vertices", m.soup_vertices},
          {"input_faces", m.soup_faces},
          {"vertices", m.build.mesh.n_vertices()},
          {"faces", m.build.mesh.n_faces()},
          {"problems", problems_json(m.build)}};
}

//! A mesh of its own for a layout's base when it is not `source`'s (the segmentation refined it).
MeshPtr mesh_of(const PatchLayout& layout, const MeshPtr& source) {
  if (&layout.base() == &source->build.mesh) return source;
  auto refined = std::make_shared<LoadedMesh>();
  refined->source = source->source + " (refined)";
  refined->build.mesh = layout.base();
  return refined;
}

// --- layouts

struct Layout {
  MeshPtr mesh;                               //!< owns the layout's base mesh
  std::shared_ptr<const PatchLayout> layout;  //!< on mesh->build.mesh
  SegmentationSettings segmentation;          //!< what add_corner / remove_corner segment the whole mesh with, when they do
};

EditScript as_edit_script(py::handle edits) {
  if (is_path(edits)) return read_edit_script(as_path("--edits", edits));
  if (py::isinstance<py::list>(edits) || py::isinstance<py::tuple>(edits)) {
    py::dict document;
    document["format"] = edit_script_format;
    document["edits"] = py::list(py::reinterpret_borrow<py::object>(edits));
    return parse_edit_script_text(json_text(document), "edits");
  }
  if (py::isinstance<py::dict>(edits)) return parse_edit_script_text(json_text(edits), "edits");
  bad_kind("--edits", "a path, a list of edits or an edit script document", edits);
}

Layout edit_layout(const Layout& self, py::handle edits) {
  const EditScript script = as_edit_script(edits);
  EditScriptOptions options;
  options.segment = self.segmentation.options();
  py::gil_scoped_release release;
  PatchLayout edited = *self.layout;
  apply_edit_script(edited, script, options);  // all or nothing; `edited` is a copy anyway
  MeshPtr mesh = mesh_of(edited, self.mesh);
  return {std::move(mesh), std::make_shared<const PatchLayout>(std::move(edited)), self.segmentation};
}

std::size_t count_patches(const PatchLayout& l, bool triangles) {
  std::size_t n = 0;
  for (const Patch& p : l.patches()) n += p.alive && p.is_triangle() == triangles;
  return n;
}

// --- settings from keywords: the command-line option's name with '_' for '-'

void set_segmentation(SegmentationSettings& s, const std::string& key, py::handle v) {
  const std::string option = "--" + [&] {
    std::string o = key;
    std::replace(o.begin(), o.end(), '_', '-');
    return o;
  }();
  if (key == "corners") {
    if (is_path(v)) {
      s.corners = as_path(option, v);
      s.corner_points.reset();
    } else {
      std::vector<CornerPoint> points;
      for (const Vec3& p : as_points("corners", v)) points.push_back({p, "corners[" + std::to_string(points.size()) + "]"});
      for (const CornerPoint& p : points)
        if (!p.position.allFinite()) throw InvalidInputError(p.where + ": the corner point " + point_text(p.position) + " is not finite");
      s.corner_points = std::move(points);
      s.corners.clear();
    }
  } else if (key == "corner_tolerance") s.corner_tolerance = as_double(option, v);
  else if (key == "seed") {
    const long long seed = as_integer(option, v);
    if (seed < 0) throw OptionError(option + " " + std::to_string(seed) + ": expected a number >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  } else if (key == "disk_test") s.disk_test = as_choice<DiskTest>(option, v, {{"exact", DiskTest::exact}, {"paper", DiskTest::paper}});
  else if (key == "max_refinements") s.max_refinements = as_int(option, v);
  else if (key == "no_smooth") s.no_smooth = as_bool(option, v);
  else if (key == "no_walk") s.no_walk = as_bool(option, v);
  else if (key == "patch_size") s.patch_size = as_double(option, v);
  else if (key == "min_patch_faces") s.min_patch_faces = as_double(option, v);
  else if (key == "working_edge") s.working_edge = as_double(option, v);
  else if (key == "crease_angle") s.crease_angle = as_double(option, v);
  else throw py::type_error("unexpected keyword argument '" + key + "'");
}

const char* const segmentation_keys[] = {"corners", "corner_tolerance", "seed", "disk_test", "max_refinements", "no_smooth",
                                         "no_walk", "patch_size", "min_patch_faces", "working_edge", "crease_angle"};

bool is_segmentation_key(const std::string& key) {
  return std::find(std::begin(segmentation_keys), std::end(segmentation_keys), key) != std::end(segmentation_keys);
}

//! The outputs' extensions and the unit, which the tool takes as bad input, are options here.
//! \throw OptionError with the library's message.
void check_export_settings(const std::vector<std::string>& outputs, const std::string& units) {
  try {
    for (const std::string& o : outputs) export_format(o);
    parse_length_unit(units);
  } catch (const InvalidInputError& e) {
    throw OptionError(e.what());
  }
}

//! The settings of `meshfit fit` from keywords; `layout`, `edits` and `repair` are the caller's.
FitSettings fit_settings(const py::kwargs& kwargs) {
  FitSettings s;
  for (const auto& [k, v] : kwargs) {
    const std::string key = k.cast<std::string>();
    std::string option = "--" + key;
    std::replace(option.begin(), option.end(), '_', '-');
    if (key == "layout" || key == "edits" || key == "repair" || key == "progress") continue;
    if (v.is_none()) continue;  // None: the default
    if (is_segmentation_key(key)) set_segmentation(s.segmentation, key, v);
    else if (key == "control_points") s.control_points = as_int(option, v);
    else if (key == "tolerance") s.tolerance = as_double(option, v);
    else if (key == "absolute") s.absolute = as_bool(option, v);
    else if (key == "refine") s.refinement = as_choice<Refinement>(option, v, {{"uniform", Refinement::uniform}, {"strips", Refinement::strips}});
    else if (key == "max_control_points") s.max_control_points = as_int(option, v);
    else if (key == "subdivide") s.subdivide = as_int(option, v);
    else if (key == "max_subdivisions") s.max_subdivisions = as_int(option, v);
    else if (key == "parametrization")
      s.parametrization = as_choice<Parametrization>(
          option, v, {{"coons", Parametrization::coons}, {"harmonic", Parametrization::harmonic}, {"auto", Parametrization::automatic}});
    else if (key == "smoothing") s.smoothing = as_double(option, v);
    else if (key == "fairness_rounds") s.fairness_rounds = as_int(option, v);
    else if (key == "corrections") s.corrections = as_int(option, v);
    else if (key == "min_improvement") s.min_improvement = as_double(option, v);
    else if (key == "relaxation") s.relaxation = as_double(option, v);
    else if (key == "continuity") s.continuity = as_choice<Continuity>(option, v, {{"g1", Continuity::g1}, {"c0", Continuity::c0}});
    else if (key == "g1_weight") s.g1_weight = as_double(option, v);
    else if (key == "degree") s.degree = as_int(option, v);
    else if (key == "threads") s.threads = as_int(option, v);
    else if (key == "output") {
      if (is_path(v)) s.outputs = {as_path(option, v)};
      else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v))
        for (py::handle o : v) s.outputs.push_back(as_path(option, o));
      else bad_kind(option, "a path or a list of paths", v);
    } else if (key == "deviation") s.deviation = as_path(option, v);
    else if (key == "deviation_scale") s.deviation_scale = as_double(option, v);
    else if (key == "units") s.units = as_str(option, v);
    else if (key == "product") s.product = as_str(option, v);
    else if (key == "obj_resolution") s.obj_resolution = as_int(option, v);
    else if (key == "report") s.report = as_path(option, v);
    else throw py::type_error("fit() got an unexpected keyword argument '" + key + "'");
  }
  check_fit_settings(s);
  check_export_settings(s.outputs, s.units);
  return s;
}

// --- networks

struct Network {
  MeshPtr mesh;
  std::shared_ptr<const FitJobResult> result;
  const PatchNetwork& network() const { return result->fit.fit.result.network; }
};

Network fit(py::handle first, py::handle second, const py::kwargs& kwargs) {
  const auto get = [&](const char* key) { return kwargs.contains(key) ? py::object(kwargs[key]) : py::object(py::none()); };
  FitSettings settings = fit_settings(kwargs);
  const bool repair = get("repair").is_none() ? false : as_bool("--repair", get("repair"));
  const py::object layout = get("layout"), edits = get("edits");
  if (!edits.is_none() && is_path(edits)) settings.edits = as_path("--edits", edits);
  if (!layout.is_none() && is_path(layout)) settings.layout = as_path("--layout", layout);
  if (!layout.is_none() && !is_path(layout) && !py::isinstance<Layout>(layout)) bad_kind("--layout", "a Layout or a path", layout);

  // 0. As the tool: the outputs, the unit and the script before the mesh.
  FitJob job = prepare_fit_job(settings);
  if (!edits.is_none() && !is_path(edits)) job.options.edits = as_edit_script(edits);
  // 1. The mesh: given, or the layout's own.
  Mesh mesh;
  if (first.is_none() && py::isinstance<Layout>(layout)) mesh = {layout.cast<const Layout&>().mesh};
  else mesh = as_mesh(first, second, repair);
  if (py::isinstance<Layout>(layout)) {
    // As a layout file is given to the tool: checked to be a layout of this mesh.
    const Layout& l = layout.cast<const Layout&>();
    py::gil_scoped_release release;
    job.options.layout = layout_from_json(layout_to_json(*l.layout), mesh.surface(), "layout");
  }
  // progress(stage, fraction): with 0 as each stage starts, then the fractions it reports; called
  // from this thread, with the GIL taken for the call. What it raises stops the fit.
  FitJobCallbacks callbacks;
  const py::object progress = get("progress");
  if (!progress.is_none()) {
    if (!PyCallable_Check(progress.ptr())) bad_kind("progress", "a function progress(stage, fraction)", progress);
    auto stage = std::make_shared<std::string>();
    callbacks.stage = [progress, stage](std::string_view name) {
      py::gil_scoped_acquire acquire;
      *stage = name;
      progress(*stage, 0.0);
    };
    callbacks.fraction = [progress, stage](double f) {
      py::gil_scoped_acquire acquire;
      progress(*stage, f);
    };
  }
  py::gil_scoped_release release;
  auto result = std::make_shared<const FitJobResult>(run_fit_job(std::move(job), mesh.loaded, settings, callbacks));
  return {mesh.loaded, std::move(result)};
}

void write_network(const Network& self, py::handle path_object, const std::optional<std::string>& units,
                   const std::optional<std::string>& product, const std::optional<int>& obj_resolution) {
  const std::string path = as_path("path", path_object);
  check_export_settings({path}, units.value_or("mm"));
  ExportOptions options = self.result->export_options;
  if (units) options.cad.units = parse_length_unit(*units);
  if (product) options.cad.product_name = *product;
  if (obj_resolution) {
    FitSettings check;
    check.obj_resolution = *obj_resolution;
    check_fit_settings(check);
    options.obj_resolution = *obj_resolution;
  }
  const LayoutFit& fit = self.result->fit.fit;
  py::gil_scoped_release release;
  export_network({path}, fit.result.network, fit.input.patch_sides, options);
}

py::array control_points(const Network& self) {
  const PatchNetwork& net = self.network();
  const std::size_t n_u = net.patches.empty() ? 0 : static_cast<std::size_t>(net.patches[0].n_u());
  const std::size_t n_v = net.patches.empty() ? 0 : static_cast<std::size_t>(net.patches[0].n_v());
  std::vector<double> all;
  all.reserve(net.patches.size() * n_u * n_v * 3);
  for (const BSplineSurface& s : net.patches) {
    if (static_cast<std::size_t>(s.n_u()) != n_u || static_cast<std::size_t>(s.n_v()) != n_v)
      throw InternalError("the patches have different control point counts");
    for (const Vec3& p : s.control_points()) all.insert(all.end(), p.data(), p.data() + 3);
  }
  py::array a = owning_array(std::move(all), {static_cast<py::ssize_t>(net.patches.size()), static_cast<py::ssize_t>(n_u),
                                              static_cast<py::ssize_t>(n_v), 3});
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::object evaluate(const Network& self, py::handle patch, py::handle u, py::handle v, bool normals) {
  const PatchNetwork& net = self.network();
  const long long p = as_integer("patch", patch);
  if (p < 0 || p >= static_cast<long long>(net.patches.size()))
    throw py::index_error("patch " + std::to_string(p) + ": out of range (the network has " + std::to_string(net.patches.size()) +
                          " patches)");
  py::module_ np = py::module_::import("numpy");
  const py::tuple uv = np.attr("broadcast_arrays")(np.attr("asarray")(u, "float64"), np.attr("asarray")(v, "float64"));
  const auto us = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(uv[0]);
  const auto vs = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(uv[1]);
  const std::size_t n = static_cast<std::size_t>(us.size());
  std::vector<py::ssize_t> shape(us.shape(), us.shape() + us.ndim());
  shape.push_back(3);
  std::vector<double> points(3 * n), normal(normals ? 3 * n : 0);
  {
    const double* pu = us.data();
    const double* pv = vs.data();
    const BSplineSurface& s = net.patches[static_cast<std::size_t>(p)];
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(pu[i]) || !std::isfinite(pv[i])) throw py::value_error("u, v: parameter " + std::to_string(i) + " is not finite");
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 x = s.evaluate(pu[i], pv[i]);
      std::copy_n(x.data(), 3, &points[3 * i]);
      if (normals) {
        const Vec3 m = s.normal(pu[i], pv[i]);
        std::copy_n(m.data(), 3, &normal[3 * i]);
      }
    }
  }
  py::array pts = owning_array(std::move(points), shape);
  if (!normals) return pts;
  return py::make_tuple(pts, owning_array(std::move(normal), shape));
}

}  // namespace

PYBIND11_MODULE(meshfit, m) {
  m.doc() =
      "meshfit: networks of B-spline patches fitted to triangle meshes (the library behind the `meshfit` tool).\n"
      "fit() takes every option of `meshfit fit` as a keyword (the option's name with '_' for '-').";

  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<InvalidInputError> input_error(m, "InputError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const OptionError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const Error& e) {
      // The tool's exit code 3 (bad input) is InputError; the rest (solver, internal) Error.
      PyErr_SetString(exit_code(e) == 3 ? input_error.ptr() : error.ptr(), e.what());
    }
  });

  py::class_<Mesh>(m, "Mesh", "A checked triangle mesh (problems and repairs in `report`).")
      .def(py::init([](py::handle vertices, py::handle faces, bool repair) { return mesh_from_arrays(vertices, faces, repair); }),
           py::arg("vertices"), py::arg("faces"), py::kw_only(), py::arg("repair") = false,
           "The mesh of an (n, 3) float array of positions and an (m, k >= 3) integer array of faces, checked (and\n"
           "repaired) as a mesh file is; InputError when it cannot be used.")
      .def_property_readonly(
          "vertices",
          [](py::object self) {
            const SurfaceMesh& s = self.cast<const Mesh&>().loaded->build.mesh;
            return view({static_cast<py::ssize_t>(s.n_vertices()), 3}, s.positions().empty() ? nullptr : s.positions()[0].data(), self);
          },
          "(n, 3) float64, a read-only view")
      .def_property_readonly(
          "faces",
          [](py::object self) {
            const SurfaceMesh& s = self.cast<const Mesh&>().loaded->build.mesh;
            return view({static_cast<py::ssize_t>(s.n_faces()), 3}, s.triangles().empty() ? nullptr : s.triangles()[0].data(), self);
          },
          "(m, 3) int32, a read-only view")
      .def_property_readonly("report", [](const Mesh& self) { return to_python(mesh_report(*self.loaded)); },
                             "the input, its sizes and the problems found (kind, action, count, first, message)")
      .def("__repr__", [](const Mesh& self) {
        return "<meshfit.Mesh " + self.loaded->source + ": " + std::to_string(self.loaded->build.mesh.n_vertices()) + " vertices, " +
               std::to_string(self.loaded->build.mesh.n_faces()) + " faces>";
      });

  m.def("read_mesh", &read_mesh_file, py::arg("path"), py::kw_only(), py::arg("repair") = false,
        "Reads a mesh file (.obj .off .ply .stl) or shape:NAME and checks it as `meshfit fit` does; repair=True splits\n"
        "non-manifold vertices (--repair). InputError when it cannot be used.");

  py::class_<Layout>(m, "Layout", "A patch layout (meshfit-layout/1) on its mesh.")
      .def_property_readonly("mesh", [](const Layout& self) { return Mesh{self.mesh}; },
                             "the mesh the layout belongs to (refined when the segmentation refined it)")
      .def_property_readonly("patches", [](const Layout& self) { return self.layout->n_alive_patches(); })
      .def_property_readonly("triangles", [](const Layout& self) { return count_patches(*self.layout, true); })
      .def_property_readonly("quads", [](const Layout& self) { return count_patches(*self.layout, false); })
      .def_property_readonly("curves", [](const Layout& self) { return self.layout->n_alive_curves(); })
      .def_property_readonly("corners", [](const Layout& self) { return self.layout->n_alive_corners(); })
      .def("to_json", [](const Layout& self) { return to_python(layout_to_json(*self.layout)); },
           "the layout document (meshfit-layout/1) as a dict")
      .def("save", [](const Layout& self, py::handle path) { save_layout(as_path("path", path), *self.layout); }, py::arg("path"),
           "writes the layout file (meshfit-layout/1), whole or not at all")
      .def("edit", &edit_layout, py::arg("edits"),
           "A new layout: the edits (a list of meshfit-edits/1 operations, a whole document, or a file) applied in order,\n"
           "all or nothing (InputError naming the edit that failed; this layout is unchanged).")
      .def("__repr__", [](const Layout& self) {
        return "<meshfit.Layout " + std::to_string(self.layout->n_alive_patches()) + " patches (" +
               std::to_string(count_patches(*self.layout, false)) + " quads), " + std::to_string(self.layout->n_alive_curves()) +
               " curves>";
      });

  m.def(
      "segment",
      [](py::handle first, py::handle second, const py::kwargs& kwargs) {
        SegmentationSettings s;
        bool repair = false, quads = false;
        py::handle edits = py::none();
        for (const auto& [k, v] : kwargs) {
          const std::string key = k.cast<std::string>();
          if (key == "repair") repair = as_bool("--repair", v);
          else if (key == "quads") quads = as_bool("--quads", v);
          else if (key == "edits") edits = v;
          else if (!v.is_none()) set_segmentation(s, key, v);
        }
        s.check();
        const SegmentLayoutOptions options = s.options();
        const std::optional<EditScript> script = edits.is_none() ? std::nullopt : std::optional<EditScript>(as_edit_script(edits));
        const Mesh mesh = as_mesh(first, second, repair);
        py::gil_scoped_release release;
        SegmentedLayout segmented = segment_layout(mesh.surface(), options);
        PatchLayout& layout = segmented.rough.layout;
        if (quads) quadrangulate(layout, s.quadrangulate_options());
        const CutLayout cut = layout.cut();
        std::string violations;
        for (const LayoutViolation& v : validate_layout(layout, &cut)) violations += "\n  " + v.message;
        if (!violations.empty()) throw InternalError("internal: the layout breaks its invariants:" + violations);
        if (script) {
          EditScriptOptions edit_options;
          edit_options.segment = options;
          edit_options.segment.progress = {};
          apply_edit_script(layout, *script, edit_options);
        }
        MeshPtr base = mesh_of(layout, mesh.loaded);
        return Layout{std::move(base), std::make_shared<const PatchLayout>(std::move(layout)), s};
      },
      py::arg("mesh"), py::arg("faces") = py::none(), py::pos_only(),
      "The automatic layout (paper 2.1-2.3) of a Mesh or of vertices and faces arrays, as `meshfit segment -o`:\n"
      "keywords are segment's options (corners= a path or an (k, 3) array, corner_tolerance, seed, disk_test,\n"
      "max_refinements, no_smooth, no_walk, patch_size, min_patch_faces, working_edge, crease_angle, quads, edits, repair).");

  m.def("load_layout", [](py::handle path, const Mesh& mesh) {
        const std::string p = as_path("path", path);
        py::gil_scoped_release release;
        return Layout{mesh.loaded, std::make_shared<const PatchLayout>(load_layout(p, mesh.surface())), SegmentationSettings{}};
      },
      py::arg("path"), py::arg("mesh"), "Reads a layout file (meshfit-layout/1) of `mesh`; InputError for another mesh.");

  py::class_<Network>(m, "Network", "A fitted network of B-spline patches on [0, 1]^2.")
      .def_property_readonly("report", [](const Network& self) { return to_python(self.result->report); },
                             "what `meshfit fit --report` writes, as a dict")
      .def_property_readonly("control_points", &control_points,
                             "(patches, n, n, 3) float64: patch p's control point (i, j), i along u (a read-only copy)")
      .def_property_readonly(
          "knots",
          [](py::object self) {
            const std::vector<double>& k = self.cast<const Network&>().network().patches.at(0).knots_u();
            return view({static_cast<py::ssize_t>(k.size())}, k.data(), self);
          },
          "the knot vector of every patch in u and v (clamped uniform), a read-only view")
      .def_property_readonly("degree", [](const Network& self) { return self.result->fit.fit.result.report.degree; })
      .def_property_readonly("patches", [](const Network& self) { return self.network().patches.size(); })
      .def_property_readonly("mesh", [](const Network& self) { return Mesh{self.mesh}; }, "the mesh that was fitted")
      .def_property_readonly(
          "vertex_distances",
          [](const Network& self) {
            std::vector<double> d = self.result->fit.fit.vertex_distances();
            const auto n = static_cast<py::ssize_t>(d.size());
            return owning_array(std::move(d), {n});
          },
          "per vertex of the mesh, its distance to the surfaces")
      .def("evaluate", &evaluate, py::arg("patch"), py::arg("u"), py::arg("v"), py::kw_only(), py::arg("normals") = false,
           "Points of patch `patch` at parameters u, v (arrays of one shape, or broadcastable; clamped to [0, 1]):\n"
           "an array of shape u.shape + (3,), with the unit normals as a second one when normals=True.")
      .def("write", &write_network, py::arg("path"), py::kw_only(), py::arg("units") = py::none(), py::arg("product") = py::none(),
           py::arg("obj_resolution") = py::none(),
           "Writes the network, the format from the extension (.step .stp .iges .igs .obj .json), whole or not at all;\n"
           "units, product and obj_resolution default to the fit's.")
      .def("__repr__", [](const Network& self) {
        const FitReport& r = self.result->fit.fit.result.report;
        return "<meshfit.Network " + std::to_string(self.network().patches.size()) + " patches, " + std::to_string(r.control_points) +
               "x" + std::to_string(r.control_points) + " control points, degree " + std::to_string(r.degree) + ">";
      });

  m.def("fit", &fit, py::arg("mesh") = py::none(), py::arg("faces") = py::none(), py::pos_only(),
        "Fits a network to a Mesh, to vertices and faces arrays, or to layout=Layout's own mesh: the job of `meshfit fit`.\n"
        "Every option of `meshfit fit` is a keyword, its name with '_' for '-': corners (a path or a (k, 3) array),\n"
        "corner_tolerance, seed, disk_test, max_refinements, no_smooth, no_walk, patch_size, min_patch_faces, working_edge,\n"
        "crease_angle, layout (a Layout or a path), edits (a list of operations, a document or a path), control_points,\n"
        "tolerance, absolute, refine, max_control_points, subdivide, max_subdivisions, parametrization, smoothing, fairness_rounds,\n"
        "corrections, min_improvement, relaxation, continuity, g1_weight, degree, threads, output (a path or a list), deviation, deviation_scale, units,\n"
        "product, obj_resolution, report (a path), repair; progress= a function progress(stage, fraction) called as\n"
        "the fit goes (0 as each stage starts). ValueError for a bad option, InputError for bad input.");
}
