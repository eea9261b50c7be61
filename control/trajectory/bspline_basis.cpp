#include "control/trajectory/bspline_basis.hpp"

#include <algorithm>
#include <cmath>

namespace isc {

namespace {

constexpr int p = kSplineDegree;

double clampUnit(double u) noexcept {
  // NaN maps to 0: a defined point of the curve rather than NaN poses downstream.
  if (!(u > 0.0)) return 0.0;
  return u < 1.0 ? u : 1.0;
}

}  // namespace

ClampedUniformKnots::ClampedUniformKnots(int controlPointCount) noexcept
    : n_(std::clamp(controlPointCount, kMinControlPoints, kMaxControlPoints) - 1) {
  for (int i = 0; i <= n_ + p + 1; ++i) {
    const int k = std::clamp(i - p, 0, n_ - 2);
    // Division, not multiplication by 1/(n-2): k/(n-2) is then correctly rounded and the end
    // knots are exactly 0 and 1.
    u_[static_cast<std::size_t>(i)] = static_cast<double>(k) / static_cast<double>(n_ - 2);
  }
  for (int span = p; span <= n_; ++span) {
    SpanReciprocals& inv = reciprocals_[static_cast<std::size_t>(span)];
    for (int d = 1; d <= p; ++d) {
      for (int r = 0; r < d; ++r) {
        // >= u_{j+1} - u_j > 0: every span j in [3, n] is non-empty.
        inv[static_cast<std::size_t>(d * (d - 1) / 2 + r)] = 1.0 / (knot(span + r + 1) - knot(span + 1 - d + r));
      }
    }
  }
}

double ClampedUniformKnots::knot(int i) const noexcept {
  return u_[static_cast<std::size_t>(std::clamp(i, 0, n_ + p + 1))];
}

int ClampedUniformKnots::findSpan(double u) const noexcept {
  if (!(u > 0.0)) return p;
  if (u >= 1.0) return n_;
  const int spans = n_ - 2;
  int j = p + static_cast<int>(u * static_cast<double>(spans));
  j = std::clamp(j, p, n_);
  // The product may round across a knot; one comparison with knot() settles it.
  if (u < knot(j)) {
    --j;
  } else if (j < n_ && u >= knot(j + 1)) {
    ++j;
  }
  return j;
}

SplineBasis basisValues(const ClampedUniformKnots& knots, double u) noexcept {
  u = clampUnit(u);
  SplineBasis b;
  b.span = knots.findSpan(u);
  const int i = b.span;
  const ClampedUniformKnots::SpanReciprocals& inv = knots.reciprocals(i);
  std::array<double, p + 1> left{};
  std::array<double, p + 1> right{};
  b.value[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots.knot(i + 1 - j);
    right[j] = knots.knot(i + j) - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      // inv = 1 / (right[r + 1] + left[j - r]), tabulated per span.
      const double temp = b.value[r] * inv[static_cast<std::size_t>(j * (j - 1) / 2 + r)];
      b.value[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    b.value[j] = saved;
  }
  return b;
}

SplineBasis basisDerivatives(const ClampedUniformKnots& knots, double u) noexcept {
  constexpr int nd = 2;  // derivatives up to d²/du²
  u = clampUnit(u);
  SplineBasis out;
  out.span = knots.findSpan(u);
  const int i = out.span;

  // ndu: basis functions (upper triangle) and knot differences (lower triangle).
  std::array<std::array<double, p + 1>, p + 1> ndu{};
  std::array<double, p + 1> left{};
  std::array<double, p + 1> right{};
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots.knot(i + 1 - j);
    right[j] = knots.knot(i + j) - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }

  std::array<std::array<double, p + 1>, nd + 1> ders{};
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];

  std::array<std::array<double, p + 1>, 2> a{};
  for (int r = 0; r <= p; ++r) {
    int s1 = 0;
    int s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= nd; ++k) {
      double d = 0.0;
      const int rk = r - k;
      const int pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= nd; ++k) {
    for (int j = 0; j <= p; ++j) ders[k][j] *= factor;
    factor *= static_cast<double>(p - k);
  }
  out.value = ders[0];
  out.first = ders[1];
  out.second = ders[2];
  return out;
}

SplineBasis cumulativeBasis(const SplineBasis& basis) noexcept {
  SplineBasis c;
  c.span = basis.span;
  c.value[0] = 1.0;
  for (int k = p; k >= 1; --k) {
    const double nextValue = k < p ? c.value[k + 1] : 0.0;
    const double nextFirst = k < p ? c.first[k + 1] : 0.0;
    const double nextSecond = k < p ? c.second[k + 1] : 0.0;
    c.value[k] = basis.value[k] + nextValue;
    c.first[k] = basis.first[k] + nextFirst;
    c.second[k] = basis.second[k] + nextSecond;
  }
  return c;
}

}  // namespace isc
