#pragma once
//! \file
//! Meshes made in code, with known topology, for tests, benchmarks and demos.
//! Each returns a soup (format `generated`, source "shape:NAME"); `build_mesh` turns it into a mesh.

#include <functional>
#include <string>
#include <vector>

#include "meshfit/mesh/polygon_soup.h"

namespace meshfit::shapes {

//! Unit square [0,1]^2 at z = 0, nx by ny cells, two triangles each. Disk: χ = 1, one boundary loop.
PolygonSoup plane_grid(int nx, int ny);
//! The grid with z = height(x, y). Disk.
PolygonSoup height_field(int nx, int ny, const std::function<double(double, double)>& height);
//! Unit sphere: icosahedron subdivided `level` times (20·4^level faces). Genus 0, closed.
PolygonSoup icosphere(int level);
//! The icosphere with holes: the faces around a set of vertices at least `spacing` (>= 3) edges
//! apart removed, each leaving a hole of 5 or 6 edges; the vertices are picked greedily in an order
//! shuffled by `seed`. Genus 0, as many boundary loops as holes, the holes closer together than
//! typical tiles when `spacing` is small.
PolygonSoup perforated_sphere(int level, int spacing, std::uint64_t seed);
//! Cylinder of radius 1 and height `height` open at both ends. χ = 0, two boundary loops.
PolygonSoup open_cylinder(int n_around, int n_along, double height = 2.0);
//! Torus with radii R > r. Genus 1, closed.
PolygonSoup torus(int n_major, int n_minor, double major_radius = 1.0, double minor_radius = 0.35);
//! Closed surface of genus `genus` >= 0: a thick plate with `genus` square holes,
//! `resolution` cells per unit length. Genus 2 gives the classic double torus topology.
PolygonSoup holed_plate(int genus, int resolution);
//! The soups side by side as separate components (positions offset along x so they do not touch).
PolygonSoup disjoint_union(const std::vector<PolygonSoup>& parts);

//! Names accepted by `by_name` ("torus", "icosphere", ...), with a one-line description each.
std::vector<std::pair<std::string, std::string>> catalogue();
//! A shape by name with sensible sizes, for `shape:NAME` inputs of the command-line tool.
//! \throw InvalidInputError for an unknown name (the message lists the known ones).
PolygonSoup by_name(const std::string& name);

}  // namespace meshfit::shapes
