#include "viewer/web_assets.h"

#include <fstream>
#include <sstream>

#include "meshfit/core/error.h"

namespace meshfit::view {
namespace {

struct AssetFile {
  const char* route;
  const char* file;  // relative to the web folder
  const char* content_type;
};

constexpr const char* html = "text/html; charset=utf-8";
// Not text/javascript: cpp-httplib compresses text/* bodies on the fly when the browser accepts
// brotli, at brotli's slowest quality (seconds for three.js on every load); this JavaScript MIME
// type (HTML's list) it sends as is.
constexpr const char* javascript = "application/javascript; charset=utf-8";
constexpr const char* css = "text/css; charset=utf-8";

// The whole page. three.js comes from npm (web/package.json, locked by web/package-lock.json).
// cmake/package.cmake installs these files at the same paths under share/meshfit/web.
constexpr AssetFile asset_files[] = {
    {"/", "index.html", html},
    {"/style.css", "src/style.css", css},
    {"/main.js", "src/main.js", javascript},
    {"/api.js", "src/api.js", javascript},
    {"/scene.js", "src/scene.js", javascript},
    {"/tools.js", "src/tools.js", javascript},
    {"/panel.js", "src/panel.js", javascript},
    {"/lines.js", "src/lines.js", javascript},
    {"/materials.js", "src/materials.js", javascript},
    {"/vendor/three.module.js", "node_modules/three/build/three.module.js", javascript},
    {"/vendor/OrbitControls.js", "node_modules/three/examples/jsm/controls/OrbitControls.js", javascript},
};
// The file whose presence says that a folder holds the page (default_web_dir).
static_assert(std::string_view(asset_files[0].route) == "/");
constexpr const char* index_file = asset_files[0].file;

}  // namespace

WebAssets WebAssets::load(const std::filesystem::path& web_dir) {
  std::vector<WebAsset> assets;
  for (const AssetFile& a : asset_files) {
    const std::filesystem::path path = web_dir / a.file;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      const bool from_npm = std::string_view(a.file).starts_with("node_modules/");
      throw IoError("viewer page file " + path.string() + " cannot be read" +
                    (from_npm ? " (the npm packages of the page are missing: run scripts/setup, which runs `npm ci` in " +
                                    web_dir.string() + ")"
                              : ""));
    }
    std::ostringstream s;
    s << in.rdbuf();
    assets.push_back({a.route, a.content_type, s.str()});
  }
  return WebAssets(std::move(assets));
}

const WebAsset* WebAssets::find(std::string_view route) const {
  for (const WebAsset& a : assets_)
    if (a.route == route) return &a;
  return nullptr;
}

std::filesystem::path default_web_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  const fs::path installed = ec ? fs::path() : (exe.parent_path() / MESHFIT_WEB_FROM_BIN).lexically_normal();
  const fs::path source_tree = MESHFIT_WEB_DIR;
  for (const fs::path& dir : {installed, source_tree})
    if (!dir.empty() && fs::is_regular_file(dir / index_file, ec)) return dir;
  const std::string beside_tool = installed.empty() ? std::string("the install folder beside the tool (/proc/self/exe cannot be read)")
                                                    : installed.string() + " (beside the installed tool)";
  throw IoError("the viewer's page (" + std::string(index_file) + ") is in neither " + beside_tool + " nor " +
                source_tree.string() + " (the source tree the tool was built from): install meshfit again, or run the build tree's tool");
}

}  // namespace meshfit::view
