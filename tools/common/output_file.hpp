#pragma once
// Files the tools write (telemetry, summaries, black boxes), with every write checked:
// a full disk, a missing directory or a read-only file system is an error that names the
// file and the reason (strerror), never a silently truncated output. Not real-time.
#include <cstdio>
#include <string>
#include <string_view>

namespace isc::tools {

/// mkdir -p: creates every missing level of `path` (mode 0755). Throws
/// std::runtime_error naming the level that could not be created and why.
void makeDirectories(const std::string& path);

class OutputFile {
 public:
  /// Opens `path` for writing ("w": truncate, "a": append; "-" is stdout). Throws
  /// std::runtime_error naming the path and the reason.
  OutputFile(std::string path, const char* mode = "w");
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Writes bytes; false (and error() set) once any write failed.
  bool write(std::string_view bytes) noexcept;
  /// Flushes to the kernel; false on failure (e.g. ENOSPC surfaces here for buffered writes).
  bool flush() noexcept;
  /// Flushes and closes; false when anything failed. Safe to call twice.
  bool close() noexcept;

  bool ok() const noexcept { return error_.empty(); }
  /// "PATH: REASON" of the first failure, empty while every write succeeded.
  const std::string& error() const noexcept { return error_; }
  const std::string& path() const noexcept { return path_; }
  std::FILE* stream() noexcept { return file_; }

 private:
  void fail(const char* what) noexcept;

  std::string path_;
  std::FILE* file_ = nullptr;
  bool owned_ = true;
  std::string error_;
};

/// Writes the whole `text` to `path`, throwing std::runtime_error("PATH: REASON") on failure.
void writeWholeFile(const std::string& path, std::string_view text);

}  // namespace isc::tools
