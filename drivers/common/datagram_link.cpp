#include "drivers/common/datagram_link.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace isc::drivers {

void countFrameError(datagram::FrameError e, LinkCounters& c) noexcept {
  switch (e) {
    case datagram::FrameError::kBadSize: ++c.badSize; break;
    case datagram::FrameError::kBadMagic: ++c.badMagic; break;
    case datagram::FrameError::kBadChecksum: ++c.badChecksum; break;
    case datagram::FrameError::kBadVersion: ++c.badVersion; break;
    case datagram::FrameError::kBadType: ++c.badType; break;
    case datagram::FrameError::kBadAuth: ++c.badAuth; break;
    case datagram::FrameError::kNone: break;
  }
}

void countVerdict(LinkAcceptor::Verdict v, LinkCounters& c) noexcept {
  switch (v) {
    case LinkAcceptor::Verdict::kAccept:
    case LinkAcceptor::Verdict::kAcceptFirst: break;
    case LinkAcceptor::Verdict::kAcceptResync: ++c.restarts; break;
    case LinkAcceptor::Verdict::kStale: ++c.stale; break;
    case LinkAcceptor::Verdict::kTooFarAhead: ++c.tooFarAhead; break;
    case LinkAcceptor::Verdict::kOtherSession: ++c.otherSession; break;
  }
}

std::uint32_t newSessionId() {
  std::uint32_t id = 0;
  while (id == 0) {
    if (::getrandom(&id, sizeof id, 0) != static_cast<ssize_t>(sizeof id)) {
      throw std::runtime_error(std::string("cannot draw a link session id: getrandom failed: ") + std::strerror(errno));
    }
  }
  if (sodium_init() < 0) throw std::runtime_error("libsodium could not be initialised");  // the MAC's implementation
  return id;
}

datagram::Key loadLinkKey(const std::string& path) {
  auto fail = [&](const std::string& why) { throw std::runtime_error("link key " + path + ": " + why); };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) fail(std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail("not a regular file");
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    fail("readable or writable by others than its owner (chmod 600)");
  }
  if (st.st_uid != ::geteuid()) {
    ::close(fd);
    fail("not owned by the user the firmware runs as (uid " + std::to_string(::geteuid()) + ")");
  }
  char text[130] = {};
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  datagram::Key key{};
  if (n == static_cast<ssize_t>(key.size())) {
    std::memcpy(key.data(), text, key.size());
    return key;
  }
  std::size_t length = n > 0 ? static_cast<std::size_t>(n) : 0;
  while (length > 0 && (text[length - 1] == '\n' || text[length - 1] == '\r')) --length;
  std::size_t decoded = 0;
  if (length != 2 * key.size() ||
      sodium_hex2bin(key.data(), key.size(), text, length, nullptr, &decoded, nullptr) != 0 || decoded != key.size()) {
    fail("must hold exactly 32 bytes, or 64 hex digits (e.g. from `head -c 32 /dev/urandom | xxd -p -c 64`)");
  }
  return key;
}

}  // namespace isc::drivers
