#pragma once
//! \file
//! What `meshfit render` draws, computed in C++ so that the page that draws it is a fixed scene:
//! triangles with a colour (and optionally a normal) per corner, line segments, an optional colour
//! legend, and an orthographic camera fitted to the geometry for one of the standard views.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "meshfit/export/read_cad.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/layout/patch_layout.h"
#include "meshfit/mesh/surface_mesh.h"

namespace meshfit::cli {

enum class RenderView { iso, front, back, left, right, top, bottom };
enum class RenderColor { patches, deviation, normal };

//! A colour scale from `min` to `max`: `stops` evenly spaced colours (RGB in [0, 1]) from min to max.
struct RenderLegend {
  std::string title;
  double min = 0, max = 0;
  std::vector<std::array<double, 3>> stops;
  //! Some values exceed `max`; they are drawn in this colour (shown above the scale).
  std::optional<std::array<double, 3>> beyond;
};

struct RenderScene {
  //! Triangle soup: 9 values per triangle (three corners' x, y, z).
  std::vector<double> positions;
  //! Per corner x, y, z; empty: the page shades each triangle flat (its own face normal).
  std::vector<double> normals;
  //! Per corner r, g, b in [0, 1].
  std::vector<double> colors;
  //! Line segments: 6 values each (both ends), drawn in dark grey over the surface.
  std::vector<double> lines;
  std::optional<RenderLegend> legend;
};

//! An orthographic camera (three.js conventions: it looks from `position` at `target`, `up` up),
//! its frustum in view coordinates (left, right, bottom, top, near, far).
struct RenderCamera {
  std::array<double, 3> position{}, target{}, up{};
  double left = 0, right = 0, bottom = 0, top = 0, near = 0, far = 0;
};

//! Width of the legend strip on the right edge of the picture, in pixels, for a picture this wide.
int legend_width(int width);

//! The mesh, flat shaded: one colour (patches), or the face normal as colour (normal).
//! \throw InvalidInputError for RenderColor::deviation (it needs surfaces).
RenderScene mesh_scene(const SurfaceMesh& mesh, RenderColor color);

//! The layout's cut mesh with each face in its patch's colour (patch_color) and the curves drawn;
//! `normal` colours by face normal instead. \throw InvalidInputError for deviation; TopologyError
//! when the layout cannot be cut.
RenderScene layout_scene(const PatchLayout& layout, RenderColor color);

//! The network's surfaces, each evaluated on a grid (4 cells per knot span, at least 16 a side)
//! and smooth shaded with its own normals, so seams and kinks show; every patch's boundary drawn.
//! patches: patch_color per patch; normal: the normal as colour; deviation: the *mesh* coloured by
//! each vertex's distance to the nearest surface of the network (deviation_color: blue 0 .. red at
//! `deviation_scale`, magenta beyond; unset or 0: the largest distance), with the patch boundaries
//! drawn over it and a legend.
RenderScene network_scene(const PatchNetwork& network, const SurfaceMesh& mesh, RenderColor color, double deviation_scale = 0);

//! The faces of a CAD file as OpenCASCADE meshes them (tessellate_faces), smooth shaded with the
//! surfaces' own normals, every face's boundary drawn; patches: patch_color per face (the patch
//! order for a meshfit file); normal: the normal as colour. \throw InvalidInputError for deviation.
RenderScene cad_scene(const std::vector<FaceTessellation>& faces, RenderColor color);

//! The view's camera: the bounding rectangle of everything drawn, seen from the view's direction,
//! fills 90 % of the picture's free part (the picture less the legend strip when there is one) in
//! its tighter dimension, centred in it. Directions (three.js's y up): front looks along -z, back
//! +z, right -x, left +x, top -y, bottom +y, iso from (1, 1, 1).
RenderCamera fit_camera(const RenderScene& scene, RenderView view, int width, int height);

}  // namespace meshfit::cli
