// meshfit render INPUT [--layout L.json | --network N.json | --step S.step] -o OUT.png [--view V] [--color C] [--size WxH]
//
// The picture is drawn by Debian's chromium, headless, from a static page written into a private
// temporary folder: the scene's data inline (render_scene.h computes it), three.js beside it (the
// copy the editor's page uses), one frame rendered synchronously with software GL (SwiftShader),
// then the screenshot. No display and no network are involved.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <thread>

#include "cli_common.h"
#include "meshfit/core/atomic_file.h"
#include "meshfit/core/error.h"
#include "meshfit/export/network_json.h"
#include "meshfit/layout/layout_json.h"
#include "render_scene.h"
#include "viewer/base64.h"
#include "viewer/web_assets.h"

namespace meshfit::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  InputOptions input;
  std::string layout, network, step, output, size = "800x600";
  RenderView view = RenderView::iso;
  RenderColor color = RenderColor::patches;
  double deviation_scale = 0;
};

//! A folder of its own under the temporary directory, removed with everything in it.
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "meshfit-render-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw IoError("render: cannot create a temporary folder under " + fs::temp_directory_path().string());
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

//! MESHFIT_CHROMIUM when set, else the first of chromium / chromium-browser on PATH (Debian's
//! package installs /usr/bin/chromium); empty when there is none (or MESHFIT_CHROMIUM names no
//! executable).
fs::path find_chromium() {
  if (const char* env = std::getenv("MESHFIT_CHROMIUM"); env && *env) return access(env, X_OK) == 0 ? fs::path(env) : fs::path();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
      if (access(p.c_str(), X_OK) == 0) return p;
    }
  return {};
}

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

std::string array_json(const std::array<double, 3>& a) { return "[" + number(a[0]) + "," + number(a[1]) + "," + number(a[2]) + "]"; }

//! JSON string literal, safe inside a <script> element (no "</" sequence).
std::string script_string(const std::string& text) {
  std::string out = nlohmann::json(text).dump();
  std::string safe;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i] == '<') safe += "\\u003c";
    else safe += out[i];
  }
  return safe;
}

//! The page: a fixed three.js scene (white background, hemisphere light and a light from the
//! camera's upper left, one frame without animation) and the legend on a 2D canvas above it.
std::string page_html(const RenderScene& scene, const RenderCamera& cam, int width, int height) {
  std::ostringstream h;
  h << R"(<!doctype html>
<html><head><meta charset="utf-8"><style>html,body{margin:0;padding:0;background:#fff;overflow:hidden}canvas{position:absolute;left:0;top:0}</style></head>
<body><script type="module">
import * as THREE from './three.module.js';
)";
  h << "const W = " << width << ", H = " << height << ", LEGEND_W = " << legend_width(width) << ";\n";
  h << "const data = {positions: '" << view::base64_float32(scene.positions) << "', normals: '" << view::base64_float32(scene.normals)
    << "', colors: '" << view::base64_float32(scene.colors) << "', lines: '" << view::base64_float32(scene.lines) << "'};\n";
  h << "const cam = {position: " << array_json(cam.position) << ", target: " << array_json(cam.target) << ", up: " << array_json(cam.up)
    << ", frustum: [" << number(cam.left) << "," << number(cam.right) << "," << number(cam.top) << "," << number(cam.bottom) << ","
    << number(cam.near) << "," << number(cam.far) << "]};\n";
  if (scene.legend) {
    h << "const legend = {title: " << script_string(scene.legend->title) << ", min: " << number(scene.legend->min)
      << ", max: " << number(scene.legend->max) << ", stops: [";
    for (std::size_t k = 0; k < scene.legend->stops.size(); ++k) h << (k ? "," : "") << array_json(scene.legend->stops[k]);
    h << "], beyond: " << (scene.legend->beyond ? array_json(*scene.legend->beyond) : std::string("null")) << "};\n";
  } else {
    h << "const legend = null;\n";
  }
  h << R"(
function floats(b64) {
  const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  return new Float32Array(bytes.buffer);
}
try {
const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
renderer.setPixelRatio(1);
renderer.setSize(W, H);
renderer.setClearColor(0xffffff, 1);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const geometry = new THREE.BufferGeometry();
geometry.setAttribute('position', new THREE.BufferAttribute(floats(data.positions), 3));
geometry.setAttribute('color', new THREE.BufferAttribute(floats(data.colors), 3));
if (data.normals.length) geometry.setAttribute('normal', new THREE.BufferAttribute(floats(data.normals), 3));
else geometry.computeVertexNormals();
const material = new THREE.MeshStandardMaterial({vertexColors: true, roughness: 0.7, metalness: 0.0, side: THREE.DoubleSide,
                                                 polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1});
scene.add(new THREE.Mesh(geometry, material));
const lines = floats(data.lines);
if (lines.length) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(lines, 3));
  scene.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({color: 0x202020})));
}
const [l, r, t, b, near, far] = cam.frustum;
const camera = new THREE.OrthographicCamera(l, r, t, b, near, far);
camera.position.set(...cam.position);
camera.up.set(...cam.up);
camera.lookAt(new THREE.Vector3(...cam.target));
camera.updateProjectionMatrix();
scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 0.7));
const light = new THREE.DirectionalLight(0xffffff, 2.0);
light.position.set(-1, 1.2, 1.5);
light.target.position.set(0, 0, -1);  // the light's direction fixed to the camera, wherever the object is
camera.add(light);
camera.add(light.target);
scene.add(camera);
renderer.render(scene, camera);
if (legend) {
  const c = document.createElement('canvas');
  c.width = W; c.height = H;
  document.body.appendChild(c);
  const g = c.getContext('2d');
  const x0 = W - LEGEND_W + 6, top = 46, bottom = H - 30, bar = Math.max(10, Math.round(LEGEND_W / 5));
  const grad = g.createLinearGradient(0, bottom, 0, top);
  legend.stops.forEach((s, i) => grad.addColorStop(i / (legend.stops.length - 1),
    `rgb(${Math.round(255 * s[0])},${Math.round(255 * s[1])},${Math.round(255 * s[2])})`));
  g.fillStyle = grad;
  g.fillRect(x0, top, bar, bottom - top);
  g.strokeStyle = '#202020';
  g.strokeRect(x0 + 0.5, top + 0.5, bar - 1, bottom - top - 1);
  g.fillStyle = '#202020';
  g.font = '11px sans-serif';
  g.textBaseline = 'middle';
  for (let k = 0; k <= 4; ++k) {
    const y = bottom - (k / 4) * (bottom - top);
    const v = legend.min + (k / 4) * (legend.max - legend.min);
    const text = v === 0 ? '0' : Math.abs(v) < 0.01 || Math.abs(v) >= 1e4 ? v.toExponential(2) : v.toPrecision(3);
    g.fillText(text, x0 + bar + 4, y);
  }
  if (legend.beyond) {
    const s = legend.beyond;
    g.fillStyle = `rgb(${Math.round(255 * s[0])},${Math.round(255 * s[1])},${Math.round(255 * s[2])})`;
    g.fillRect(x0, top - 14, bar, 10);
    g.fillStyle = '#202020';
    g.fillText('more', x0 + bar + 4, top - 9);
  }
  g.textBaseline = 'top';
  g.textAlign = 'right';
  g.fillText(legend.title, W - 4, 8);
}
console.log('meshfit-render: drawn');
} catch (e) {
  console.log('meshfit-render: failed: ' + e);
}
</script></body></html>
)";
  return h.str();
}

//! Runs `argv` with stdout and stderr into `log`; kills it after `timeout`. Returns its exit status
//! (-1 when it was killed or did not exit normally).
int run_process(const std::vector<std::string>& argv, const fs::path& log, std::chrono::seconds timeout) {
  std::vector<char*> c_argv;
  for (const auto& a : argv) c_argv.push_back(const_cast<char*>(a.c_str()));
  c_argv.push_back(nullptr);
  // Everything the child does between fork and exec is async-signal-safe (this process may have
  // worker threads): the log is opened here.
  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (log_fd < 0) throw IoError("render: cannot create " + log.string());
  const pid_t pid = fork();
  if (pid < 0) {
    close(log_fd);
    throw InternalError("render: fork failed");
  }
  if (pid == 0) {
    dup2(log_fd, 1);
    dup2(log_fd, 2);
    setpgid(0, 0);  // chromium's helpers join its group, so that a timeout ends them all
    execv(c_argv[0], c_argv.data());
    _exit(127);
  }
  close(log_fd);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

//! The end of a text file, at most `max_chars` of it.
std::string tail(const fs::path& file, std::size_t max_chars) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.size() > max_chars ? "..." + text.substr(text.size() - max_chars) : text;
}

int run_render(const RenderArgs& args) {
  std::smatch m;
  const std::regex size_re("([0-9]{1,5})x([0-9]{1,5})");
  if (!std::regex_match(args.size, m, size_re)) {
    std::cerr << "meshfit render: --size must be WIDTHxHEIGHT (e.g. 800x600), not " << args.size << "\n";
    return 2;
  }
  const int width = std::stoi(m[1]), height = std::stoi(m[2]);
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    std::cerr << "meshfit render: --size must be between 16x16 and 8192x8192, not " << args.size << "\n";
    return 2;
  }
  if (args.color == RenderColor::deviation && args.network.empty()) {
    std::cerr << "meshfit render: --color deviation needs --network (the mesh is coloured by its distance to the surfaces)\n";
    return 2;
  }
  const fs::path chromium = find_chromium();
  if (chromium.empty()) {
    std::cerr << "meshfit: error: render needs chromium (Debian package `chromium`; scripts/setup installs it), "
                 "found neither on PATH nor in MESHFIT_CHROMIUM\n";
    return 1;
  }
  const fs::path three = view::default_web_dir() / "node_modules/three/build/three.module.js";
  if (!fs::exists(three)) throw IoError("render: three.js is missing at " + three.string() + ": run scripts/setup (it runs npm ci in web/)");

  const LoadedMesh loaded = load_mesh_or_throw(args.input.input, args.input.load_options());
  RenderScene scene;
  if (!args.step.empty()) {
    scene = cad_scene(tessellate_faces(read_cad(args.step)), args.color);
  } else if (!args.network.empty()) {
    const NetworkDocument doc = read_network_json(args.network);
    scene = network_scene(doc.network, loaded.build.mesh, args.color, args.deviation_scale);
  } else if (!args.layout.empty()) {
    const std::shared_ptr<const SurfaceMesh> mesh(std::shared_ptr<const SurfaceMesh>(), &loaded.build.mesh);
    scene = layout_scene(load_layout(args.layout, mesh), args.color);
  } else {
    scene = mesh_scene(loaded.build.mesh, args.color);
  }
  const RenderCamera camera = fit_camera(scene, args.view, width, height);

  TempFolder folder;
  fs::copy_file(three, folder.path() / "three.module.js");
  write_file_atomically(folder.path() / "index.html", page_html(scene, camera, width, height));
  const fs::path shot = folder.path() / "shot.png", log = folder.path() / "chromium.log";
  const std::vector<std::string> argv{chromium.string(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                                      "--disable-background-networking", "--disable-component-update", "--disable-sync",
                                      "--disable-extensions", "--hide-scrollbars", "--force-device-scale-factor=1",
                                      "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                                      "--enable-logging=stderr", "--v=0",  // the page's console, to see whether it drew
                                      "--allow-file-access-from-files",  // the page imports three.module.js beside it
                                      "--user-data-dir=" + (folder.path() / "profile").string(), "--virtual-time-budget=30000",
                                      "--window-size=" + std::to_string(width) + "," + std::to_string(height),
                                      "--screenshot=" + shot.string(), "file://" + (folder.path() / "index.html").string()};
  const int status = run_process(argv, log, std::chrono::seconds(300));
  std::error_code ec;
  if (status != 0 || !fs::exists(shot) || fs::file_size(shot, ec) == 0)
    throw InternalError("render: chromium (" + chromium.string() + ") did not write the picture (exit status " + std::to_string(status) +
                        "): " + tail(log, 2000));
  const std::string console = tail(log, std::string::npos);
  if (console.find("\"meshfit-render: drawn\"") == std::string::npos) {
    const std::size_t failed = console.find("meshfit-render: failed: ");
    throw InternalError("render: the page did not draw the scene in chromium" +
                        (failed != std::string::npos ? ": " + console.substr(failed, console.find('\n', failed) - failed) : ": " + tail(log, 2000)));
  }
  std::ifstream in(shot, std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_file_atomically(args.output, png);
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* app = parent.add_subcommand("render", "Write a PNG picture of a mesh, its patch layout or a fitted network (headless chromium)");
  args->input.add_to(*app);
  auto* layout = app->add_option("--layout", args->layout, "draw this layout of the mesh (meshfit-layout/1): patches coloured, curves drawn");
  app->add_option("--network", args->network,
                  "draw this fitted network (meshfit-network/1, from `meshfit fit -o N.json`): every patch smooth shaded, boundaries drawn")
      ->excludes(layout);
  app->add_option("--step", args->step,
                  "draw this CAD file (.step/.stp or .iges/.igs, e.g. from `meshfit fit -o F.step`) as OpenCASCADE meshes its faces:"
                  " smooth shaded with the surfaces' normals, a colour per face, face boundaries drawn")
      ->excludes(layout)
      ->excludes("--network");
  app->add_option("-o,--output", args->output, "the PNG to write (whole or not at all)")->required();
  const std::map<std::string, RenderView> views{{"iso", RenderView::iso},   {"front", RenderView::front}, {"back", RenderView::back},
                                                {"left", RenderView::left}, {"right", RenderView::right}, {"top", RenderView::top},
                                                {"bottom", RenderView::bottom}};
  app->add_option("--view", args->view, "direction (y up): front looks along -z, right along -x, top along -y, iso from (1, 1, 1)")
      ->transform(CLI::CheckedTransformer(views, CLI::ignore_case))
      ->option_text("iso|front|back|left|right|top|bottom (iso)");
  const std::map<std::string, RenderColor> colors{
      {"patches", RenderColor::patches}, {"deviation", RenderColor::deviation}, {"normal", RenderColor::normal}};
  app->add_option("--color", args->color,
                  "patches: a colour per patch (grey for a mesh alone); normal: the unit normal as colour; deviation (with --network):"
                   " the mesh coloured by its distance to the nearest surface, blue 0 to red the largest (or --deviation-scale), with a legend")
      ->transform(CLI::CheckedTransformer(colors, CLI::ignore_case))
      ->option_text("patches|deviation|normal (patches)");
  app->add_option("--deviation-scale", args->deviation_scale,
                  "with --color deviation: the distance shown red, larger ones magenta (default: the largest distance)")
      ->check(CLI::PositiveNumber);
  app->add_option("--size", args->size, "picture size in pixels, WIDTHxHEIGHT")->capture_default_str();
  return {app, [args] { return run_render(*args); }};
}

}  // namespace meshfit::cli
