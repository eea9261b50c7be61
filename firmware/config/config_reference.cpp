#include "firmware/config/config_reference.hpp"

#include <sstream>

#include "firmware/config/declared_tables.hpp"

namespace isc {
namespace {

template <typename S>
std::string typeOf(const S& s, const Parameter<S>& p) {
  return std::visit(
      [&](auto m) -> std::string {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, double>) return "number";
        else if constexpr (std::is_same_v<T, int>) return "integer";
        else if constexpr (std::is_same_v<T, bool>) return "boolean";
        else if constexpr (std::is_same_v<T, std::string>) return "string";
        else return std::to_string(T::RowsAtCompileTime) + " numbers";
      },
      p.member);
}

/// The default as the file would write it (the member's initialiser, in file units).
template <typename S>
std::string defaultOf(const S& s, const Parameter<S>& p) {
  std::ostringstream out;
  std::visit(
      [&](auto m) {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, bool>) {
          out << ((s.*m) ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          out << "\"" << s.*m << "\"";
        } else if constexpr (std::is_same_v<T, double>) {
          out << (s.*m) / p.scale;
        } else if constexpr (std::is_same_v<T, int>) {
          out << s.*m;
        } else {
          out << "[";
          for (int i = 0; i < T::RowsAtCompileTime; ++i) out << (i ? ", " : "") << (s.*m)[i] / p.scale;
          out << "]";
        }
      },
      p.member);
  return out.str();
}

}  // namespace

std::string configurationReference() {
  // The defaults are the structs' initialisers: a SystemConfig nobody has read into.
  SystemConfig defaults;
  std::ostringstream out;
  out << "| table | key | type | unit | range | default | meaning |\n|---|---|---|---|---|---|---|\n";
  forEachDeclaredTable(defaults, [&](std::string_view table, const auto& s, auto list) {
    for (const auto& p : list) {
      const std::string type = typeOf(s, p);
      const bool ranged = type != "boolean" && type != "string";
      out << "| `[" << table << "]` | `" << p.key << "` | " << type << " | " << p.unit << " | "
          << (ranged ? p.range.describe() : "") << " | " << defaultOf(s, p) << " | " << p.doc << " |\n";
    }
  });
  return out.str();
}

}  // namespace isc
