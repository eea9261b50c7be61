#include "tools/view/run_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace isc::view {

namespace {

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::string_view trimLineEnd(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
  return line;
}

}  // namespace

RunTable::RunTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

RunTable RunTable::readCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read failed: " + std::strerror(errno));
  return parseCsv(text.str(), path);
}

RunTable RunTable::parseCsv(std::string_view text, const std::string& name) {
  std::size_t pos = 0, lineNumber = 0;
  auto nextLine = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    const std::size_t end = text.find('\n', pos);
    line = trimLineEnd(text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos));
    pos = end == std::string_view::npos ? text.size() : end + 1;
    ++lineNumber;
    return true;
  };
  std::string_view line;
  if (!nextLine(line) || line.empty()) throw std::runtime_error(name + ": empty, no header line");
  std::vector<std::string> columns;
  for (const std::string_view field : splitFields(line)) columns.emplace_back(field);
  RunTable table(std::move(columns));
  if (table.column("t") != 0) throw std::runtime_error(name + ": the first column is not t (not a telemetry file?)");
  std::vector<double> row(table.columns_.size());
  std::string number;
  while (nextLine(line)) {
    if (line.empty()) continue;
    const auto fields = splitFields(line);
    if (fields.size() != table.columns_.size()) {
      throw std::runtime_error(name + ":" + std::to_string(lineNumber) + ": " + std::to_string(fields.size()) +
                               " fields, the header has " + std::to_string(table.columns_.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      number.assign(fields[i]);
      char* end = nullptr;
      row[i] = std::strtod(number.c_str(), &end);
      if (number.empty() || *end != '\0') {
        throw std::runtime_error(name + ":" + std::to_string(lineNumber) + ": column " + table.columns_[i] +
                                 " is not a number: '" + number + "'");
      }
    }
    table.append(row);
  }
  return table;
}

int RunTable::column(std::string_view name) const noexcept {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  return it == columns_.end() ? -1 : static_cast<int>(it - columns_.begin());
}

double RunTable::value(std::size_t row, std::string_view name, double fallback) const noexcept {
  const int c = column(name);
  return c < 0 ? fallback : at(row, c);
}

void RunTable::append(const std::vector<double>& row) {
  if (row.size() != columns_.size()) throw std::invalid_argument("RunTable::append: wrong row size");
  if (!empty() && row[0] < values_[values_.size() - columns_.size()]) increasing_ = false;
  values_.insert(values_.end(), row.begin(), row.end());
}

void RunTable::keepLast(std::size_t keep) {
  if (rows() <= keep) return;
  values_.erase(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>((rows() - keep) * columns_.size()));
}

std::size_t RunTable::nearest(double t) const noexcept {
  const std::size_t n = rows();
  if (n == 0 || !std::isfinite(t)) return n;
  if (!increasing_) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < n; ++i) {
      if (std::fabs(at(i, 0) - t) < std::fabs(at(best, 0) - t)) best = i;
    }
    return best;
  }
  std::size_t lo = 0, hi = n;  // first row with t_i >= t
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (at(mid, 0) < t) lo = mid + 1; else hi = mid;
  }
  if (lo == n) return n - 1;
  if (lo > 0 && t - at(lo - 1, 0) <= at(lo, 0) - t) return lo - 1;
  return lo;
}

Json RunTable::rowJson(std::size_t row) const {
  Json j = Json::object();
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const double v = at(row, static_cast<int>(c));
    j[columns_[c]] = std::isfinite(v) ? Json(v) : Json(nullptr);
  }
  return j;
}

Json RunTable::series(const std::vector<std::string>& names, double from, double to, std::size_t maxPoints) const {
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < rows(); ++i) {
    const double t = at(i, 0);
    if (t >= from && t <= to) picked.push_back(i);
  }
  const std::size_t stride = maxPoints == 0 ? 1 : std::max<std::size_t>(1, (picked.size() + maxPoints - 1) / maxPoints);
  Json out = Json::object();
  std::vector<int> cols{0};
  std::vector<std::string> keys{"t"};
  for (const std::string& name : names) {
    const int c = column(name);
    if (c > 0 && std::find(keys.begin(), keys.end(), name) == keys.end()) {
      cols.push_back(c);
      keys.push_back(name);
    }
  }
  for (std::size_t k = 0; k < cols.size(); ++k) {
    Json values = Json::array();
    for (std::size_t i = 0; i < picked.size(); i += stride) {
      const double v = at(picked[i], cols[k]);
      values.push_back(std::isfinite(v) ? Json(v) : Json(nullptr));
    }
    out[keys[k]] = std::move(values);
  }
  return out;
}

}  // namespace isc::view
