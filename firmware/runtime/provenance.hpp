#pragma once
// Where a run came from: the build (version, commit, CPU level), the inputs (SHA-256 of the system
// config and of the scenario, as the bytes read) and when it started (UTC). isc-firmware
// prints it at start; isc-sim writes it into summary.json. Start-up only (allocates).
#include <string>
#include <string_view>

namespace isc {

struct Provenance {
  std::string iscVersion;
  std::string gitCommit;
  std::string cpuLevel;            ///< the ISA level the build is for (-DISC_CPU; "" the compiler's default)
  std::string systemConfigSha256;  ///< of the system config's text (the embedded one when none was given)
  std::string scenarioSha256;      ///< of the scenario's text (empty when there is none)
  std::string startedUtc;          ///< ISO 8601, e.g. 2026-12-18T01:02:03Z
};

/// SHA-256 of `bytes` as 64 lower-case hex digits (libsodium).
std::string sha256Hex(std::string_view bytes);

/// The wall clock now, ISO 8601 UTC to the second.
std::string utcNow();

/// Version and commit of this build, the hashes of the given texts, the time now.
Provenance makeProvenance(std::string_view systemConfigText, std::string_view scenarioText);

}  // namespace isc
