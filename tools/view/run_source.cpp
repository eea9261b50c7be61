#include "tools/view/run_source.hpp"

namespace isc::view {

Json eventsJson(const std::vector<tools::RunEvent>& events) {
  Json list = Json::array();
  for (const tools::RunEvent& e : events) {
    list.push_back(Json{{"t", e.t}, {"kind", e.kind}, {"category", e.category}, {"value", e.value}});
  }
  return list;
}

std::vector<tools::RunEvent> detectEvents(const RunTable& rows) {
  tools::RunEventDetector detector;
  const int hTraj = rows.column("H_traj"), fault = rows.column("fault");
  const int f[3] = {rows.column("f_1"), rows.column("f_2"), rows.column("f_3")};
  for (std::size_t i = 0; i < rows.rows(); ++i) {
    std::array<double, 3> cue{};
    for (int k = 0; k < 3; ++k) cue[static_cast<std::size_t>(k)] = f[k] < 0 ? 0.0 : rows.at(i, f[k]);
    detector.add(rows.at(i, 0), hTraj < 0 ? 0.0 : rows.at(i, hTraj), cue,
                 fault < 0 ? 0 : static_cast<int>(rows.at(i, fault)));
  }
  return detector.events();
}

}  // namespace isc::view
