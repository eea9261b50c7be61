#pragma once
// A checked view of one TOML table: every read names its key, type and range, and
// finish() rejects the keys nobody asked for, so a typo in a config file is an
// error naming the key instead of a silently ignored setting.
#include <array>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "control/parameters/parameter.hpp"
#include "firmware/config/config_error.hpp"

namespace isc {

/// Closed unless it says otherwise ({min, max} reads as [min, max]).
using Range = Interval;

/// Configuration files are small: anything larger is not one (and /dev/zero never ends).
inline constexpr std::size_t kMaxConfigBytes = 1 << 20;

/// The text of a configuration file: a regular file (symlinks followed) of at most
/// kMaxConfigBytes holding at least one setting. A directory, a device, a pipe
/// (/dev/stdin), an empty or comment-only file is a ConfigError naming the path, so an
/// empty /etc/isc/cell.toml can never quietly run the code defaults.
std::string readConfigText(const std::string& path);

/// The directory part of a file path ("." for a bare file name): where relative paths
/// inside that config file are resolved.
std::string directoryOf(const std::string& path);

class TomlReader {
 public:
  /// Parses `text` (named `file` in errors); throws ConfigError on a syntax error.
  static TomlReader parse(std::string_view text, std::string file);
  /// Reads and parses a file; throws ConfigError when it cannot be read.
  static TomlReader parseFile(const std::string& path);

  TomlReader(std::shared_ptr<const toml::table> root, const toml::table& table, std::string file,
             std::string prefix);

  bool has(std::string_view key) const;
  double number(std::string_view key, Range range);
  double numberOr(std::string_view key, double fallback, Range range);
  long integer(std::string_view key, long min, long max);
  long integerOr(std::string_view key, long fallback, long min, long max);
  bool boolean(std::string_view key);
  bool booleanOr(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string stringOr(std::string_view key, std::string fallback);
  /// A string that must be one of `allowed`.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed);
  std::vector<double> numbers(std::string_view key, std::size_t count, Range range);
  template <std::size_t N>
  std::array<double, N> numbers(std::string_view key, Range range) {
    const std::vector<double> v = numbers(key, N, range);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  TomlReader table(std::string_view key);
  /// An array of tables ([[key]]); empty when the key is absent.
  std::vector<TomlReader> tables(std::string_view key);

  /// Throws for any key of this table that was never read.
  void finish() const;

  /// From now on (and in its sub-tables), every key this reader is asked for must be
  /// written: the *Or accessors refuse their fallback and fail naming the key and `why`
  /// (hal = "hardware" runs on nothing but what the file says).
  void requireEveryKey(std::string why) { strict_ = std::move(why); }
  /// Whether an optional key must be read anyway (requireEveryKey was called).
  bool wants(std::string_view key) const { return has(key) || !strict_.empty(); }

  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;
  const std::string& file() const noexcept { return file_; }
  std::string path(std::string_view key) const;

 private:
  const toml::node* find(std::string_view key);
  const toml::node& require(std::string_view key);

  std::shared_ptr<const toml::table> root_;  // keeps the parsed document alive for sub-readers
  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::set<std::string, std::less<>> used_;
  std::string strict_;  ///< non-empty: no defaults, this is why
};

}  // namespace isc
