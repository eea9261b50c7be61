#include "tools/view/replay_source.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace isc::view {

namespace {

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

Json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": " + std::strerror(errno));
  try {
    return Json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

/// telemetry.csv, or the folder's only black box (a safety stop's folder holds just that).
std::string telemetryFile(const std::string& folder) {
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) throw std::runtime_error(folder + ": " + std::strerror(errno));
  if (!S_ISDIR(st.st_mode)) throw std::runtime_error(folder + ": not a directory");
  if (exists(folder + "/telemetry.csv")) return folder + "/telemetry.csv";
  std::string box;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("blackbox-", 0) == 0 && entry.path().extension() == ".csv") {
      if (!box.empty()) throw std::runtime_error(folder + ": no telemetry.csv and more than one black box");
      box = entry.path().string();
    }
  }
  if (box.empty()) throw std::runtime_error(folder + ": no telemetry.csv (nor a blackbox-*.csv)");
  return box;
}

}  // namespace

ReplaySource::ReplaySource(const std::string& folder, const SystemConfig& system) {
  const std::string telemetry = telemetryFile(folder);
  auto rows = std::make_shared<RunTable>(RunTable::readCsv(telemetry));
  if (rows->empty()) throw std::runtime_error(telemetry + ": no rows");
  const std::string scenePath = folder + "/scene.json";
  const bool hasScene = exists(scenePath);
  const Json scene = hasScene ? readJson(scenePath) : Json();
  geometry_ = hasScene ? viewGeometry(system, scene) : viewGeometry(system);
  if (exists(folder + "/scene.csv")) plan_ = RunTable::readCsv(folder + "/scene.csv");
  if (exists(folder + "/plan_costs.csv")) planCosts_ = RunTable::readCsv(folder + "/plan_costs.csv");

  // The run's own events when isc-sim found them at full rate; else what these rows show.
  std::vector<tools::RunEvent> found;
  if (scene.is_object() && scene.contains("events") && scene["events"].is_array()) {
    for (const Json& e : scene["events"]) {
      found.push_back({e.value("t", 0.0), e.value("kind", std::string("event")), e.value("category", std::string("event")),
                       e.value("value", 0.0)});
    }
  } else {
    found = detectEvents(*rows);
  }
  Json summary;
  if (exists(folder + "/summary.json")) {
    summary = readJson(folder + "/summary.json");
    // The safety log sees every condition, the fault column only the most severe one.
    for (const Json& f : summary.value("faults", Json::array())) {
      const double t = f.value("t", 0.0);
      const std::string kind = f.value("kind", std::string("fault"));
      bool known = false;
      for (const tools::RunEvent& e : found) known = known || (e.kind == kind && std::fabs(e.t - t) < 0.05);
      if (!known) found.push_back({t, kind, "fault", 0.0});
    }
    std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  }
  events_ = eventsJson(found);

  status_["mode"] = "replay";
  status_["folder"] = folder;
  status_["telemetry"] = telemetry;
  status_["rows"] = rows->rows();
  status_["t_first"] = rows->at(0, 0);
  status_["t_last"] = rows->at(rows->rows() - 1, 0);
  status_["columns"] = rows->columns();
  Json files = Json::array();
  for (const char* f : {"scene.json", "scene.csv", "summary.json", "plan_costs.csv"}) {
    if (exists(folder + "/" + f)) files.push_back(f);
  }
  status_["files"] = std::move(files);
  if (summary.is_object()) {
    for (const char* key : {"isc_version", "git_commit", "scenario_sha256", "started_utc"}) {
      if (summary.contains(key)) status_[key] = summary[key];
    }
  }
  auto last = std::make_shared<RunTable>(rows->columns());
  std::vector<double> lastRow(rows->columns().size());
  for (std::size_t c = 0; c < lastRow.size(); ++c) lastRow[c] = rows->at(rows->rows() - 1, static_cast<int>(c));
  last->append(lastRow);
  last_ = std::move(last);
  rows_ = std::move(rows);
}

std::shared_ptr<const RunTable> ReplaySource::latest(std::uint64_t& sequence) const {
  sequence = 1;
  return last_;
}

}  // namespace isc::view
