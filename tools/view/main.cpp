// isc-view (--live [--ring /SHM] | --replay DIR) [--port N] [--bind ADDR] [--config FILE]
// A local web page of the cell, never in the loop: a 3D view of both arms posed with the
// real Viper model, the collision shapes, the object, the plan and the camera, beside time
// plots that follow the cursor; a replay of a run's folder or the firmware's ring followed
// live (read-only). docs/view.md.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <thread>

#include "firmware/config/system_config.hpp"
#include "tools/common/command_line.hpp"
#include "tools/common/spawn.hpp"
#include "tools/view/live_source.hpp"
#include "tools/view/replay_source.hpp"
#include "tools/view/view_server.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

const char* const kFooter =
    "Serves http://ADDR:PORT/ (default 127.0.0.1:8080; --port 0 picks a free port) and prints the address\n"
    "on stdout. It only reads: the ring with a read-only mapping (the firmware never waits for it), a run's\n"
    "folder once at start-up (telemetry.csv or a black box; scene.json, scene.csv, summary.json and\n"
    "plan_costs.csv when present). API: /api/frame?t=S, /api/events, /api/pose?t=S, /api/scene,\n"
    "/api/series, /api/live (docs/view.md).\n"
    "Exit codes: 0 stopped by SIGINT or SIGTERM; 1 a failure, named with its reason (the port in use, an\n"
    "unreadable run folder or config, the page's files or three.js not found); 2 bad arguments.";

/// The page and three.js: installed (PREFIX/bin -> PREFIX/share/isc/view) first, then the
/// source and build trees this binary was built from.
bool findWeb(std::string& web, std::string& vendor) {
  const std::string dir = isc::tools::executableDirectory();
  const std::string installed = dir.empty() ? "" : dir + "/../share/isc/view";
  const std::string page = isc::tools::firstReadable({installed + "/index.html", ISC_VIEW_WEB_DIR "/index.html"});
  const std::string three = isc::tools::firstReadable(
      {installed + "/vendor/three.module.min.js", ISC_VIEW_VENDOR_DIR "/three.module.min.js"});
  if (page.empty()) {
    std::fprintf(stderr, "isc-view: the page (index.html) found neither in %s nor in %s\n", installed.c_str(),
                 ISC_VIEW_WEB_DIR);
    return false;
  }
  if (three.empty()) {
    std::fprintf(stderr, "isc-view: three.js found neither in %s/vendor nor in %s (build the isc_view_vendor target: "
                         "npm ci from tools/view/web/package-lock.json)\n", installed.c_str(), ISC_VIEW_VENDOR_DIR);
    return false;
  }
  web = page.substr(0, page.rfind('/'));
  vendor = three.substr(0, three.rfind('/'));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A live and replay view of the cell in the browser (read-only, never in the loop)."};
  isc::cli::configure(app, "isc-view", kFooter);
  bool live = false;
  std::string replay, ring = "/isc-telemetry", bind = "127.0.0.1", configPath;
  long port = 8080;
  double history = 120.0;
  auto* mode = app.add_option_group("mode", "What to show (exactly one)");
  auto* liveFlag = mode->add_flag("--live", live, "Follow the firmware's telemetry ring");
  mode->add_option("--replay", replay, "A run's folder: isc-sim's --out, the bench's recording, a black box")
      ->check(CLI::ExistingDirectory);
  mode->require_option(1);
  app.add_option("--ring", ring, "Telemetry segment for --live (default /isc-telemetry)")->needs(liveFlag);
  app.add_option("--port", port, "TCP port (default 8080; 0: any free one)")->check(CLI::Range(0, 65535));
  app.add_option("--bind", bind, "Address to listen on (default 127.0.0.1, this machine only)");
  app.add_option("--config", configPath, "System config for the arms' models and the cell (default: the embedded "
                                         "config/sim.toml; a replay's scene.json takes precedence)")
      ->check(CLI::ExistingFile);
  app.add_option("--history", history, "Seconds of live telemetry kept for the plots (default 120)")
      ->check(isc::cli::positive());
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;

  std::string web, vendor;
  if (!findWeb(web, vendor)) return isc::cli::kExitFailure;
  std::shared_ptr<isc::view::RunSource> source;
  std::shared_ptr<const isc::view::RunTable> planCosts;
  try {
    const isc::SystemConfig system = configPath.empty() ? isc::defaultSystemConfig() : isc::loadSystemConfig(configPath);
    if (live) {
      isc::view::LiveOptions options;
      options.ring = ring;
      options.historySeconds = history;
      source = std::make_shared<isc::view::LiveSource>(options, system);
    } else {
      auto run = std::make_shared<isc::view::ReplaySource>(replay, system);
      planCosts = std::make_shared<const isc::view::RunTable>(run->planCosts());
      source = std::move(run);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-view: %s\n", e.what());
    return isc::cli::kExitFailure;
  }

  isc::view::ServerOptions options;
  options.bind = bind;
  options.port = static_cast<int>(port);
  options.webDirectory = web;
  options.vendorDirectory = vendor;
  isc::view::ViewServer server(source, planCosts, options);
  std::string reason;
  const int bound = server.bind(reason);
  if (bound < 0) {
    std::fprintf(stderr, "isc-view: cannot listen on %s:%ld: %s\n", bind.c_str(), port, reason.c_str());
    return isc::cli::kExitFailure;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);  // a page closed mid-stream is a failed write, not the end of the viewer
  std::printf("isc-view: serving http://%s:%d/ (%s)\n", bind.c_str(), bound, live ? ring.c_str() : replay.c_str());
  std::fflush(stdout);
  std::thread watcher([&server] {
    while (!g_stop) usleep(50'000);
    server.stop();
  });
  const bool served = server.listen();
  g_stop = 1;
  watcher.join();
  if (!served) {
    std::fprintf(stderr, "isc-view: the server stopped unexpectedly\n");
    return isc::cli::kExitFailure;
  }
  return isc::cli::kExitOk;
}
