#pragma once
// The command line of every isc executable, on CLI11 (docs/dependencies.md): --help
// prints the usage on stdout and exits 0, --version prints the project version and the
// git commit and exits 0, and a bad argument prints what is wrong and the usage on
// stderr and exits 2. The exit codes each tool adds are listed in its --help footer.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace isc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< the tool ran and failed (reason on stderr)
inline constexpr int kExitUsage = 2;    ///< bad arguments or a bad input file (what and where on stderr)

/// "NAME (isc VERSION, commit COMMIT)".
std::string versionLine(const std::string& tool);

/// An App named `tool` with --version. `footer` (exit codes, examples) ends the help.
void configure(CLI::App& app, const std::string& tool, const std::string& footer);

/// Parses argv into app. Returns the exit code when the tool must stop now (--help,
/// --version: 0; a parse error: 2, after printing it), std::nullopt to go on.
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv);
/// The same for arguments without the program name, printing to `out` and `err` (tests).
std::optional<int> parse(CLI::App& app, const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// CLI11 validators with messages in the tool's words.
CLI::Validator positive();           ///< a finite number > 0
CLI::Validator atLeast(long minimum);  ///< an integer >= minimum

}  // namespace isc::cli
