#include "drivers/can/candump_recorder.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace isc::drivers {

namespace {
constexpr char kHex[] = "0123456789ABCDEF";

struct Line {
  std::array<char, 128> text{};
  std::size_t size = 0;
  void put(char c) noexcept { text[size++] = c; }
  void putDecimal(std::uint64_t v, int minDigits) noexcept {
    std::array<char, 20> d{};
    int n = 0;
    do {
      d[static_cast<std::size_t>(n++)] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 || n < minDigits);
    while (n > 0) put(d[static_cast<std::size_t>(--n)]);
  }
  void putHex(std::uint32_t v, int digits) noexcept {
    for (int i = digits - 1; i >= 0; --i) put(kHex[(v >> (4 * i)) & 0xFu]);
  }
};
}  // namespace

CandumpRecorder::CandumpRecorder(std::size_t capacityBytes, std::string interfaceName)
    : buffer_(capacityBytes), interface_(std::move(interfaceName)) {
  if (interface_.empty() || interface_.size() > 16) throw std::invalid_argument("CandumpRecorder: bad interface name");
}

void CandumpRecorder::record(double timestamp, const CanFrame& frame) noexcept {
  Line l;
  const double t = std::isfinite(timestamp) && timestamp > 0.0 ? timestamp : 0.0;
  auto micros = static_cast<std::uint64_t>(std::llround(t * 1e6));
  l.put('(');
  l.putDecimal(micros / 1000000u, 1);
  l.put('.');
  l.putDecimal(micros % 1000000u, 6);
  l.put(')');
  l.put(' ');
  for (const char c : interface_) l.put(c);
  l.put(' ');
  if (frame.extended) {
    l.putHex(frame.id & 0x1FFFFFFFu, 8);
  } else {
    l.putHex(frame.id & 0x7FFu, 3);
  }
  l.put('#');
  const std::uint8_t dlc = frame.dlc > 8 ? 8 : frame.dlc;
  for (std::size_t i = 0; i < dlc; ++i) {
    l.putHex(frame.data[i], 2);
  }
  l.put('\n');
  if (used_ + l.size > buffer_.size()) {
    ++dropped_;
    return;
  }
  std::memcpy(buffer_.data() + used_, l.text.data(), l.size);
  used_ += l.size;
}

bool CandumpRecorder::flush(std::FILE* out) noexcept {
  const bool ok = used_ == 0 || std::fwrite(buffer_.data(), 1, used_, out) == used_;
  used_ = 0;
  return ok;
}

}  // namespace isc::drivers
