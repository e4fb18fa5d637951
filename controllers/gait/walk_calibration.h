// The stride calibration of the servo walk (WalkingControllerConfig::command_scale).
#pragma once

#include <Eigen/Core>

namespace bunnysim {

/// The factors (vx, vy, wz) on the command that put the servo walk with the IMU balance on
/// onto its command: measured on seed 1 with 20 s runs, forward, backward, sideways and turning
/// land within 3 % of the command (docs/gait.md, "Stride calibration"). Without the IMU balance
/// the gait overshoots differently (+18 % forward, +7 % / −4 % in the turns) and these do not
/// fit it.
inline const Eigen::Vector3d kImuWalkCommandScale{0.813, 0.8772, 0.834};

}  // namespace bunnysim
