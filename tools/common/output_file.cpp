#include "tools/common/output_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace isc::tools {

void makeDirectories(const std::string& path) {
  if (path.empty()) throw std::runtime_error("cannot create a directory with an empty name");
  std::string level;
  std::size_t from = 0;
  while (from <= path.size()) {
    const std::size_t slash = path.find('/', from);
    const std::size_t end = slash == std::string::npos ? path.size() : slash;
    level = path.substr(0, end);
    from = end + 1;
    if (level.empty()) continue;  // the root of an absolute path
    struct stat st {};
    if (::stat(level.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) throw std::runtime_error(level + ": exists and is not a directory");
      continue;
    }
    if (::mkdir(level.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error(level + ": cannot create the directory: " + std::strerror(errno));
    }
  }
}

OutputFile::OutputFile(std::string path, const char* mode) : path_(std::move(path)) {
  if (path_ == "-") {
    file_ = stdout;
    owned_ = false;
    return;
  }
  file_ = std::fopen(path_.c_str(), mode);
  if (file_ == nullptr) throw std::runtime_error(path_ + ": cannot open for writing: " + std::strerror(errno));
}

OutputFile::~OutputFile() { close(); }

void OutputFile::fail(const char* what) noexcept {
  if (error_.empty()) error_ = path_ + ": " + what + ": " + std::strerror(errno);
}

bool OutputFile::write(std::string_view bytes) noexcept {
  if (file_ == nullptr || !ok()) return false;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("write failed");
  return ok();
}

bool OutputFile::flush() noexcept {
  if (file_ == nullptr) return ok();
  if (std::fflush(file_) != 0) fail("write failed");
  return ok();
}

bool OutputFile::close() noexcept {
  if (file_ == nullptr) return ok();
  flush();
  if (owned_ && std::fclose(file_) != 0) fail("close failed");
  file_ = nullptr;
  return ok();
}

void writeWholeFile(const std::string& path, std::string_view text) {
  OutputFile f(path);
  f.write(text);
  if (!f.close()) throw std::runtime_error(f.error());
}

}  // namespace isc::tools
