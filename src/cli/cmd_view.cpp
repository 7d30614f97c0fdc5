// meshfit view INPUT [--layout FILE] [--corners FILE] [segmentation options as for fit] [--port P] [--open-timeout S]
// The browser editor: a local server on 127.0.0.1 with the page and its JSON API (src/viewer).

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "cli_common.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/segmentation/corners.h"
#include "viewer/view_server.h"

namespace meshfit::cli {
namespace {

struct ViewArgs {
  InputOptions input;
  std::string layout;
  SegmentationArgs segmentation;  //!< the same segmentation options and defaults as segment and fit
  int port = 8000;
  std::optional<double> open_timeout;
  std::optional<double> memory_budget;  //!< GB
};

//! Blocks SIGINT and SIGTERM in this thread and every thread it starts afterwards, so that only
//! the watcher sees them (with sigtimedwait) and can stop the server from an ordinary thread.
sigset_t block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

int run_view(const ViewArgs& args) {
  const sigset_t stop_signals = block_stop_signals();

  LoadedMesh loaded = load_mesh_or_throw(args.input.input, args.input.load_options());
  const auto mesh = std::make_shared<const SurfaceMesh>(std::move(loaded.build.mesh));
  // The options `meshfit fit` uses by default, so that the session's edit script replays there.
  SegmentLayoutOptions options = args.segmentation.options();
  std::vector<CornerPoint> corners = std::move(options.tiles.corners);
  options.tiles.corners.clear();
  std::optional<view::ViewSession> session;
  if (!args.layout.empty())
    session.emplace(view::ViewSession::from_layout(mesh, load_layout(args.layout, mesh), options));
  else
    session.emplace(mesh, std::move(corners), options);
  view::ApiOptions api_options;
  api_options.title = loaded.source;
  if (args.memory_budget) api_options.memory_budget = static_cast<std::size_t>(*args.memory_budget * 1e9);
  view::ViewApi api(std::move(*session), view::WebAssets::load(view::default_web_dir()), api_options);
  view::ViewServer server(api);
  server.bind(args.port);

  std::atomic<bool> finished{false};
  std::atomic<int> stopped_by{0};  // the signal, or -1 for the open timeout
  std::thread watcher([&] {
    const auto start = std::chrono::steady_clock::now();
    const timespec tick{0, 100'000'000};
    while (!finished) {
      if (!stopped_by) {
        const int s = sigtimedwait(&stop_signals, nullptr, &tick);
        if (s > 0) {
          stopped_by = s;
          api.cancel_fit();  // a running fit ends at its next check; the API's destructor waits for it
        }
        if (args.open_timeout && !server.page_opened() &&
            seconds_since(start) > *args.open_timeout)
          stopped_by = -1;
      } else {
        // Until run() has returned: a stop before the server listens would be lost.
        server.stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  });

  std::cout << "meshfit view: " << loaded.source << " (" << mesh->n_faces() << " faces)\n";
  std::cout << "serving " << server.url() << " (Ctrl-C to stop)" << std::endl;
  server.run();
  finished = true;
  watcher.join();
  if (stopped_by == -1)
    std::cerr << "meshfit view: no page was opened within " << *args.open_timeout << " s; stopped\n";
  else
    std::cout << "meshfit view: stopped\n";
  return 0;
}

}  // namespace

Command add_view_command(CLI::App& parent) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* app = parent.add_subcommand("view", "The browser editor: segment, edit the layout (corners, merge, split, move, reroute), fit, undo/redo, download STEP/IGES/layout/edit script");
  app->footer(
      "Serves a page and its JSON API on 127.0.0.1 only and prints the address to open. Every change made on the page is an\n"
      "edit-script operation; the page downloads the layout (meshfit-layout/1), the edit script (meshfit-edits/1, replayed by\n"
      "`meshfit fit --edits`) and the fitted surfaces as STEP or IGES.\n"
      "Fits run in the background (the page shows their progress and can cancel them). Ctrl-C (SIGINT) or SIGTERM cancels a\n"
      "running fit and stops the server (exit 0).");
  args->input.add_to(*app);
  app->add_option("--layout", args->layout, "start from this layout (meshfit-layout/1) of INPUT instead of segmenting")->check(CLI::ExistingFile);
  if (CLI::Option* corners = args->segmentation.add_to(*app)) corners->excludes("--layout");
  app->add_option("--port", args->port, "port on 127.0.0.1; 0 picks a free one (the address printed says which)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app->add_option("--open-timeout", args->open_timeout,
                  "stop (exit 0) when no browser has opened the page within this many seconds; keeps a forgotten server from running on")
      ->check(CLI::PositiveNumber);
  app->add_option("--memory-budget", args->memory_budget,
                  "GB a fit may take by its estimate; larger fits are refused with what they would need (default: half of the machine's memory)")
      ->check(CLI::PositiveNumber);
  return {app, [args] { return run_view(*args); }};
}

}  // namespace meshfit::cli
