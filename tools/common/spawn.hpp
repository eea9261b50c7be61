#pragma once
// Starting a helper program (the plotter) with an argument vector: no shell, so nothing
// in a path or a file name is ever interpreted (a quote, a space, `$(…)` are just bytes).
#include <string>
#include <vector>

namespace isc::tools {

/// Runs argv[0] (a path, not searched in PATH) with argv and waits. Returns its exit
/// status (0 success); throws std::runtime_error when it cannot be started or was killed
/// by a signal, naming the program.
int runProgram(const std::vector<std::string>& argv);

/// The directory of the running executable (/proc/self/exe), empty if unknown.
std::string executableDirectory();

/// The first of `candidates` that is a readable file, or empty.
std::string firstReadable(const std::vector<std::string>& candidates);

}  // namespace isc::tools
