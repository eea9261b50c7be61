#pragma once
// sin and cos together (and atan2), inline and branch-free, without a libm call: forward
// kinematics needs six pairs per call and the IK six atan2 per solve, and glibc's are calls
// with data-dependent paths (docs/timing.md, "Kernels"). Accuracy: within 1 ulp of the
// correctly rounded result for |x| < 1e6 (tested against std::sin and std::cos); larger or
// non-finite arguments fall back to libm.
#include <bit>
#include <cmath>
#include <cstdint>

#include "control/math/simd.hpp"

namespace isc {

struct SinCos {
  double s;
  double c;
};

namespace detail {

// Minimax kernels on [-pi/4, pi/4] (the classic fdlibm coefficients).
inline constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                        kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                        kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
inline constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                        kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                        kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
// pi/2 in three parts (Cody–Waite): r = x - k pi/2 stays exact for |k| < 2^20.
inline constexpr double kPio2Hi = 1.57079632673412561417e+00;
inline constexpr double kPio2Mid = 6.07710050630396597660e-11;
inline constexpr double kPio2Lo = 2.02226624879595063154e-21;
inline constexpr double kTwoOverPi = 6.36619772367581382433e-01;
inline constexpr double kLargest = 1.0e6;
// atan kernel on [-7/16, 7/16] (fdlibm's minimax coefficients) and the split values
// of atan(1/2), atan(1), pi/2 and pi (high part + the rounding error of it).
inline constexpr double kT0 = 3.33333333333329318027e-01, kT1 = -1.99999999998764832476e-01,
                        kT2 = 1.42857142725034663711e-01, kT3 = -1.11111104054623557880e-01,
                        kT4 = 9.09088713343650656196e-02, kT5 = -7.69187620504482999495e-02,
                        kT6 = 6.66107313738753120669e-02, kT7 = -5.83357013379057348645e-02,
                        kT8 = 4.97687799461593236017e-02, kT9 = -3.65315727442169155270e-02,
                        kT10 = 1.62858201153657823623e-02;
inline constexpr double kAtanHalfHi = 4.63647609000806093515e-01, kAtanHalfLo = 2.26987774529616870924e-17;
inline constexpr double kAtanOneHi = 7.85398163397448278999e-01, kAtanOneLo = 3.06161699786838301793e-17;
inline constexpr double kPio2Hi2 = 1.57079632679489655800e+00, kPio2Lo2 = 6.12323399573676603587e-17;
inline constexpr double kPiHi = 3.1415926535897931160e+00, kPiLo = 1.2246467991473531772e-16;

}  // namespace detail

/// sin and cos of n angles at once; written as one straight loop without branches or
/// table lookups so that the compiler vectorises it.
template <int N>
inline void fastSinCos(const double* __restrict x, double* __restrict sinOut, double* __restrict cosOut) noexcept {
  using namespace detail;
  bool inRange = true;
  for (int i = 0; i < N; ++i) inRange &= std::fabs(x[i]) < kLargest;  // false for NaN too
  if (!inRange) [[unlikely]] {
    for (int i = 0; i < N; ++i) {
      sinOut[i] = std::sin(x[i]);
      cosOut[i] = std::cos(x[i]);
    }
    return;
  }
  for (int i = 0; i < N; ++i) {
    const double t = x[i] * kTwoOverPi + simd::kRoundMagic;
    const std::uint64_t n = std::bit_cast<std::uint64_t>(t);  // low bits hold k mod 4 (simd::kRoundMagic)
    const double k = t - simd::kRoundMagic;
    const double r = ((x[i] - k * kPio2Hi) - k * kPio2Mid) - k * kPio2Lo;
    const double z = r * r;
    // Estrin's scheme: the same polynomials as Horner's, with half the dependency depth
    // (FK's latency is mostly this).
    const double z2 = z * z;
    const double z4 = z2 * z2;
    const double ps = (kS1 + kS2 * z) + z2 * (kS3 + kS4 * z) + z4 * (kS5 + kS6 * z);
    const double s = r + (r * z) * ps;
    const double hz = 0.5 * z;
    const double w = 1.0 - hz;
    // (1 - w) - hz recovers the rounding error of 1 - z/2 (fdlibm's trick).
    const double pc = (kC1 + kC2 * z) + z2 * (kC3 + kC4 * z) + z4 * (kC5 + kC6 * z);
    const double c = w + (((1.0 - w) - hz) + z2 * pc);
    // Quadrant: odd k swaps sin and cos; the sign bits flip by k mod 4.
    const bool swap = (n & 1u) != 0;
    const std::uint64_t sinFlip = (n & 2u) << 62;
    const std::uint64_t cosFlip = ((n + 1u) & 2u) << 62;
    sinOut[i] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(swap ? c : s) ^ sinFlip);
    cosOut[i] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(swap ? s : c) ^ cosFlip);
  }
}

namespace detail {

/// The atan2 kernel, once for both forms: T is double or simd::Double4.
template <typename T>
[[gnu::always_inline]] inline T atan2Kernel(T y, T x) noexcept {
  using simd::absOf;
  using simd::copySign;
  const T ax = absOf(x);
  const T ay = absOf(y);
  const T big = ax > ay ? ax : ay;
  const T small = ax > ay ? ay : ax;
  // No division under a condition: small = 0 whenever big = 0; a NaN stays a NaN.
  const T a = small / (big == 0.0 ? T{} + 1.0 : big);
  // atan(a) = atan(c) + atan((a - c) / (1 + c a)) with c in {0, 1/2, 1} chosen so that
  // the reduced argument stays within [-0.29, 0.44], where the kernel is accurate.
  const auto useOne = a >= 0.6875;
  const auto useHalf = a >= 0.4375;
  const T c = useOne ? T{} + 1.0 : (useHalf ? T{} + 0.5 : T{});
  const T hi = useOne ? T{} + kAtanOneHi : (useHalf ? T{} + kAtanHalfHi : T{});
  const T lo = useOne ? T{} + kAtanOneLo : (useHalf ? T{} + kAtanHalfLo : T{});
  const T t = (a - c) / (1.0 + c * a);
  const T z = t * t;
  const T w = z * z;
  // Odd and even halves of the kernel's polynomial in z, as fdlibm splits them.
  const T s1 = z * (kT0 + w * (kT2 + w * (kT4 + w * (kT6 + w * (kT8 + w * kT10)))));
  const T s2 = w * (kT1 + w * (kT3 + w * (kT5 + w * (kT7 + w * kT9))));
  T r = hi - ((t * (s1 + s2) - lo) - t);
  r = ay > ax ? kPio2Hi2 - (r - kPio2Lo2) : r;
  r = x < 0.0 ? kPiHi - (r - kPiLo) : r;
  return copySign(r, y);
}

}  // namespace detail

/// atan2(y, x) in [-pi, pi], inline, without a libm call. Within 2 ulp of libm for finite
/// arguments (tested); atan2(±0, ±0) is ±0 whatever the sign of x's zero; a NaN gives NaN,
/// and infinities are not given libm's limits (the IK checks its inputs before). The
/// batched form below is the one for hot paths: in lanes the kernel's selects are selects,
/// where as scalar code they become branches, mispredicted on arbitrary angles.
[[gnu::always_inline]] inline double fastAtan2(double y, double x) noexcept { return detail::atan2Kernel(y, x); }

/// atan2 of n pairs at once (the IK's six angles of one branch are independent once its
/// sines and cosines are known), four lanes at a time.
template <int N>
inline void fastAtan2(const double* __restrict y, const double* __restrict x, double* __restrict out) noexcept {
  using simd::Double4;
  for (int i = 0; i < N; i += 4) {
    Double4 yv{0.0, 0.0, 0.0, 0.0};
    Double4 xv{1.0, 1.0, 1.0, 1.0};
    for (int k = 0; k < 4 && i + k < N; ++k) {
      yv[k] = y[i + k];
      xv[k] = x[i + k];
    }
    const Double4 r = detail::atan2Kernel(yv, xv);
    for (int k = 0; k < 4 && i + k < N; ++k) out[i + k] = r[k];
  }
}

inline SinCos fastSinCos(double x) noexcept {
  SinCos out{};
  fastSinCos<1>(&x, &out.s, &out.c);
  return out;
}

}  // namespace isc
