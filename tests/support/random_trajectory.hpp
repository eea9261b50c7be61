#pragma once
// Seeded random control polygons for the trajectory tests.
#include <array>
#include <random>
#include <span>

#include "control/math/so3.hpp"
#include "control/trajectory/trajectory.hpp"

namespace isc::test {

inline Vec3 randomVector(std::mt19937_64& rng, double halfWidth) {
  std::uniform_real_distribution<double> d(-halfWidth, halfWidth);
  return {d(rng), d(rng), d(rng)};
}

inline Quat randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> d(0.0, 1.0);
  Quat q(d(rng), d(rng), d(rng), d(rng));
  q.normalize();
  return q;
}

/// Positions in a 1 m cube; orientations a random walk whose steps stay below maxStep (rad),
/// well inside the log's branch cut at pi.
struct ControlPolygon {
  int count = 0;
  std::array<Vec3, kMaxControlPoints> x;
  std::array<Quat, kMaxControlPoints> p;

  std::span<const Vec3> positions() const { return {x.data(), static_cast<std::size_t>(count)}; }
  std::span<const Quat> orientations() const { return {p.data(), static_cast<std::size_t>(count)}; }
};

inline ControlPolygon randomPolygon(std::mt19937_64& rng, int count, double maxStep = 1.2) {
  ControlPolygon c;
  c.count = count;
  c.p[0] = randomRotation(rng);
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    c.x[i] = randomVector(rng, 0.5);
    if (i > 0) {
      Vec3 step = randomVector(rng, 1.0);
      if (step.norm() > 1.0) step.normalize();
      Quat q = c.p[i - 1] * so3Exp(maxStep * step);
      // Random signs: the spline must make the hemispheres consistent itself.
      if (std::uniform_int_distribution<int>(0, 1)(rng) == 1) q.coeffs() = -q.coeffs();
      c.p[i] = q;
    }
  }
  return c;
}

inline Trajectory randomTrajectory(std::mt19937_64& rng, int count, double maxStep = 1.2) {
  const ControlPolygon c = randomPolygon(rng, count, maxStep);
  Trajectory t(count);
  t.setControlPoints(c.positions(), c.orientations());
  return t;
}

/// Rotation (rad, world frame) that takes b to a: log(a b⁻¹).
inline Vec3 rotationBetween(const Quat& a, const Quat& b) {
  return so3Log(a * b.conjugate());
}

}  // namespace isc::test
