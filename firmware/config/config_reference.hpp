#pragma once
// The reference of every declared parameter as a Markdown table (docs/configuration.md's
// generated part; `isc-firmware --config-reference` prints it).
#include <string>

namespace isc {

std::string configurationReference();

}  // namespace isc
