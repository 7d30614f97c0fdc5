// Reading a ~1M-triangle grid (708 x 708 cells, two triangles each) in every format.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>

#include "meshfit/mesh/read_mesh.h"
#include "meshfit/mesh/write_mesh.h"

namespace {
namespace fs = std::filesystem;

constexpr int grid_cells = 708;

meshfit::PolygonSoup grid(int n) {
  meshfit::PolygonSoup soup;
  soup.positions.reserve(static_cast<std::size_t>(n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = static_cast<double>(i) / n;
      const double y = static_cast<double>(j) / n;
      soup.positions.emplace_back(x, y, 0.1 * std::sin(6 * x) * std::cos(5 * y));
    }
  }
  auto id = [n](int i, int j) { return static_cast<std::int64_t>(j) * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::int64_t a[] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)};
      const std::int64_t b[] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      soup.add_face(a);
      soup.add_face(b);
    }
  }
  return soup;
}

// The grid written once per format into a folder removed at exit.
const fs::path& grid_file(const std::string& name, meshfit::MeshFormat format) {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("meshfit-bench-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("meshfit-bench-" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  static std::map<std::string, fs::path> files;
  auto [it, inserted] = files.try_emplace(name, dir / name);
  if (inserted) meshfit::write_mesh(it->second, grid(grid_cells), {.format = format});
  return it->second;
}

void read_grid(benchmark::State& state, const std::string& name, meshfit::MeshFormat format) {
  const fs::path& path = grid_file(name, format);
  std::size_t n_faces = 0;
  for (auto _ : state) {
    const meshfit::PolygonSoup soup = meshfit::read_mesh(path);
    n_faces = soup.n_faces();
    benchmark::DoNotOptimize(soup.positions.data());
  }
  state.counters["faces"] = static_cast<double>(n_faces);
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * fs::file_size(path)));
}

BENCHMARK_CAPTURE(read_grid, obj, "grid.obj", meshfit::MeshFormat::obj)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_grid, off, "grid.off", meshfit::MeshFormat::off)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_grid, ply_ascii, "grid_ascii.ply", meshfit::MeshFormat::ply_ascii)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_grid, ply_binary, "grid.ply", meshfit::MeshFormat::ply_binary_le)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_grid, stl_binary, "grid.stl", meshfit::MeshFormat::stl_binary)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_grid, stl_ascii, "grid_ascii.stl", meshfit::MeshFormat::stl_ascii)->Unit(benchmark::kMillisecond);

}  // namespace
