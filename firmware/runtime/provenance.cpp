#include "firmware/runtime/provenance.hpp"

#include <sodium.h>

#include <ctime>
#include <stdexcept>

#include "firmware/runtime/build_info.hpp"
#include "firmware/runtime/cpu_level.hpp"

namespace isc {

std::string sha256Hex(std::string_view bytes) {
  if (sodium_init() < 0) throw std::runtime_error("libsodium could not be initialised");
  unsigned char digest[crypto_hash_sha256_BYTES];
  crypto_hash_sha256(digest, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  char hex[2 * crypto_hash_sha256_BYTES + 1];
  sodium_bin2hex(hex, sizeof hex, digest, sizeof digest);
  return hex;
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

Provenance makeProvenance(std::string_view systemConfigText, std::string_view scenarioText) {
  Provenance p;
  p.iscVersion = iscVersion();
  p.gitCommit = gitCommit();
  p.cpuLevel = isc::cpuLevel();
  p.systemConfigSha256 = sha256Hex(systemConfigText);
  if (!scenarioText.empty()) p.scenarioSha256 = sha256Hex(scenarioText);
  p.startedUtc = utcNow();
  return p;
}

}  // namespace isc
