#pragma once
// Four doubles as one value (the vector extension GCC and clang share): the lanes of the
// hot kernels, written once as templates on T = double or Double4. Arithmetic works lane
// by lane, a comparison gives a lane mask, ?: selects per lane, and `T{} + v` broadcasts
// v. With AVX a Double4 is one register; on a lower ISA level (-DISC_CPU=x86-64) the
// compiler splits it in halves, with the same results lane for lane. This file is the only
// place that knows the instruction set (docs/timing.md, "CPU level").
#include <cmath>

namespace isc::simd {

using Double4 = double __attribute__((vector_size(32)));
using Mask4 = long long __attribute__((vector_size(32)));

/// Adding 1.5·2^52 rounds to the nearest integer (default rounding mode) and leaves that
/// integer in the low mantissa bits: no libm call, no conversion to an integer type.
inline constexpr double kRoundMagic = 6755399441055744.0;

[[gnu::always_inline]] inline double absOf(double v) noexcept { return std::fabs(v); }
[[gnu::always_inline]] inline double copySign(double r, double y) noexcept { return std::copysign(r, y); }
[[gnu::always_inline]] inline double sqrtOf(double v) noexcept { return std::sqrt(v); }

[[gnu::always_inline]] inline Double4 absOf(Double4 v) noexcept {
  const Mask4 signBit = Mask4{} + static_cast<long long>(0x8000000000000000ULL);
  return reinterpret_cast<Double4>(reinterpret_cast<Mask4>(v) & ~signBit);
}
[[gnu::always_inline]] inline Double4 copySign(Double4 r, Double4 y) noexcept {
  const Mask4 signBit = Mask4{} + static_cast<long long>(0x8000000000000000ULL);
  return reinterpret_cast<Double4>((reinterpret_cast<Mask4>(r) & ~signBit) | (reinterpret_cast<Mask4>(y) & signBit));
}
[[gnu::always_inline]] inline Double4 sqrtOf(Double4 v) noexcept {
#if defined(__AVX__)
  return __builtin_ia32_sqrtpd256(v);
#else
  return Double4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

/// x rounded to the nearest integer (ties to even), for |x| < 2^51; T is double or Double4.
template <typename T>
[[gnu::always_inline]] inline T roundToInteger(T x) noexcept {
  return (x + kRoundMagic) - kRoundMagic;
}

}  // namespace isc::simd
