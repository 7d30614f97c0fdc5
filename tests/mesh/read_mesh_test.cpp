#include "meshfit/mesh/read_mesh.h"

#include <atomic>
#include <filesystem>
#include <random>
#include <thread>
#include <grp.h>
#include <sys/wait.h>
#include <unistd.h>

#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/write_mesh.h"

#include "mesh_test_util.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::expect_error;

TEST(ReadMesh, missing_file_is_io_error) {
  test::TempDir dir;
  const auto path = dir / "nothing.off";
  expect_error<IoError>([&] { read_mesh(path); }, {path.string(), "no such file"});
}

TEST(ReadMesh, directory_is_io_error) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "mesh.obj");
  expect_error<IoError>([&] { read_mesh(dir / "mesh.obj"); }, {(dir / "mesh.obj").string(), "is a directory"});
}

TEST(ReadMesh, device_is_io_error) {
  expect_error<IoError>([] { read_mesh("/dev/zero", {.format = MeshFormat::off}); }, {"/dev/zero", "not a regular file"});
}

TEST(ReadMesh, unreadable_file_is_io_error) {
  // Given a file nobody may read,
  test::TempDir dir;
  test::write_file(dir / "a.off", "OFF\n0 0 0\n");
  std::filesystem::permissions(dir / "a.off", std::filesystem::perms::none);
  if (::geteuid() != 0) {
    expect_error<IoError>([&] { read_mesh(dir / "a.off"); }, {(dir / "a.off").string(), "cannot open"});
    return;
  }
  // root may read it anyway, so as root the read runs in a child process that has become the
  // unprivileged user nobody (65534). The child reads from inside the folder, so the folder's
  // ancestors need not be traversable by nobody; its exit status says what happened.
  std::filesystem::permissions(dir.path(), std::filesystem::perms::group_exec | std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
  const ::pid_t child = ::fork();
  ASSERT_GE(child, 0) << "fork failed";
  if (child == 0) {
    if (::chdir(dir.path().c_str()) != 0 || ::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(10);
    int code = 11;
    try {
      read_mesh("a.off");
    } catch (const IoError& e) {
      const std::string what = e.what();
      code = what.find("a.off") != std::string::npos && what.find("cannot open") != std::string::npos ? 0 : 12;
    } catch (...) {
      code = 13;
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  // Then the reader refused it with an IoError naming the file.
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10: could not become nobody, 11: the read succeeded, 12: an IoError without the file's "
                                       "name or \"cannot open\", 13: another error";
}

// The reader reads files (it does not map them), so a file another process truncates while it is
// being read gives a soup of what was there or InvalidInputError, never SIGBUS.
TEST(ReadMesh, a_file_truncated_while_it_is_read_is_refused_or_read) {
  test::TempDir dir;
  const auto path = dir / "grid.off";
  write_mesh(path, shapes::plane_grid(300, 300));
  const std::string full = test::read_file(path);
  std::atomic<bool> done{false};
  std::thread shrinker([&] {
    while (!done) {
      for (const std::size_t size : {full.size() / 2, std::size_t{0}, full.size()}) {
        if (::truncate(path.c_str(), static_cast<off_t>(size)) != 0) return;
        if (size == full.size()) test::write_file(path, full);
      }
    }
  });
  int read = 0, refused = 0;
  for (int i = 0; i < 40; ++i) {
    try {
      (void)read_mesh(path);
      ++read;
    } catch (const InvalidInputError&) {
      ++refused;
    }
  }
  done = true;
  shrinker.join();
  EXPECT_EQ(read + refused, 40);
}

TEST(ReadMesh, empty_file_is_invalid_input) {
  test::TempDir dir;
  for (const char* name : {"e.off", "e.obj", "e.ply", "e.stl", "e.bin"}) {
    test::write_file(dir / name, "");
    expect_error<InvalidInputError>([&] { read_mesh(dir / name); }, {(dir / name).string(), "file is empty"});
  }
}

TEST(ReadMesh, unknown_format_is_named) {
  test::TempDir dir;
  test::write_file(dir / "mesh.xyz", "hello world\n1 2 3\n");
  expect_error<InvalidInputError>([&] { read_mesh(dir / "mesh.xyz"); },
                                  {(dir / "mesh.xyz").string(), "unknown mesh format", ".obj, .off, .ply or .stl"});
}

TEST(ReadMesh, garbage_bytes_are_refused_in_every_format) {
  // Given bytes that are no mesh at all, under each extension.
  test::TempDir dir;
  std::string garbage;
  for (int i = 0; i < 300; ++i) garbage.push_back(static_cast<char>((i * 73 + 11) % 256));
  for (const char* name : {"g.off", "g.ply", "g.stl", "g.obj", "g.dat"}) {
    test::write_file(dir / name, garbage);
    // Then reading fails with bad input naming the file (never a crash or a silent empty soup).
    expect_error<InvalidInputError>([&] { read_mesh(dir / name); }, {(dir / name).string()});
  }
}

TEST(ReadMesh, extension_is_case_insensitive) {
  test::TempDir dir;
  test::write_file(dir / "tri.OFF", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const PolygonSoup soup = read_mesh(dir / "tri.OFF");
  EXPECT_EQ(soup.format, MeshFormat::off);
  EXPECT_EQ(soup.source, (dir / "tri.OFF").string());
  EXPECT_EQ(soup.n_faces(), 1u);
  EXPECT_EQ(format_from_extension("a.Ply"), MeshFormat::ply_ascii);
  EXPECT_EQ(format_from_extension("a.STL"), MeshFormat::stl_binary);
  EXPECT_EQ(format_from_extension("a.ObJ"), MeshFormat::obj);
  EXPECT_FALSE(format_from_extension("a.txt").has_value());
}

TEST(ReadMesh, format_is_sniffed_without_a_known_extension) {
  test::TempDir dir;
  test::write_file(dir / "a.mesh", "# comment\nOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  test::write_file(dir / "b.mesh", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  test::write_file(dir / "c.mesh", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                   "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n");
  test::write_file(dir / "d.mesh", "# obj\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::pair<const char*, MeshFormat> cases[] = {
      {"a.mesh", MeshFormat::off}, {"b.mesh", MeshFormat::ply_ascii}, {"c.mesh", MeshFormat::stl_ascii}, {"d.mesh", MeshFormat::obj}};
  for (const auto& [name, format] : cases) {
    const PolygonSoup soup = read_mesh(dir / name);
    EXPECT_EQ(soup.format, format) << name;
    EXPECT_EQ(soup.n_faces(), 1u) << name;
    EXPECT_EQ(soup.n_vertices(), 3u) << name;
  }
}

TEST(ReadMesh, utf8_byte_order_mark_is_skipped_in_text_formats) {
  const PolygonSoup off = read_mesh_buffer("\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::off, "bom");
  EXPECT_EQ(off.n_faces(), 1u);
  const PolygonSoup obj = read_mesh_buffer("\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::obj, "bom");
  EXPECT_EQ(obj.n_faces(), 1u);
  EXPECT_EQ(obj.face_lines[0], 4u);
}

TEST(ReadMesh, explicit_format_overrides_the_extension) {
  test::TempDir dir;
  test::write_file(dir / "tri.txt", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const PolygonSoup soup = read_mesh(dir / "tri.txt", {.format = MeshFormat::obj});
  EXPECT_EQ(soup.format, MeshFormat::obj);
  EXPECT_EQ(soup.n_faces(), 1u);
}

TEST(ReadMesh, buffer_reader_names_the_source) {
  expect_error<InvalidInputError>([] { read_mesh_buffer("OFF\n1 1 0\n0 0 x\n", MeshFormat::off, "memory:test"); },
                                  {"memory:test:3:", "not a number", "'x'"});
  expect_error<InvalidInputError>([] { read_mesh_buffer("", MeshFormat::generated, "memory:test"); }, {"memory:test"});
}

TEST(ReadMesh, mutated_files_give_a_valid_soup_or_invalid_input) {
  // Given valid files of every format, damaged at random (bytes changed, cut, repeated).
  test::TempDir dir;
  const PolygonSoup soup = test::small_soup();
  std::mt19937 random(12345);
  for (const auto& [name, format] : test::every_mesh_format()) {
    write_mesh(dir / name, soup, {.format = format});
    const std::string original = test::read_file(dir / name);
    for (int trial = 0; trial < 400; ++trial) {
      const std::string data = test::damaged(original, random, 4);
      // When read, then the result is a soup that keeps its invariants, or InvalidInputError.
      try {
        const PolygonSoup back = read_mesh_buffer(data, format, name);
        ASSERT_EQ(back.face_offsets.size(), back.n_faces() + 1);
        ASSERT_EQ(back.face_offsets.front(), 0u);
        ASSERT_EQ(back.face_offsets.back(), back.face_indices.size());
        ASSERT_EQ(back.face_lines.size(), back.n_faces());
        for (std::size_t f = 0; f < back.n_faces(); ++f) ASSERT_GE(back.face(f).size(), 3u);
      } catch (const InvalidInputError& e) {
        EXPECT_TRUE(std::string(e.what()).starts_with(name)) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace meshfit
