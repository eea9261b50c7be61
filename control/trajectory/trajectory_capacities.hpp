#pragma once
// Compile-time capacities of the trajectory layer (STYLE.md, habit 6): the runtime
// counts are checked against these by TrajectoryParameters::validate() at start-up.

namespace isc {

/// Degree of both curves, eq. (1) and (2): cubic, so that γ is C² and η is C¹.
inline constexpr int kSplineDegree = 3;
/// Control points that act on one span (degree + 1): j-3..j.
inline constexpr int kActivePoints = kSplineDegree + 1;
/// Largest n + 1 (number of control points x_i, p_i).
inline constexpr int kMaxControlPoints = 16;
/// Smallest n + 1: one span needs degree + 1 control points.
inline constexpr int kMinControlPoints = kActivePoints;
/// Largest number S of samples of u along the remaining trajectory per tick.
inline constexpr int kMaxSamples = 64;

}  // namespace isc
