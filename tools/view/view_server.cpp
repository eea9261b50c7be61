#include "tools/view/view_server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <thread>

#include "tools/view/frame_pose.hpp"

namespace isc::view {

namespace {

constexpr std::size_t kServerThreads = 32;

void sendJson(httplib::Response& res, const Json& body, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void badRequest(httplib::Response& res, const std::string& why) { sendJson(res, Json{{"error", why}}, 400); }

/// The query's t (s); nullopt when absent (the newest row). False when it is not a number.
bool timeParameter(const httplib::Request& req, std::optional<double>& t) {
  if (!req.has_param("t")) return true;
  const std::string text = req.get_param_value("t");
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) return false;
  t = v;
  return true;
}

double numberParameter(const httplib::Request& req, const char* name, double fallback) {
  if (!req.has_param(name)) return fallback;
  const std::string text = req.get_param_value(name);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return text.empty() || *end != '\0' || std::isnan(v) ? fallback : v;
}

}  // namespace

ViewServer::ViewServer(std::shared_ptr<RunSource> source, std::shared_ptr<const RunTable> planCosts,
                       ServerOptions options)
    : source_(std::move(source)), planCosts_(std::move(planCosts)), options_(std::move(options)),
      server_(std::make_unique<httplib::Server>()) {
  routes();
}

ViewServer::~ViewServer() { stop(); }

void ViewServer::routes() {
  httplib::Server& s = *server_;
  // Each connection holds a pool thread while it is open: a browser keeps ~6 alive per
  // page, and every /api/live stream holds one for as long as it lasts. httplib's default (8
  // threads) left a page's next request queued behind idle keep-alive connections.
  s.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  s.set_keep_alive_max_count(1000);
  s.set_keep_alive_timeout(2);
  // httplib's default sets SO_REUSEPORT: a second viewer on the same port would bind too and
  // share the connections silently. SO_REUSEADDR alone still allows a restart right away.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  s.set_file_extension_and_mimetype_mapping("js", "text/javascript");
  s.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
  s.set_mount_point("/vendor", options_.vendorDirectory);
  s.set_mount_point("/", options_.webDirectory);

  s.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) { sendJson(res, source_->status()); });
  s.Get("/api/scene", [this](const httplib::Request&, httplib::Response& res) {
    Json scene = source_->geometry().scene;
    scene["has_plan"] = !source_->plan().empty();
    sendJson(res, scene);
  });
  s.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) { sendJson(res, source_->events()); });

  // The row nearest to t (or the newest): from the whole run, or in live mode the history.
  auto pick = [this](const httplib::Request& req, httplib::Response& res, std::shared_ptr<const RunTable>& table,
                     std::size_t& row) {
    std::optional<double> t;
    if (!timeParameter(req, t)) {
      badRequest(res, "t must be a number of seconds");
      return false;
    }
    if (t) {
      table = source_->rows();
      row = table->nearest(*t);
    } else {
      std::uint64_t sequence = 0;
      table = source_->latest(sequence);
      row = 0;
    }
    if (!table || table->empty()) {
      sendJson(res, Json{{"error", "no telemetry yet"}}, 404);
      return false;
    }
    return true;
  };
  s.Get("/api/frame", [pick](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<const RunTable> table;
    std::size_t row = 0;
    if (pick(req, res, table, row)) sendJson(res, table->rowJson(row));
  });
  s.Get("/api/pose", [this, pick](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<const RunTable> table;
    std::size_t row = 0;
    if (pick(req, res, table, row)) sendJson(res, framePose(source_->geometry(), *table, row, source_->plan()));
  });
  s.Get("/api/series", [this](const httplib::Request& req, httplib::Response& res) {
    std::vector<std::string> names;
    std::stringstream list(req.get_param_value("columns"));
    for (std::string name; std::getline(list, name, ',');) {
      if (!name.empty()) names.push_back(name);
    }
    const double from = numberParameter(req, "from", -1e300), to = numberParameter(req, "to", 1e300);
    const double max = numberParameter(req, "max", 4000.0);
    const auto table = source_->rows();
    sendJson(res, table->series(names, from, to, max >= 1.0 ? static_cast<std::size_t>(max) : 1));
  });
  s.Get("/api/plan_costs", [this](const httplib::Request&, httplib::Response& res) {
    if (!planCosts_ || planCosts_->empty()) {
      sendJson(res, Json::object());
      return;
    }
    sendJson(res, planCosts_->series(planCosts_->columns(), -1e300, 1e300, 100000));
  });
  s.Get("/api/live", [this](const httplib::Request&, httplib::Response& res) {
    if (source_->status().value("mode", std::string()) != "live") {
      sendJson(res, Json{{"error", "not live: a replay has no stream (isc-view --live)"}}, 404);
      return;
    }
    res.set_header("Cache-Control", "no-store");
    const auto period = std::chrono::duration<double>(1.0 / options_.liveRateHz);
    res.set_chunked_content_provider("text/event-stream", [this, period, sent = std::uint64_t{0},
                                                           lastStatus = std::chrono::steady_clock::time_point{}](
                                                              std::size_t, httplib::DataSink& sink) mutable {
      // One message per new row at most every period: a page that reads slowly only delays
      // this connection's own thread (its writes time out and the stream ends); the
      // follower and the ring never see it.
      if (stopping_ || !sink.is_writable()) return false;
      std::this_thread::sleep_for(period);
      std::uint64_t sequence = 0;
      const auto latest = source_->latest(sequence);
      const auto now = std::chrono::steady_clock::now();
      std::string message;
      if (latest && !latest->empty() && sequence != sent) {
        sent = sequence;
        const Json body{{"frame", latest->rowJson(0)}, {"pose", framePose(source_->geometry(), *latest, 0, source_->plan())}};
        message = "event: frame\ndata: " + body.dump() + "\n\n";
      }
      if (now - lastStatus > std::chrono::milliseconds(500)) {
        lastStatus = now;
        message += "event: status\ndata: " + source_->status().dump() + "\n\n";
      }
      if (message.empty()) message = ": idle\n\n";  // a comment keeps the stream (and is_writable) honest
      return sink.write(message.data(), message.size());
    });
  });
}

int ViewServer::bind(std::string& reason) {
  errno = 0;
  const int port = options_.port == 0 ? server_->bind_to_any_port(options_.bind)
                                      : (server_->bind_to_port(options_.bind, options_.port) ? options_.port : -1);
  if (port < 0) {
    reason = errno != 0 ? std::strerror(errno) : "cannot bind";
  }
  return port;
}

bool ViewServer::listen() { return server_->listen_after_bind(); }

void ViewServer::stop() {
  stopping_ = true;
  if (server_) server_->stop();
}

}  // namespace isc::view
