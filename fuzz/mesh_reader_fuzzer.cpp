// One mesh reader on arbitrary bytes, then the mesh builder on what it read (as every command does):
// bad bytes must end in InvalidInputError / TopologyError, never a crash, a sanitizer report, an
// allocation the input cannot justify or another exception. The format is fixed at compile time
// (MESHFIT_FUZZ_FORMAT_<name>); the ASCII and binary harnesses of PLY and STL run the same reader
// but keep only inputs of their kind in their corpus.

#include <cstring>
#include <string>

#include "fuzz_support.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/read_mesh.h"

namespace {

using meshfit::MeshFormat;

#if defined(MESHFIT_FUZZ_FORMAT_obj)
constexpr MeshFormat format = MeshFormat::obj;
#elif defined(MESHFIT_FUZZ_FORMAT_off)
constexpr MeshFormat format = MeshFormat::off;
#elif defined(MESHFIT_FUZZ_FORMAT_ply_ascii) || defined(MESHFIT_FUZZ_FORMAT_ply_binary)
constexpr MeshFormat format = MeshFormat::ply_ascii;  // the PLY reader reads every PLY flavour
#elif defined(MESHFIT_FUZZ_FORMAT_stl_ascii) || defined(MESHFIT_FUZZ_FORMAT_stl_binary)
constexpr MeshFormat format = MeshFormat::stl_binary;  // the STL reader tells ASCII from binary itself
#else
#error "define MESHFIT_FUZZ_FORMAT_<format>"
#endif

void read_and_build(std::string_view bytes) {
  meshfit::fuzz::refuse_only_with_errors([&] {
    meshfit::PolygonSoup soup = meshfit::read_mesh_buffer(bytes, format, "fuzz");
    if (soup.face_offsets.size() != soup.n_faces() + 1 || soup.face_lines.size() != soup.n_faces() ||
        soup.face_offsets.back() != soup.face_indices.size())
      std::abort();  // the soup's invariant (polygon_soup.h)
    (void)meshfit::build_mesh(std::move(soup));
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = meshfit::fuzz::as_text(data, size);
#if defined(MESHFIT_FUZZ_FORMAT_ply_binary)
  if (bytes.find("format binary_") == std::string_view::npos) return -1;
#elif defined(MESHFIT_FUZZ_FORMAT_ply_ascii)
  if (bytes.find("format binary_") != std::string_view::npos) return -1;
#endif
#if defined(MESHFIT_FUZZ_FORMAT_stl_binary)
  // As given (mostly a size that disagrees with the header), and with the triangle count made to
  // agree with the size, so that the bytes are read as triangles.
  read_and_build(bytes);
  if (size >= 84) {
    std::string fixed(bytes.substr(0, 84 + (size - 84) / 50 * 50));
    const auto n = static_cast<std::uint32_t>((size - 84) / 50);
    for (int i = 0; i < 4; ++i) fixed[80 + i] = static_cast<char>((n >> (8 * i)) & 0xff);
    read_and_build(fixed);
  }
#else
  read_and_build(bytes);
#endif
  return 0;
}
