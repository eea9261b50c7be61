#pragma once
// isc-view's HTTP side (cpp-httplib, docs/dependencies.md): the page and the vendored
// three.js as files, and a read-only JSON API over a RunSource (docs/view.md):
//   GET /api/frame?t=S   the telemetry row nearest to t, keyed by the CSV column names
//   GET /api/events      faults and events [{t, kind, category, value}]
//   GET /api/pose?t=S    what the 3D view draws for that row (frame_pose.hpp)
//   GET /api/scene       the cell's static geometry;  GET /api/status  the source
//   GET /api/series?columns=A,B&from=S&to=S&max=N   columns for the time plots
//   GET /api/plan_costs  isc-sim's plan_costs.csv as columns (replay)
//   GET /api/live        server-sent events: the newest row and pose (live)
#include <atomic>
#include <memory>
#include <string>

#include "tools/view/run_source.hpp"

namespace httplib {
class Server;
}

namespace isc::view {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;            ///< 0: any free port (printed at start)
  std::string webDirectory;   ///< index.html and js/
  std::string vendorDirectory;  ///< three.module.min.js and addons/
  double liveRateHz = 50.0;   ///< how often /api/live looks for a new row
};

class ViewServer {
 public:
  ViewServer(std::shared_ptr<RunSource> source, std::shared_ptr<const RunTable> planCosts, ServerOptions options);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  /// Binds; returns the port, or -1 with `reason` set (e.g. the address is in use).
  int bind(std::string& reason);
  /// Serves until stop() (from another thread or a signal watcher).
  bool listen();
  void stop();

 private:
  void routes();

  std::shared_ptr<RunSource> source_;
  std::shared_ptr<const RunTable> planCosts_;
  ServerOptions options_;
  std::unique_ptr<httplib::Server> server_;
  std::atomic<bool> stopping_{false};
};

}  // namespace isc::view
