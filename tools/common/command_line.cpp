#include "tools/common/command_line.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "firmware/runtime/build_info.hpp"
#include "firmware/runtime/cpu_level.hpp"

namespace isc::cli {

std::string versionLine(const std::string& tool) {
  const std::string level = cpuLevel();
  return tool + " (isc " + iscVersion() + ", commit " + gitCommit() + (level.empty() ? "" : ", for " + level) + ")";
}

void configure(CLI::App& app, const std::string& tool, const std::string& footer) {
  app.name(tool);
  app.set_version_flag("--version", versionLine(tool), "Print the isc version and git commit, and exit");
  app.footer(footer);
  // Exit codes and the usage are this project's; CLI11's own formatting is kept.
  app.get_formatter()->column_width(28);
}

std::optional<int> parse(CLI::App& app, const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    err << app.get_name() << ": " << e.what() << "\n\n" << app.help();
    return kExitUsage;
  }
  return std::nullopt;
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  return parse(app, std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}

CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || *end != '\0' || !std::isfinite(v) || !(v > 0.0)) {
          return "must be a positive number, got '" + value + "'";
        }
        return {};
      },
      "NUMBER>0");
}

CLI::Validator atLeast(long minimum) {
  return CLI::Validator(
      [minimum](std::string& value) -> std::string {
        char* end = nullptr;
        const long v = std::strtol(value.c_str(), &end, 10);
        if (value.empty() || *end != '\0' || v < minimum) {
          return "must be an integer >= " + std::to_string(minimum) + ", got '" + value + "'";
        }
        return {};
      },
      "INT>=" + std::to_string(minimum));
}

}  // namespace isc::cli
