// The `meshfit` command-line tool. Exit codes: 0 ok, 1 internal failure, 2 usage error,
// 3 bad input (unreadable file, invalid mesh, invalid edit).

#include <iostream>
#include <vector>

#include "cli_common.h"
#include "meshfit/core/error.h"

int main(int argc, char** argv) {
  using namespace meshfit;
  CLI::App app{"meshfit: fit networks of cubic B-spline patches to triangle meshes"};
  app.set_version_flag("--version", std::string("meshfit ") + MESHFIT_VERSION);
  app.require_subcommand(1);
  std::vector<cli::Command> commands;
  commands.push_back(cli::add_info_command(app));
  commands.push_back(cli::add_segment_command(app));
  commands.push_back(cli::add_edit_command(app));
  commands.push_back(cli::add_fit_command(app));
  commands.push_back(cli::add_view_command(app));
  commands.push_back(cli::add_render_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "meshfit: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "meshfit: error: " << e.what() << "\n";
    return exit_code(e);
  }
}
