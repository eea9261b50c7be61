#pragma once
// Explicit little-endian encoding of wire fields, byte by byte: correct on any host
// byte order and alignment, no type-punning casts.
#include <bit>
#include <cstddef>
#include <cstdint>

namespace isc::drivers::le {

/// Sequential writer over a caller-owned buffer; the caller sizes the buffer from the
/// wire struct's sizeof, so no bound check per field is needed (checked by tests).
class Writer {
 public:
  explicit Writer(std::uint8_t* out) noexcept : p_(out) {}
  void u8(std::uint8_t v) noexcept { p_[n_++] = v; }
  void u16(std::uint16_t v) noexcept {
    u8(static_cast<std::uint8_t>(v));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) noexcept {
    u16(static_cast<std::uint16_t>(v));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  void u64(std::uint64_t v) noexcept {
    u32(static_cast<std::uint32_t>(v));
    u32(static_cast<std::uint32_t>(v >> 32));
  }
  void i32(std::int32_t v) noexcept { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v) noexcept { u64(std::bit_cast<std::uint64_t>(v)); }
  void zeros(std::size_t count) noexcept {
    for (std::size_t i = 0; i < count; ++i) u8(0);
  }
  std::size_t size() const noexcept { return n_; }

 private:
  std::uint8_t* p_;
  std::size_t n_ = 0;
};

class Reader {
 public:
  explicit Reader(const std::uint8_t* in) noexcept : p_(in) {}
  std::uint8_t u8() noexcept { return p_[n_++]; }
  std::uint16_t u16() noexcept {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (static_cast<std::uint16_t>(u8()) << 8));
  }
  std::uint32_t u32() noexcept {
    const std::uint32_t lo = u16();
    return lo | (static_cast<std::uint32_t>(u16()) << 16);
  }
  std::uint64_t u64() noexcept {
    const std::uint64_t lo = u32();
    return lo | (static_cast<std::uint64_t>(u32()) << 32);
  }
  std::int32_t i32() noexcept { return static_cast<std::int32_t>(u32()); }
  double f64() noexcept { return std::bit_cast<double>(u64()); }
  void skip(std::size_t count) noexcept { n_ += count; }
  std::size_t size() const noexcept { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_ = 0;
};

}  // namespace isc::drivers::le
