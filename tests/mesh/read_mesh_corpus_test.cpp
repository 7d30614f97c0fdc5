#include <filesystem>

#include "meshfit/core/error.h"
#include "meshfit/mesh/read_mesh.h"
#include "mesh_test_util.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

// Every face's indices point at a vertex of the file.
void expect_indices_in_range(const PolygonSoup& soup) {
  const auto n = static_cast<std::int64_t>(soup.n_vertices());
  std::size_t bad = 0;
  for (const std::int64_t i : soup.face_indices) bad += (i < 0 || i >= n) ? 1 : 0;
  EXPECT_EQ(bad, 0u) << soup.source;
}

TEST(ReadMeshCorpus, dev_set_reads_with_faces) {
  for (const std::string& name : test::dev_corpus()) {
    SCOPED_TRACE(name);
    const PolygonSoup soup = read_mesh(test::corpus_mesh(name));
    EXPECT_GT(soup.n_faces(), 0u);
    EXPECT_GT(soup.n_vertices(), 0u);
    EXPECT_EQ(soup.format, MeshFormat::off);
    expect_indices_in_range(soup);
  }
}

TEST(ReadMeshCorpus, every_corpus_file_reads) {
  // All corpus files, not only the dev set: they exercise odd headers (COFF, comments, counts on
  // the header line) and the PLY reader on files written by other tools.
  std::size_t n_read = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::corpus_dir())) {
    const auto ext = entry.path().extension();
    if (ext != ".off" && ext != ".ply") continue;
    SCOPED_TRACE(entry.path().filename().string());
    if (entry.path().filename() == "prim.off") {
      // Its header announces 7 faces but the file has 8: refused rather than dropping the last one.
      try {
        read_mesh(entry.path());
        ADD_FAILURE() << "prim.off has a face past its header's count and must be refused";
      } catch (const InvalidInputError& e) {
        EXPECT_NE(std::string(e.what()).find("header"), std::string::npos) << e.what();
      }
      continue;
    }
    const PolygonSoup soup = read_mesh(entry.path());
    EXPECT_GT(soup.n_vertices(), 0u);
    expect_indices_in_range(soup);
    ++n_read;
  }
  EXPECT_GT(n_read, 0u) << "no corpus files in " << test::corpus_dir();
}

TEST(ReadMeshCorpus, ply_files_match_their_headers) {
  // colored_tetra.ply has colours, normals, an int label and an extra edge element.
  const PolygonSoup tetra = read_mesh(test::corpus_mesh("colored_tetra.ply"));
  EXPECT_EQ(tetra.format, MeshFormat::ply_ascii);
  ASSERT_EQ(tetra.n_vertices(), 4u);
  ASSERT_EQ(tetra.n_faces(), 4u);
  EXPECT_EQ(tetra.positions[3], Vec3(1, 0, 0));
  for (std::size_t f = 0; f < tetra.n_faces(); ++f) EXPECT_EQ(tetra.face(f).size(), 3u);
  // sphere.ply and sphere.off are the same mesh written by CGAL (each face may start at
  // another corner).
  const PolygonSoup ply = read_mesh(test::corpus_mesh("sphere.ply"));
  const PolygonSoup off = read_mesh(test::corpus_mesh("sphere.off"));
  ASSERT_EQ(ply.n_faces(), off.n_faces());
  ASSERT_EQ(ply.n_vertices(), off.n_vertices());
  for (std::size_t f = 0; f < ply.n_faces(); ++f) {
    std::vector<std::int64_t> a(ply.face(f).begin(), ply.face(f).end());
    const std::vector<std::int64_t> b(off.face(f).begin(), off.face(f).end());
    ASSERT_EQ(a.size(), b.size());
    std::ranges::rotate(a, std::ranges::find(a, b.front()));
    EXPECT_EQ(a, b) << "face " << f;
  }
  for (std::size_t v = 0; v < ply.n_vertices(); ++v) {
    EXPECT_LT((ply.positions[v] - off.positions[v]).norm(), 1e-4) << "vertex " << v;
  }
}

}  // namespace
}  // namespace meshfit
