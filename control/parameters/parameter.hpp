#pragma once
// A configurable parameter, declared once beside the struct it sets (PX4's parameter
// definitions are the model): its key in the configuration file, unit, range and one line
// of documentation, bound to the member. The struct's initialiser is the default. The
// TOML reader (firmware/config), validate() and the reference page docs/configuration.md
// (`isc-firmware --config-reference`) are all derived from the declaration, so a range is
// written in one place.
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include <Eigen/Core>

namespace isc {

/// Closed or open at either end: (0, 1) says "strictly between", [0, 1] "inclusive".
struct Interval {
  double min;
  double max;
  bool minOpen = false;
  bool maxOpen = false;

  static constexpr Interval closed(double a, double b) { return {a, b, false, false}; }
  static constexpr Interval open(double a, double b) { return {a, b, true, true}; }
  static constexpr Interval openMin(double a, double b) { return {a, b, true, false}; }
  static constexpr Interval openMax(double a, double b) { return {a, b, false, true}; }

  constexpr bool contains(double v) const noexcept {
    // NaN fails every comparison, so it is never inside.
    return (minOpen ? v > min : v >= min) && (maxOpen ? v < max : v <= max);
  }
  /// "[0.001, 100]", "(0, 1)".
  std::string describe() const;
};

/// "<key>[i]: must be in <range> <unit>" (no index when i < 0).
std::string outOfRange(std::string_view key, int i, const Interval& range, std::string_view unit);

template <typename S>
struct Parameter {
  using Member = std::variant<double S::*, int S::*, bool S::*, std::string S::*, Eigen::Matrix<double, 3, 1> S::*,
                              Eigen::Matrix<double, 4, 1> S::*, Eigen::Matrix<double, 6, 1> S::*>;
  std::string_view key;   ///< in the file, with its unit in the name (e.g. "stall_limit_ms")
  Member member;
  std::string_view unit;  ///< of the file's value ("" for counts and flags)
  Interval range;         ///< of the file's value, every component (numbers only)
  double scale;           ///< member = file value × scale (ms in the file, s in the code: 1e-3)
  std::string_view doc;
};

template <typename S>
using ParameterList = std::span<const Parameter<S>>;

/// How many values a member holds (1, or a vector's size; 0 for a string) and the i-th, in
/// the member's units.
template <typename S>
int valueCount(const S& s, const Parameter<S>& p) {
  return std::visit(
      [&](auto m) -> int {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int> || std::is_same_v<T, bool>) {
          return 1;
        } else if constexpr (std::is_same_v<T, std::string>) {
          return 0;
        } else {
          return static_cast<int>(T::RowsAtCompileTime);
        }
      },
      p.member);
}

template <typename S>
double memberValue(const S& s, const Parameter<S>& p, int i) {
  return std::visit(
      [&](auto m) -> double {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, double>) {
          return s.*m;
        } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, bool>) {
          return static_cast<double>(s.*m);
        } else if constexpr (std::is_same_v<T, std::string>) {
          return 0.0;
        } else {
          return (s.*m)[i];
        }
      },
      p.member);
}

/// "<key>: must be in <range> <unit>" for the first parameter out of its declared range
/// (NaN included), else empty. The structs' validate() start here and add what relates
/// two parameters.
template <typename S>
std::string checkRanges(const S& s, ParameterList<S> list) {
  for (const Parameter<S>& p : list) {
    const int n = valueCount(s, p);
    if (std::holds_alternative<bool S::*>(p.member)) continue;
    for (int i = 0; i < n; ++i) {
      // Compared in the member's units: the reader stored v × scale, and min × scale is the
      // same product when v was min, so a bound written in the file stays inside.
      Interval r = p.range;
      r.min *= p.scale;
      r.max *= p.scale;
      if (!r.contains(memberValue(s, p, i))) {
        return outOfRange(p.key, n > 1 ? i : -1, p.range, p.unit);
      }
    }
  }
  return "";
}

}  // namespace isc
