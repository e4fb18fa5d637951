// What the robot's software knows of its eyes from its own description (models/bunny.urdf):
// how each eye's pan and tilt servos turn its camera, and where both cameras are in the head,
// for any eye angles. Used by the vergence loop (to turn an image disparity into a servo
// command) and by the distance-from-vergence estimate.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>

#include "sim/model/robot_model.h"

namespace bunnysim {

/// One eye: its two joints, their servo mappings and PWM channels, and its camera.
struct EyeJoints {
  std::array<int, 2> joint = {-1, -1};        ///< pan, tilt (RobotModel::joints() indices)
  std::array<int, 2> movable = {-1, -1};      ///< their movable_joints() indices
  std::array<int, 2> pwm_channel = {-1, -1};  ///< FPGA PWM channels
  std::array<int, 2> direction = {1, 1};      ///< servo direction (ActuatorSpec)
  std::array<double, 2> zero_offset_rad = {0.0, 0.0};
  /// The image motion a small turn of each joint gives, at the zero pose: a turn δ moves the
  /// optical axis by δ·(a × ẑ) in the camera frame, so a target seen at normalised image
  /// offset (u, v) is centred by δ_pan = u / pan_gain_x (pan), δ_tilt = v / tilt_gain_y (tilt).
  double pan_gain_x = 0.0;   ///< (a_pan × ẑ)·x̂
  double tilt_gain_y = 0.0;  ///< (a_tilt × ẑ)·ŷ
  double focal_px = 0.0;     ///< full-resolution focal length of its camera
  int camera = -1;           ///< RobotModel::sensors() index
};

/// The robot's two eyes as its software sees them.
class EyeGeometry {
 public:
  /// Reads both eyes (joints "<l|r>_eye_pan", "<l|r>_eye_tilt", cameras "left_eye",
  /// "right_eye"). Throws SimError when one is missing or a joint does not move its camera.
  explicit EyeGeometry(const RobotModel& model);

  [[nodiscard]] const EyeJoints& eye(int index) const {
    return eyes_[static_cast<std::size_t>(index)];
  }
  /// PWM counts (1/540 ms, 3 a servo degree) of joint angle `q_rad` of eye `index`'s joint `j`
  /// (0 pan, 1 tilt), and back; 1080 counts is the servo's centre.
  [[nodiscard]] double counts_for_angle(int index, int j, double q_rad) const;
  [[nodiscard]] double angle_for_counts(int index, int j, double counts) const;
  /// The camera of eye `index` in the head link's frame for eye angles (pan, tilt).
  [[nodiscard]] Eigen::Isometry3d X_HC(int index, double pan_rad, double tilt_rad) const;
  /// The point both optical axes come closest to, in the head frame, and the distance from the
  /// left camera's centre to it along its axis (the distance from vergence); infinity when the
  /// axes are parallel or diverge.
  [[nodiscard]] double fixation_distance_m(const std::array<double, 2>& pan_rad,
                                           const std::array<double, 2>& tilt_rad) const;
  /// The pans (left, right) that verge both eyes, tilts at 0, on the point `distance_m` straight
  /// ahead of the midpoint between the cameras (the paper's start-up toe-in).
  [[nodiscard]] std::array<double, 2> toe_in_pan_rad(double distance_m) const;

 private:
  const RobotModel& model_;
  std::array<EyeJoints, 2> eyes_;
  int head_link_ = -1;
};

}  // namespace bunnysim
