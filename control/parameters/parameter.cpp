#include "control/parameters/parameter.hpp"

#include <sstream>

namespace isc {

std::string Interval::describe() const {
  std::ostringstream s;
  s << (minOpen ? "(" : "[") << min << ", " << max << (maxOpen ? ")" : "]");
  return s.str();
}

std::string outOfRange(std::string_view key, int i, const Interval& range, std::string_view unit) {
  std::ostringstream s;
  s << key;
  if (i >= 0) s << "[" << i << "]";
  s << ": must be in " << range.describe();
  if (!unit.empty()) s << " " << unit;
  return s.str();
}

}  // namespace isc
