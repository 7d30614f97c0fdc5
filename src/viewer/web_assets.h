#pragma once
//! \file
//! The files the viewer's page is made of: a fixed list of routes, each read from a fixed file
//! under the web folder when the server starts. Nothing is ever looked up by a path taken from a
//! request: a route is in the list or it is not served.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace meshfit::view {

struct WebAsset {
  std::string route;         //!< "/", "/main.js", "/vendor/three.module.js", ...
  std::string content_type;  //!< e.g. "text/javascript; charset=utf-8"
  std::string body;
};

class WebAssets {
 public:
  WebAssets() = default;
  explicit WebAssets(std::vector<WebAsset> assets) : assets_(std::move(assets)) {}

  //! Reads every file of the page from `web_dir` (web/ of the source tree, with the three.js
  //! module installed there by `npm ci`, or the installed copy: the same files at the same paths).
  //! \throw IoError naming the missing file and how to get it (scripts/setup runs npm ci).
  static WebAssets load(const std::filesystem::path& web_dir);

  //! The asset served at `route`, or null.
  const WebAsset* find(std::string_view route) const;
  const std::vector<WebAsset>& all() const { return assets_; }

 private:
  std::vector<WebAsset> assets_;
};

//! The web folder of the page, the first of these that holds its index.html:
//! - beside the running executable (/proc/self/exe) at the install layout's relative place,
//!   <prefix>/bin/../share/meshfit/web for an installed tool, so that a moved prefix still works;
//! - web/ of the source tree this binary was built from (a binary in the build tree).
//! \throw IoError naming both folders when neither holds the page.
std::filesystem::path default_web_dir();

}  // namespace meshfit::view
