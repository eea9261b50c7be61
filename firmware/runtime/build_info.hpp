#pragma once
// What the binaries were built from (generated at build time by cmake/IscBuildInfo.cmake):
// printed by every tool's --version and by isc-firmware at start, and written into
// summary.json, so a figure can be traced to the code that produced it.
namespace isc {

/// The project version (CMakeLists.txt's project(VERSION)).
const char* iscVersion() noexcept;
/// The git commit (40 hex digits, "-dirty" when tracked files had uncommitted changes),
/// or "unknown" when built outside a git checkout.
const char* gitCommit() noexcept;

}  // namespace isc
