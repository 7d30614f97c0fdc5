#include "meshfit/export/export_network.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "meshfit/core/error.h"
#include "meshfit/core/progress.h"
#include "meshfit/export/network_json.h"
#include "meshfit/export/network_obj.h"

namespace meshfit {

ExportFormat export_format(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".step" || ext == ".stp") return ExportFormat::step;
  if (ext == ".iges" || ext == ".igs") return ExportFormat::iges;
  if (ext == ".obj") return ExportFormat::obj;
  if (ext == ".json") return ExportFormat::json;
  throw InvalidInputError(path.string() + ": unknown output extension '" + path.extension().string() +
                          "' (use .step, .stp, .iges, .igs, .obj or .json)");
}

ShapeSummary export_network(const std::vector<std::filesystem::path>& outputs, const PatchNetwork& network,
                            const PatchSides& sides, const ExportOptions& options) {
  std::vector<ExportFormat> formats;
  std::set<std::filesystem::path> seen;
  for (const auto& path : outputs) {
    formats.push_back(export_format(path));
    if (!seen.insert(std::filesystem::absolute(path).lexically_normal()).second)
      throw InvalidInputError(path.string() + ": the same output is given twice");
  }
  const ProgressSpan progress(options.progress);
  progress.report(0.0);
  const BrepShape shape = build_brep(network, sides);
  progress.report(0.05);
  const ShapeSummary summary = summarize_shape(shape);
  progress.report(0.6);
  if (!summary.valid) throw TopologyError("the B-rep of the fitted network is invalid: " + summary.check_message);
  const ProgressSpan writing = progress.sub(0.6, 1.0);

  std::vector<std::filesystem::path> written;
  try {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      switch (formats[i]) {
        case ExportFormat::step: write_step(outputs[i], shape, options.cad); break;
        case ExportFormat::iges: write_iges(outputs[i], shape, options.cad); break;
        case ExportFormat::obj: write_network_obj(outputs[i], network, sides, options.obj_resolution); break;
        case ExportFormat::json: write_network_json(outputs[i], network, sides); break;
      }
      written.push_back(outputs[i]);
      writing.report(static_cast<double>(i + 1) / static_cast<double>(outputs.size()));
    }
  } catch (...) {
    for (const auto& path : written) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
    throw;
  }
  progress.report(1.0);
  return summary;
}

}  // namespace meshfit
