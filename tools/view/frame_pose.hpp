#pragma once
// What the 3D view and the image panel draw for one telemetry row, computed here with the
// real Viper model (tools/common/cell_pose.hpp) so the page never needs a second FK:
// both arms' link points, the gripper and camera frames, every collision shape's frame,
// the object (the simulated truth, or estimated from the row), the cue vector at the
// gripper, gripper and object in the image, and the planned trajectory at that time when
// the run has one (isc-sim's scene.csv). Not real-time.
#include <cstddef>

#include "tools/view/run_table.hpp"
#include "tools/view/view_geometry.hpp"

namespace isc::view {

/// Length of the drawn cue per newton (m/N): 4 N, a strong cue here, is 16 cm at the gripper.
inline constexpr double kCueArrowMetresPerNewton = 0.04;

/// The pose of row `row` of `rows`; `plan` (may be empty) holds the 10 Hz planned trajectory.
Json framePose(const ViewGeometry& geometry, const RunTable& rows, std::size_t row, const RunTable& plan);

}  // namespace isc::view
