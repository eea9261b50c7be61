#include "tests/support/test_data.hpp"

#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace isc::test {

std::string dataPath(const std::string& name) { return std::string(ISC_TEST_DATA_DIR) + "/" + name; }

std::vector<std::vector<double>> readCsv(const std::string& path, std::vector<std::string>* header) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);
  if (header) {
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) header->push_back(cell);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream s(line);
    std::vector<double> row;
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

ViperModel viper850() {
  constexpr double pi = std::numbers::pi;
  constexpr double deg = pi / 180.0;
  ViperParameters p;
  p.dh = {DhRow{0.075, 0.335, -pi / 2, 0.0}, DhRow{0.365, 0.0, 0.0, 0.0}, DhRow{0.090, 0.0, -pi / 2, -pi},
          DhRow{0.0, 0.405, pi / 2, 0.0},    DhRow{0.0, 0.0, -pi / 2, 0.0}, DhRow{0.0, 0.0, 0.0, -pi}};
  p.flange_d = 0.1816;
  p.limits.lower << -170 * deg, -190 * deg, -29 * deg, -190 * deg, -120 * deg, -360 * deg;
  p.limits.upper << 170 * deg, 45 * deg, 256 * deg, 190 * deg, 120 * deg, 360 * deg;
  p.limits.margin.setConstant(2 * deg);
  return ViperModel(p);
}

}  // namespace isc::test
