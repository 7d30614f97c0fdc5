#include "meshfit/export/write_cad.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "export_check.h"
#include "meshfit/core/error.h"
#include "meshfit/export/build_brep.h"
#include "meshfit/export/read_cad.h"
#include "meshfit/mesh/topology.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::cube_network;
using test::fit_test_network;
using test::grid_network;
using test::TempDir;

TEST(WriteCad, closed_network_reads_back_as_one_solid) {
  const TempDir dir;
  const auto f = fit_test_network(cube_network(6, true, 2.0));
  test::check_cad_export(f.mesh, f.input, f.network, dir.path());
}

TEST(WriteCad, open_network_reads_back_with_its_boundary_loop) {
  const TempDir dir;
  const auto f = fit_test_network(grid_network(12, 8, 3, 2, [](double x, double y) { return 0.3 * x * y + 0.1 * y * y; }));
  test::check_cad_export(f.mesh, f.input, f.network, dir.path());
}

TEST(WriteCad, tube_reads_back_with_two_boundary_loops) {
  const TempDir dir;
  const auto f = fit_test_network(test::without_patches(cube_network(4, true), {4, 5}));
  ASSERT_EQ(boundary_loops(f.mesh).size(), 2u);
  test::check_cad_export(f.mesh, f.input, f.network, dir.path());
}

TEST(WriteCad, several_components_read_back_as_several_solids) {
  const TempDir dir;
  const auto f = fit_test_network(test::disjoint_union(cube_network(4, true), cube_network(4, true, 0.7), Vec3(0, 0, 2.5)));
  test::check_cad_export(f.mesh, f.input, f.network, dir.path());
}

TEST(WriteCad, closed_and_open_components_together) {
  const TempDir dir;
  const auto f = fit_test_network(test::disjoint_union(cube_network(4, true), grid_network(6, 6, 2, 2), Vec3(2, 0, 0)));
  test::check_cad_export(f.mesh, f.input, f.network, dir.path());
}

TEST(WriteCad, writers_print_nothing) {
  const TempDir dir;
  const auto f = fit_test_network(cube_network(3, true));
  const BrepShape shape = build_brep(f.network, f.input.patch_sides);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  write_step(dir / "a.step", shape);
  write_iges(dir / "a.iges", shape);
  (void)summarize_shape(read_cad(dir / "a.step"));
  (void)summarize_shape(read_cad(dir / "a.iges"));
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(WriteCad, step_header_names_meshfit_product_and_unit) {
  const TempDir dir;
  const auto f = fit_test_network(cube_network(3, true));
  const BrepShape shape = build_brep(f.network, f.input.patch_sides);
  write_step(dir / "part.step", shape, {.product_name = "bracket_7", .units = LengthUnit::mm});
  const std::string text = test::read_file(dir / "part.step");
  EXPECT_NE(text.find("AUTOMOTIVE_DESIGN"), std::string::npos) << "AP214 schema";
  EXPECT_NE(text.find("'" + std::string(generator_name()) + "'"), std::string::npos);
  EXPECT_NE(text.find("'bracket_7'"), std::string::npos);
  EXPECT_NE(text.find(".MILLI."), std::string::npos);
  const std::string iges_text = (write_iges(dir / "part.iges", shape, {.product_name = "bracket_7"}), test::read_file(dir / "part.iges"));
  EXPECT_NE(iges_text.find(generator_name()), std::string::npos);
  EXPECT_NE(iges_text.find("bracket_7"), std::string::npos);
}

TEST(WriteCad, units_are_declared_and_the_geometry_kept) {
  // Given a sphere of radius 2 written in metres and in inches
  const TempDir dir;
  const auto f = fit_test_network(cube_network(4, true, 2.0));
  const BrepShape shape = build_brep(f.network, f.input.patch_sides);
  const auto reference = distances_to_faces(shape, {Vec3(0, 0, 0)});
  for (const LengthUnit unit : {LengthUnit::m, LengthUnit::inch}) {
    write_step(dir / "m.step", shape, {.units = unit});
    write_iges(dir / "m.iges", shape, {.units = unit});
    // Then read in the same unit the surfaces are where they were
    for (const char* name : {"m.step", "m.iges"}) {
      const BrepShape back = read_cad(dir / name, unit);
      const auto d = distances_to_faces(back, {Vec3(0, 0, 0)});
      EXPECT_NEAR(d[0], reference[0], 1e-9) << name << " in " << length_unit_name(unit);
      // And read in millimetres they are scaled by the unit
      const auto mm = distances_to_faces(read_cad(dir / name), {Vec3(0, 0, 0)});
      EXPECT_NEAR(mm[0], reference[0] * (unit == LengthUnit::m ? 1000.0 : 25.4), 1e-6) << name;
    }
  }
  const std::string text = test::read_file(dir / "m.step");
  EXPECT_NE(text.find("INCH"), std::string::npos);
}

TEST(WriteCad, step_data_is_the_same_whatever_the_thread_count) {
  const TempDir dir;
  const auto f = fit_test_network(cube_network(5, true));
  write_step(dir / "a.step", build_brep(f.network, f.input.patch_sides));
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const auto g = fit_test_network(cube_network(5, true));
    write_step(dir / "b.step", build_brep(g.network, g.input.patch_sides));
  }
  // Only the header (file name, time stamp) may differ.
  auto data = [](const std::string& text) { return text.substr(text.find("DATA;")); };
  EXPECT_EQ(data(test::read_file(dir / "a.step")), data(test::read_file(dir / "b.step")));
}

TEST(WriteCad, length_units_parse_by_name) {
  EXPECT_EQ(parse_length_unit("mm"), LengthUnit::mm);
  EXPECT_EQ(parse_length_unit("in"), LengthUnit::inch);
  EXPECT_STREQ(length_unit_name(parse_length_unit("ft")), "ft");
  try {
    (void)parse_length_unit("furlong");
    ADD_FAILURE() << "no error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("furlong"), std::string::npos);
  }
}

TEST(WriteCad, unwritable_path_is_an_io_error_and_leaves_no_file) {
  const TempDir dir;
  const auto f = fit_test_network(cube_network(3, true));
  const BrepShape shape = build_brep(f.network, f.input.patch_sides);
  const auto missing = dir / "no" / "such" / "dir";
  for (const auto& name : {"a.step", "a.iges"}) {
    const auto path = missing / name;
    try {
      if (std::string(name) == "a.step") write_step(path, shape);
      else write_iges(path, shape);
      ADD_FAILURE() << "no error";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
  // A directory in the way of the final rename: the temporary file must be gone too.
  std::filesystem::create_directory(dir / "taken.step");
  std::filesystem::create_directory(dir / "taken.step" / "x");
  EXPECT_THROW(write_step(dir / "taken.step", shape), IoError);
  std::size_t n_entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++n_entries;
  EXPECT_EQ(n_entries, 1u) << "only the directory that was in the way";
}

TEST(ReadCad, refuses_unknown_extensions_and_missing_files) {
  const TempDir dir;
  EXPECT_THROW(read_cad(dir / "a.stl"), InvalidInputError);
  EXPECT_THROW(read_cad(dir / "missing.step"), IoError);
  test::write_file(dir / "junk.step", "not a step file\n");
  EXPECT_THROW(read_cad(dir / "junk.step"), IoError);
}

}  // namespace
}  // namespace meshfit
