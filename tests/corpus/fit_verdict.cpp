#include "fit_verdict.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "meshfit/mesh/load_mesh.h"
#include "support/cad_checker.h"
#include "support/fit_check.h"
#include "support/test_support.h"

namespace meshfit::test {

namespace {

std::string last_line(const std::string& text) {
  std::string s = text;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  const auto at = s.rfind('\n');
  return at == std::string::npos ? s : s.substr(at + 1);
}

}  // namespace

FitVerdict fit_verdict(const std::filesystem::path& mesh_file, const std::filesystem::path& work, const std::vector<std::string>& extra) {
  FitVerdict v;
  const auto step = work / "out.step", report = work / "report.json";
  std::vector<std::string> args = {"fit", mesh_file.string(), "-o", step.string(), "--report", report.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = run_cli(args);
  v.exit_code = r.exit_code;
  if (r.exit_code != 0) {
    v.failure = "exit " + std::to_string(r.exit_code) + ": " + last_line(r.err);
    v.summary = r.err;
    return v;
  }
  const auto j = nlohmann::json::parse(read_file(report));
  // The mesh as the fit saw it: the same repairs.
  LoadOptions load;
  for (const auto& a : extra)
    if (a == "--repair") load.build.set_repair(true);
  const CheckMesh mesh = check_mesh(load_mesh_or_throw(mesh_file.string(), load).build.mesh);
  v.mesh_faces = mesh.triangles.size();
  const CadCheck c = check_cad_file(step, mesh);
  const MeshTopology topo = mesh_topology(mesh);
  v.deviation = c.mesh_to_surface_max;
  const double limit = v.mesh_faces >= 10000 ? 5e-3 : 1e-2;
  std::vector<std::string> failed;
  if (!c.read) failed.push_back("checker: the STEP file does not read back");
  if (c.read && !c.valid) failed.push_back("checker: BRepCheck finds the shape invalid");
  if (c.read && c.solids != topo.closed_components)
    failed.push_back("checker: " + std::to_string(c.solids) + " solids for " + std::to_string(topo.closed_components) + " closed components");
  if (c.read && (c.free_edges == 0) != !topo.has_boundary)
    failed.push_back("checker: " + std::to_string(c.free_edges) + " free edges " + (topo.has_boundary ? "on a mesh with a boundary" : "on a closed mesh"));
  if (c.read && c.mesh_to_surface_max > limit) {
    std::ostringstream s;
    s << "checker: deviation above the limit (" << c.mesh_to_surface_max * 100 << " % of the diagonal, limit " << limit * 100 << " %)";
    failed.push_back(s.str());
  }
  for (const auto& f : failed) v.failure += (v.failure.empty() ? "" : "; ") + f;
  std::ostringstream s;
  s << "patches " << j["patches"] << ", segmentation fallbacks " << j["segmentation_fallbacks"].size() << ", mesh faces " << v.mesh_faces
    << ", closed components " << topo.closed_components << "/" << topo.components << "; " << c.summary();
  v.summary = s.str();
  return v;
}

namespace {
constexpr std::string_view repair_prefix = "with --repair: ";
}

std::string Classification::key() const {
  const std::string r = with_repair() ? reason.substr(repair_prefix.size()) : reason;
  const auto at = r.find(" -- ");
  return at == std::string::npos ? r : r.substr(0, at);
}

bool Classification::with_repair() const { return status != "refused" && reason.starts_with(repair_prefix); }

std::vector<Classification> read_classification(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) ADD_FAILURE() << "cannot read " << path;
  std::vector<Classification> out;
  std::string line;
  for (std::size_t n = 1; std::getline(f, line); ++n) {
    if (line.empty() || line.starts_with("#")) continue;
    const auto a = line.find('\t'), b = a == std::string::npos ? a : line.find('\t', a + 1);
    if (b == std::string::npos || line.find('\t', b + 1) != std::string::npos) {
      ADD_FAILURE() << path << ":" << n << ": not name<TAB>status<TAB>reason: " << line;
      continue;
    }
    Classification c{line.substr(0, a), line.substr(a + 1, b - a - 1), line.substr(b + 1), n};
    if (c.status != "fits" && c.status != "refused" && c.status != "known-failure")
      ADD_FAILURE() << path << ":" << n << ": status must be fits, refused or known-failure: " << c.status;
    if (c.reason.empty()) ADD_FAILURE() << path << ":" << n << ": no reason";
    if (c.status != "fits" && c.reason.find(" -- ") == std::string::npos)
      ADD_FAILURE() << path << ":" << n << ": a " << c.status << " reason is KEY -- explanation";
    out.push_back(std::move(c));
  }
  return out;
}

void expect_classification_holds(const Classification& c, const std::filesystem::path& mesh_file) {
  TempDir dir;
  SCOPED_TRACE(c.name + " (" + c.status + ": " + c.reason + ")");
  if (c.status == "refused") {
    const CliResult r = run_cli({"fit", mesh_file.string(), "-o", (dir / "out.step").string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_NE(r.err.find(c.key()), std::string::npos) << "the refusal does not name `" << c.key() << "`: " << r.err;
    EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
    return;
  }
  const std::vector<std::string> extra = c.with_repair() ? std::vector<std::string>{"--repair"} : std::vector<std::string>{};
  if (c.with_repair()) {
    const CliResult r = run_cli({"fit", mesh_file.string(), "-o", (dir / "unrepaired.step").string()});
    EXPECT_EQ(r.exit_code, 3) << "fits only with --repair, so without it it is refused: " << r.err;
    EXPECT_NE(r.err.find("--repair"), std::string::npos) << "the refusal names --repair: " << r.err;
  }
  const FitVerdict v = fit_verdict(mesh_file, dir.path(), extra);
  std::cout << c.name << ": " << (v.failure.empty() ? "accepted" : v.failure) << "; " << v.summary << "\n";
  if (c.status == "fits") {
    EXPECT_TRUE(v.failure.empty()) << v.failure << "\n" << v.summary;
  } else {
    // A known failure that no longer fails is good news: the line is to be changed to fits.
    EXPECT_FALSE(v.failure.empty()) << "classified known-failure but it fits now: change its line to fits\n" << v.summary;
    const std::string seen = v.failure + "\n" + v.summary;  // the summary of a failed fit is its whole stderr
    if (!v.failure.empty()) {
      EXPECT_NE(seen.find(c.key()), std::string::npos) << "fails otherwise than classified: " << seen;
    }
  }
}

}  // namespace meshfit::test
