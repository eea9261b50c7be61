#pragma once
// A run's rows by column name: telemetry.csv as written by isc-sim, isc-record or a black
// box (any columns, in any later version's order: columns are looked up by name, never by
// position, so rows with the fidelity issue's img_* columns just carry them), or live rows
// from the ring. Values are doubles as the CSV prints them. Not real-time.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace isc::view {

using Json = nlohmann::ordered_json;

class RunTable {
 public:
  RunTable() = default;
  explicit RunTable(std::vector<std::string> columns);

  /// Reads a CSV with a header line. Throws std::runtime_error("PATH: REASON") when it cannot
  /// be read, has no header, no `t` column, or a row whose field count or numbers are wrong
  /// (the line is named).
  static RunTable readCsv(const std::string& path);
  /// The same from text (tests); `name` is used in messages.
  static RunTable parseCsv(std::string_view text, const std::string& name);

  const std::vector<std::string>& columns() const noexcept { return columns_; }
  /// The column's index, or -1 when this run has no such column.
  int column(std::string_view name) const noexcept;
  bool has(std::string_view name) const noexcept { return column(name) >= 0; }
  std::size_t rows() const noexcept { return columns_.empty() ? 0 : values_.size() / columns_.size(); }
  bool empty() const noexcept { return rows() == 0; }
  double at(std::size_t row, int column) const noexcept { return values_[row * columns_.size() + static_cast<std::size_t>(column)]; }
  /// The value of a named column, or `fallback` when the run has none.
  double value(std::size_t row, std::string_view name, double fallback = 0.0) const noexcept;

  /// Appends a row of columns().size() values (live rows).
  void append(const std::vector<double>& row);
  /// Drops the oldest rows so that at most `keep` remain (live history).
  void keepLast(std::size_t keep);
  void clear() noexcept { values_.clear(); }

  /// The row whose t is nearest to `t` (the earliest of equals); rows() when empty. Time is
  /// searched by bisection while it increases, which a recording appended after a firmware
  /// restart does not: then every row is compared.
  std::size_t nearest(double t) const noexcept;
  /// The row as a JSON object keyed by the column names (NaN and infinities as null).
  Json rowJson(std::size_t row) const;
  /// Named columns over [from, to] (s), every stride-th row so that at most `maxPoints`
  /// remain: {"t": [...], NAME: [...], ...}; a column the run lacks is left out.
  Json series(const std::vector<std::string>& names, double from, double to, std::size_t maxPoints) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;  ///< row-major
  bool increasing_ = true;      ///< t never decreased so far
};

}  // namespace isc::view
