// Kinematics of one 6-DOF Bunny leg (hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch,
// ankle_roll): its geometry read from the robot model, forward kinematics and an analytic inverse.
//
// Frames (docs/gait.md): B is the base (torso) link frame of the URDF, x forward, y left, z up.
// S is the sole frame of a foot: the foot link frame (on the ankle roll axis) moved straight down
// to the sole plane, axes parallel to the foot link. At the zero pose every leg frame is parallel
// to B (docs/model.md), so a flat foot pointing forward has R_BS = identity.
//
// The chain, as the URDF builds it (every offset along the link's −z at the zero pose):
//   B --p_BY--> hip_yaw (z) --yaw_to_roll--> hip_roll (x) --roll_to_pitch--> hip_pitch (y)
//     --thigh--> knee (y) --shank--> ankle_pitch (y) --ankle_pitch_to_roll--> ankle_roll (x)
//     --ankle_roll_to_sole--> S
// The hip roll axis is 32 mm above the hip pitch axis and the ankle roll axis 32 mm below the
// ankle pitch axis, so neither the hip nor the ankle is a spherical joint; the inverse kinematics
// is still closed form (see leg_kinematics.cc).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>

#include "sim/model/robot_model.h"

namespace bunnysim {

/// Which leg.
enum class Side { kLeft, kRight };

/// +1 for the left side, −1 for the right (the sign of a lateral offset in B).
[[nodiscard]] constexpr double side_sign(Side side) {
  return side == Side::kLeft ? 1.0 : -1.0;
}

/// Index of each leg joint in LegAngles, hip to foot.
enum LegJoint : int {
  kHipYaw = 0,
  kHipRoll = 1,
  kHipPitch = 2,
  kKnee = 3,
  kAnklePitch = 4,
  kAnkleRoll = 5,
};
inline constexpr int kLegJointCount = 6;

/// Six joint angles of one leg (rad), in the URDF's joint-zero conventions and axis signs, in the
/// LegJoint order.
using LegAngles = std::array<double, kLegJointCount>;

/// Joint-name suffixes in LegJoint order; the URDF names are "l_" / "r_" + suffix.
inline constexpr std::array<const char*, kLegJointCount> kLegJointSuffixes = {
    "hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"};

/// Mass and centre of mass of one leg link (the child link of a leg joint), in that link's frame.
struct LegLinkMass {
  double mass_kg = 0.0;
  Eigen::Vector3d p_LCm_m = Eigen::Vector3d::Zero();
};

/// The numbers of one leg, as the inverse kinematics needs them (lengths in m, angles in rad).
struct LegGeometry {
  Side side = Side::kLeft;
  /// Hip yaw joint origin (on the hip yaw axis) in the base frame B.
  Eigen::Vector3d p_BY_m = Eigen::Vector3d::Zero();
  double yaw_to_roll_m = 0.0;          ///< hip yaw joint origin down to the hip roll joint
  double roll_to_pitch_m = 0.0;        ///< hip roll axis down to the hip pitch axis
  double thigh_m = 0.0;                ///< hip pitch axis to knee axis
  double shank_m = 0.0;                ///< knee axis to ankle pitch axis
  double ankle_pitch_to_roll_m = 0.0;  ///< ankle pitch axis down to the ankle roll axis
  double ankle_roll_to_sole_m = 0.0;   ///< ankle roll axis (foot link origin) down to the sole
  /// Per joint: +1 when the URDF axis is the positive canonical axis (z, x, y, y, y, x), −1 when
  /// it is the negative one. URDF angle = sign × geometric angle about the canonical axis.
  std::array<int, kLegJointCount> axis_sign = {1, 1, 1, 1, 1, 1};
  std::array<double, kLegJointCount> lower_rad = {};    ///< URDF lower limits
  std::array<double, kLegJointCount> upper_rad = {};    ///< URDF upper limits
  std::array<std::string, kLegJointCount> joint_names;  ///< URDF joint names, LegJoint order
  /// Centre of the sole rectangle in the sole frame S (x forward, y left), and its size (x × y).
  Eigen::Vector2d foot_centre_S_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d foot_size_m = Eigen::Vector2d::Zero();
  /// Mass of each joint's child link (hip bracket, hip block, thigh, shank, ankle block, foot).
  std::array<LegLinkMass, kLegJointCount> link_mass;
};

/// Reads one leg's geometry from a loaded model: the joints "l_"/"r_" + kLegJointSuffixes, their
/// origins, axes and limits, the foot link's collision geometry (its lowest face is the sole) and
/// the leg links' masses. Throws SimError (file, line of the offending joint or link, component
/// "gait") when a joint or the foot is missing, or when the leg is not of the shape the analytic
/// inverse kinematics solves: joint origins with a rotation, offsets off the leg's vertical line,
/// or axes that are not ±(z, x, y, y, y, x).
[[nodiscard]] LegGeometry leg_geometry_from_model(const RobotModel& model, Side side);

/// URDF roll-pitch-yaw rotation: R = Rz(yaw) · Ry(pitch) · Rx(roll).
[[nodiscard]] Eigen::Matrix3d rotation_from_rpy(double roll_rad, double pitch_rad, double yaw_rad);
/// Inverse of rotation_from_rpy: (roll, pitch, yaw), pitch in [−π/2, π/2].
[[nodiscard]] Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

/// A sole pose X_BS from a position (m, in B) and URDF roll-pitch-yaw angles (rad).
[[nodiscard]] Eigen::Isometry3d sole_pose(const Eigen::Vector3d& p_BS_m, double roll_rad,
                                          double pitch_rad, double yaw_rad);

/// Frames of the six child links (hip bracket … foot) in B, LegJoint order, for URDF angles q.
[[nodiscard]] std::array<Eigen::Isometry3d, kLegJointCount> leg_link_poses(const LegGeometry& leg,
                                                                           const LegAngles& q_rad);

/// Forward kinematics: the sole frame S in B for URDF joint angles q.
[[nodiscard]] Eigen::Isometry3d leg_forward_kinematics(const LegGeometry& leg,
                                                       const LegAngles& q_rad);

/// Result of the inverse kinematics. Never NaN: an unreachable target gives the nearest pose
/// with the knee straight (the leg pointed at the target) and `reachable == false`.
struct LegIkResult {
  LegAngles q_rad = {};   ///< joint angles, URDF conventions (clamped to the limits when asked)
  bool reachable = true;  ///< false when the ankle was out of the leg's reach
  double reach_excess_m = 0.0;    ///< how far beyond full extension the target was (0 if reachable)
  bool within_limits = true;      ///< false when some angle of the exact solution broke its limit
  std::uint8_t limited_mask = 0;  ///< bit j set when joint j was outside [lower, upper]
};

/// Options of the inverse kinematics.
struct LegIkOptions {
  /// Clamp the angles into the URDF limits (the flags still report the violation).
  bool clamp_to_limits = true;
};

/// Analytic inverse kinematics: joint angles that put the sole frame at X_BS. Of the solutions
/// it returns the one with the knee bent forward (knee ≥ 0), |hip yaw| ≤ π/2 and |hip roll| < π/2
/// (geometric angles; the others are far outside the Bunny's joint ranges). Allocation-free.
/// Throws SimError (component "gait") when X_BS is not finite.
[[nodiscard]] LegIkResult leg_inverse_kinematics(const LegGeometry& leg,
                                                 const Eigen::Isometry3d& X_BS,
                                                 const LegIkOptions& options = {});

}  // namespace bunnysim
