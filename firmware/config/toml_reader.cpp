#include "firmware/config/toml_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

namespace isc {
namespace {

const char* typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

}  // namespace

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

TomlReader TomlReader::parse(std::string_view text, std::string file) {
  std::shared_ptr<const toml::table> root;
  try {
    root = std::make_shared<const toml::table>(toml::parse(text, file));
  } catch (const toml::parse_error& err) {
    std::ostringstream s;
    s << "line " << err.source().begin.line << ", column " << err.source().begin.column << ": "
      << err.description();
    throw ConfigError(file, "", "TOML syntax error at " + s.str());
  }
  const toml::table& table = *root;
  return TomlReader(std::move(root), table, std::move(file), "");
}

std::string readConfigText(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then tells what it is.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw ConfigError(path, "", std::string("cannot open the file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw ConfigError(path, "", std::string("cannot stat the file: ") + std::strerror(err));
  }
  const char* kind = S_ISDIR(st.st_mode) ? "a directory" : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                     : S_ISFIFO(st.st_mode) ? "a pipe" : S_ISSOCK(st.st_mode) ? "a socket" : nullptr;
  if (kind != nullptr) {
    ::close(fd);
    throw ConfigError(path, "", std::string("is ") + kind + ", not a regular configuration file");
  }
  if (st.st_size > static_cast<off_t>(kMaxConfigBytes)) {
    ::close(fd);
    throw ConfigError(path, "", "is " + std::to_string(st.st_size) + " bytes, larger than any configuration (" +
                                    std::to_string(kMaxConfigBytes) + " bytes at most)");
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw ConfigError(path, "", std::string("cannot read the file: ") + (n == 0 ? "it shrank while read" : std::strerror(err)));
    }
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bool setting = false;  // a non-blank line outside a comment
  for (std::size_t i = 0; i < text.size() && !setting;) {
    const std::size_t end = std::min(text.find('\n', i), text.size());
    const std::size_t first = text.find_first_not_of(" \t\r", i);
    setting = first < end && text[first] != '#';
    i = end + 1;
  }
  if (!setting) throw ConfigError(path, "", "is empty (no setting in it): refusing to run on defaults");
  return text;
}

TomlReader TomlReader::parseFile(const std::string& path) {
  return parse(readConfigText(path), path);
}

TomlReader::TomlReader(std::shared_ptr<const toml::table> root, const toml::table& table, std::string file,
                       std::string prefix)
    : root_(std::move(root)), table_(&table), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string TomlReader::path(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void TomlReader::fail(std::string_view key, const std::string& problem) const {
  throw ConfigError(file_, path(key), problem);
}

bool TomlReader::has(std::string_view key) const { return table_->contains(key); }

const toml::node* TomlReader::find(std::string_view key) {
  const toml::node* n = table_->get(key);
  if (n) used_.emplace(key);
  return n;
}

namespace {

/// Optimal string alignment distance (Damerau–Levenshtein without repeated edits): how
/// many typing mistakes turn a into b. Keys are short; this is start-up only.
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

const toml::node& TomlReader::require(std::string_view key) {
  const toml::node* n = find(key);
  if (!n) {
    // A misspelt key is the likelier story than a forgotten one: name the key that is
    // there (and unread) rather than the one that is missing.
    for (const auto& [other, value] : *table_) {
      const std::string_view name = other.str();
      if (used_.count(name) == 0 && editDistance(name, key) <= 2) {
        fail(name, "unknown key (did you mean '" + std::string(key) + "'?)");
      }
    }
    fail(key, strict_.empty() ? "missing required key" : "missing: " + strict_);
  }
  return *n;
}

namespace {

bool asNumber(const toml::node& n, double& out) {
  if (auto f = n.value_exact<double>()) {
    out = *f;
    return true;
  }
  if (auto i = n.value_exact<int64_t>()) {
    out = static_cast<double>(*i);
    return true;
  }
  return false;
}

}  // namespace

double TomlReader::number(std::string_view key, Range range) {
  const toml::node& n = require(key);
  double v = 0.0;
  if (!asNumber(n, v)) fail(key, std::string("expected a number, found ") + typeName(n));
  if (!std::isfinite(v)) fail(key, "must be finite");
  if (!range.contains(v)) {
    std::ostringstream s;
    s << "value " << v << " out of range " << range.describe();
    fail(key, s.str());
  }
  return v;
}

double TomlReader::numberOr(std::string_view key, double fallback, Range range) {
  return has(key) || !strict_.empty() ? number(key, range) : fallback;
}

long TomlReader::integer(std::string_view key, long min, long max) {
  const toml::node& n = require(key);
  const auto v = n.value_exact<int64_t>();
  if (!v) fail(key, std::string("expected an integer, found ") + typeName(n));
  if (*v < min || *v > max) {
    fail(key, "value " + std::to_string(*v) + " out of range [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
  }
  return static_cast<long>(*v);
}

long TomlReader::integerOr(std::string_view key, long fallback, long min, long max) {
  return has(key) || !strict_.empty() ? integer(key, min, max) : fallback;
}

bool TomlReader::boolean(std::string_view key) {
  const toml::node& n = require(key);
  const auto v = n.value_exact<bool>();
  if (!v) fail(key, std::string("expected a boolean, found ") + typeName(n));
  return *v;
}

bool TomlReader::booleanOr(std::string_view key, bool fallback) {
  return has(key) || !strict_.empty() ? boolean(key) : fallback;
}

std::string TomlReader::string(std::string_view key) {
  const toml::node& n = require(key);
  const auto v = n.value_exact<std::string>();
  if (!v) fail(key, std::string("expected a string, found ") + typeName(n));
  return *v;
}

std::string TomlReader::stringOr(std::string_view key, std::string fallback) {
  return has(key) || !strict_.empty() ? string(key) : std::move(fallback);
}

std::string TomlReader::choice(std::string_view key, const std::vector<std::string>& allowed) {
  std::string v = string(key);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  fail(key, "\"" + v + "\" is not one of " + list);
}

std::vector<double> TomlReader::numbers(std::string_view key, std::size_t count, Range range) {
  const toml::node& n = require(key);
  const toml::array* arr = n.as_array();
  if (!arr) fail(key, std::string("expected an array of ") + std::to_string(count) + " numbers, found " + typeName(n));
  if (arr->size() != count) {
    fail(key, "expected " + std::to_string(count) + " numbers, found " + std::to_string(arr->size()));
  }
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
    double v = 0.0;
    if (!asNumber((*arr)[i], v)) fail(where, std::string("expected a number, found ") + typeName((*arr)[i]));
    if (!std::isfinite(v)) fail(where, "must be finite");
    if (!range.contains(v)) {
      std::ostringstream s;
      s << "value " << v << " out of range " << range.describe();
      fail(where, s.str());
    }
    out[i] = v;
  }
  return out;
}

TomlReader TomlReader::table(std::string_view key) {
  const toml::node& n = require(key);
  const toml::table* t = n.as_table();
  if (!t) fail(key, std::string("expected a table, found ") + typeName(n));
  TomlReader sub(root_, *t, file_, path(key));
  sub.strict_ = strict_;
  return sub;
}

std::vector<TomlReader> TomlReader::tables(std::string_view key) {
  std::vector<TomlReader> out;
  const toml::node* n = find(key);
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables()) fail(key, "expected an array of tables ([[" + std::string(key) + "]])");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    out.emplace_back(root_, *(*arr)[i].as_table(), file_, path(key) + "[" + std::to_string(i) + "]");
    out.back().strict_ = strict_;
  }
  return out;
}

void TomlReader::finish() const {
  for (const auto& [k, v] : *table_) {
    if (!used_.contains(k.str())) fail(k.str(), "unknown key");
  }
}

}  // namespace isc
