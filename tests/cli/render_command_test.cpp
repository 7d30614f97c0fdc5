// `meshfit render`: the pictures of made-in-code shapes have the silhouettes their geometry
// projects to, the colour modes change the pixels, bad inputs exit 3 and write nothing. Needs
// Debian's chromium (scripts/setup installs it), as the browser test does.

#include <png.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace meshfit {
namespace {

namespace fs = std::filesystem;

struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first
  const std::uint8_t* at(int x, int y) const { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
  //! Drawn on: not the page's white background.
  bool drawn(int x, int y) const {
    const std::uint8_t* p = at(x, y);
    return p[0] != 255 || p[1] != 255 || p[2] != 255;
  }
};

Picture read_png(const fs::path& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ADD_FAILURE() << path << ": not a PNG: " << image.message;
    return {};
  }
  image.format = PNG_FORMAT_RGB;
  Picture p;
  p.width = static_cast<int>(image.width);
  p.height = static_cast<int>(image.height);
  p.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, p.rgb.data(), 0, nullptr)) {
    ADD_FAILURE() << path << ": cannot decode: " << image.message;
    return {};
  }
  return p;
}

//! The fraction of `expected`'s pixels (pixel centres inside it) on which the drawn mask
//! disagrees with it, over the pixels expected drawn.
double mismatch(const Picture& p, const std::function<bool(double, double)>& expected) {
  std::size_t wrong = 0, inside = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const bool in = expected(x + 0.5, y + 0.5);
      inside += in;
      wrong += in != p.drawn(x, y);
    }
  return inside ? static_cast<double>(wrong) / static_cast<double>(inside) : 1.0;
}

//! Pixels (all three channels) that differ between two pictures of the same size.
std::size_t differing_pixels(const Picture& a, const Picture& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < std::min(a.rgb.size(), b.rgb.size()); i += 3)
    n += a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2];
  return n;
}

class RenderCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    const auto r = test::run_cli({"fit", "shape:icosphere", "-q", "-o", (*dir_ / "sphere.json").string(), "-o", (*dir_ / "sphere.step").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static fs::path path(const std::string& name) { return *dir_ / name; }
  static fs::path network() { return path("sphere.json"); }

  //! Renders and decodes; `args` are after `render`, "-o OUT" is added.
  static Picture render(std::vector<std::string> args, const std::string& name) {
    const fs::path out = path(name);
    args.insert(args.begin(), "render");
    args.insert(args.end(), {"-o", out.string()});
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    if (r.exit_code != 0) return {};
    return read_png(out);
  }

  static std::unique_ptr<test::TempDir> dir_;
};
std::unique_ptr<test::TempDir> RenderCommand::dir_;

// The unit sphere's outline in any view is the disk of radius 1 around the centre, and the camera
// fits the bounding rectangle into 90 % of the picture's tighter side: a disk of radius 0.45 * 200
// pixels about the middle. Only the rim may disagree (antialiased pixels, the icosphere's facets
// inside the circle by at most 0.2 %): 2 pi r pixels of pi r^2 are 2.2 %, of which about half can
// be wrong; 0.6 % (mesh) and 1 % (network) were measured.
TEST_F(RenderCommand, sphere_mesh_silhouette_is_the_projected_disk) {
  for (const std::string view : {"front", "iso", "top"}) {
    const Picture p = render({"shape:icosphere", "--view", view, "--size", "200x200"}, "sphere-" + view + ".png");
    ASSERT_EQ(p.width, 200);
    ASSERT_EQ(p.height, 200);
    const double m = mismatch(p, [](double x, double y) { return std::hypot(x - 100, y - 100) <= 90; });
    EXPECT_LT(m, 0.02) << view;
  }
}

TEST_F(RenderCommand, fitted_network_of_the_sphere_has_the_disk_silhouette) {
  for (const std::string view : {"front", "iso"}) {
    const Picture p = render({"shape:icosphere", "--network", network().string(), "--view", view, "--size", "240x200"}, "network-" + view + ".png");
    ASSERT_EQ(p.width, 240);
    const double m = mismatch(p, [](double x, double y) { return std::hypot(x - 120, y - 100) <= 90; });
    EXPECT_LT(m, 0.02) << view;
  }
}

// The unit square seen from the front is a filled 180 x 180 square in the middle of 300 x 200:
// drawn everywhere inside (no holes, the mesh is shaded, never white), nothing outside.
TEST_F(RenderCommand, step_file_of_the_sphere_has_the_disk_silhouette_and_the_networks_pixels) {
  // The written STEP file, meshed by OpenCASCADE, outlines the same disk as the network it holds;
  // coloured by normals instead of faces, most of its pixels change.
  const Picture step = render({"shape:icosphere", "--step", path("sphere.step").string(), "--size", "200x200"}, "step.png");
  EXPECT_LT(mismatch(step, [](double x, double y) { return std::hypot(x - 100, y - 100) <= 90; }), 0.02);
  const Picture normals = render({"shape:icosphere", "--step", path("sphere.step").string(), "--color", "normal", "--size", "200x200"},
                                 "step-normal.png");
  std::size_t differ = 0;
  for (std::size_t i = 0; i + 2 < step.rgb.size() && i + 2 < normals.rgb.size(); i += 3)
    differ += step.rgb[i] != normals.rgb[i] || step.rgb[i + 1] != normals.rgb[i + 1] || step.rgb[i + 2] != normals.rgb[i + 2];
  EXPECT_GT(differ, step.rgb.size() / 3 / 4) << "the normal colouring changes the pixels";
}

TEST_F(RenderCommand, front_view_of_the_plane_is_a_filled_square) {
  const Picture p = render({"shape:plane", "--view", "front", "--size", "300x200"}, "plane.png");
  ASSERT_EQ(p.width, 300);
  const double m = mismatch(p, [](double x, double y) { return x >= 60 && x <= 240 && y >= 10 && y <= 190; });
  EXPECT_LT(m, 0.01);
  // Seen edge-on, the square is a line: almost nothing drawn.
  const Picture side = render({"shape:plane", "--view", "right", "--size", "300x200"}, "plane-side.png");
  std::size_t drawn = 0;
  for (int y = 0; y < side.height; ++y)
    for (int x = 0; x < side.width; ++x) drawn += side.drawn(x, y);
  EXPECT_LT(drawn, 300u * 200u / 20);
}

TEST_F(RenderCommand, colour_modes_change_the_pixels_but_not_the_outline) {
  const std::vector<std::string> base{"shape:icosphere", "--network", network().string(), "--size", "200x200"};
  auto with = [&](const std::string& color) {
    auto args = base;
    args.insert(args.end(), {"--color", color});
    return render(args, "color-" + color + ".png");
  };
  const Picture patches = with("patches"), normal = with("normal"), deviation = with("deviation");
  const Picture mesh = render({"shape:icosphere", "--size", "200x200"}, "color-mesh.png");
  ASSERT_EQ(patches.width, 200);
  const std::size_t sphere_pixels = 25000;  // about pi 90^2
  EXPECT_GT(differing_pixels(patches, normal), sphere_pixels / 2);
  EXPECT_GT(differing_pixels(patches, deviation), sphere_pixels / 2);
  EXPECT_GT(differing_pixels(normal, deviation), sphere_pixels / 2);
  EXPECT_GT(differing_pixels(patches, mesh), sphere_pixels / 2);
  // The same picture twice: the scene is deterministic.
  EXPECT_EQ(differing_pixels(patches, with("patches")), 0u);
}

// A network fitted to the mesh itself is close to it nearly everywhere, so its deviation colours
// sit at the blue end of the scale (red only at the largest distance), and the legend strip on
// the right shows the whole scale, red at its top (46 pixels down) and blue at its bottom (30 up).
TEST_F(RenderCommand, deviation_colours_are_mostly_the_low_end_and_have_a_legend) {
  const Picture p = render({"shape:icosphere", "--network", network().string(), "--color", "deviation", "--size", "400x300"}, "deviation.png");
  ASSERT_EQ(p.width, 400);
  std::size_t bluish = 0, reddish = 0;
  const int legend_left = 400 - std::max(80, 400 / 6);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < legend_left; ++x) {
      const std::uint8_t* c = p.at(x, y);
      if (!p.drawn(x, y)) continue;
      bluish += c[2] > c[0] + 40;
      reddish += c[0] > c[2] + 40;
    }
  EXPECT_GT(bluish, 10 * reddish) << bluish << " bluish, " << reddish << " reddish";
  bool red_top = false, blue_bottom = false;
  for (int x = legend_left; x < 400; ++x) {
    const std::uint8_t* top = p.at(x, 50);
    const std::uint8_t* bottom = p.at(x, 300 - 35);
    red_top |= top[0] > 200 && top[1] < 80 && top[2] < 80;
    blue_bottom |= bottom[2] > 200 && bottom[0] < 80 && bottom[1] < 80;
  }
  EXPECT_TRUE(red_top);
  EXPECT_TRUE(blue_bottom);
}

// A scale below most distances paints most of the sphere magenta (beyond the scale).
TEST_F(RenderCommand, deviation_scale_sets_the_red_end) {
  const Picture p = render({"shape:icosphere", "--network", network().string(), "--color", "deviation", "--deviation-scale", "1e-9",
                            "--view", "front", "--size", "300x200"},
                           "deviation-scale.png");
  ASSERT_EQ(p.width, 300);
  std::size_t magenta = 0, drawn = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < 300 - std::max(80, 300 / 6); ++x) {
      const std::uint8_t* c = p.at(x, y);
      drawn += p.drawn(x, y);
      magenta += c[0] > c[1] + 60 && c[2] > c[1] + 60;
    }
  EXPECT_GT(magenta, drawn / 2) << magenta << " magenta of " << drawn;
}

TEST_F(RenderCommand, layout_is_drawn_in_patch_colours) {
  const fs::path layout = path("sphere-layout.json");
  const auto r = test::run_cli({"segment", "shape:icosphere", "-o", layout.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Picture p = render({"shape:icosphere", "--layout", layout.string(), "--view", "front", "--size", "200x200"}, "layout.png");
  const Picture mesh = render({"shape:icosphere", "--view", "front", "--size", "200x200"}, "layout-mesh.png");
  ASSERT_EQ(p.width, 200);
  EXPECT_LT(mismatch(p, [](double x, double y) { return std::hypot(x - 100, y - 100) <= 90; }), 0.02);
  EXPECT_GT(differing_pixels(p, mesh), 12000u);
}

TEST_F(RenderCommand, bad_inputs_exit_3_and_write_no_file) {
  test::write_file(path("garbage.json"), "{\"format\": \"meshfit-network/1\", \"degree\": 3}");
  test::write_file(path("not-json.json"), "nope");
  const fs::path out = path("never.png");
  const std::vector<std::vector<std::string>> cases{
      {"render", path("missing.off").string(), "-o", out.string()},
      {"render", "shape:icosphere", "--network", path("garbage.json").string(), "-o", out.string()},
      {"render", "shape:icosphere", "--network", path("missing.json").string(), "-o", out.string()},
      {"render", "shape:icosphere", "--layout", path("not-json.json").string(), "-o", out.string()},
      {"render", "shape:icosphere", "-o", (path("no-such-folder") / "x.png").string()},
  };
  for (const auto& args : cases) {
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 3) << args[1] << " " << args[2] << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args[2];
  }
  EXPECT_FALSE(fs::exists(path("no-such-folder")));
  // Usage errors: exit 2, nothing written either.
  for (const auto& args : {std::vector<std::string>{"render", "shape:icosphere", "--color", "deviation", "-o", out.string()},
                                              {"render", "shape:icosphere", "--size", "big", "-o", out.string()},
                                              {"render", "shape:icosphere", "--view", "sideways", "-o", out.string()}}) {
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args[2] << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args[2];
  }
}

//! `meshfit render shape:icosphere -o OUT` with MESHFIT_CHROMIUM set to `browser`; checks that it
//! exits 1 and writes nothing.
test::CliResult render_failing_with_browser(const fs::path& browser, const fs::path& out) {
  EXPECT_EQ(setenv("MESHFIT_CHROMIUM", browser.c_str(), 1), 0);
  const auto r = test::run_cli({"render", "shape:icosphere", "-o", out.string()});
  unsetenv("MESHFIT_CHROMIUM");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
  return r;
}

// A missing browser is not bad input: exit 1, naming the package and scripts/setup.
TEST_F(RenderCommand, missing_chromium_exits_1_naming_the_package) {
  const auto r = render_failing_with_browser(path("no-chromium"), path("no-browser.png"));
  EXPECT_NE(r.err.find("chromium"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scripts/setup"), std::string::npos) << r.err;
}

// A browser that writes a screenshot without the page saying it drew the scene (no WebGL, a
// script error) is a failure, not a blank picture.
TEST_F(RenderCommand, a_page_that_did_not_draw_is_an_error) {
  const fs::path fake = path("fake-chromium");
  test::write_file(fake, "#!/bin/sh\nfor a in \"$@\"; do case \"$a\" in --screenshot=*) printf 'PNG' > \"${a#--screenshot=}\";; esac; done\n"
                         "echo 'no WebGL here' >&2\n");
  fs::permissions(fake, fs::perms::owner_all);
  const auto r = render_failing_with_browser(fake, path("blank.png"));
  EXPECT_NE(r.err.find("did not draw"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no WebGL here"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace meshfit
