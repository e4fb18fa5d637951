// A scene: everything a run needs, as read from a YAML scene file (docs/scenes.md) with the
// command line's --set overrides applied. Plain data, validated when loaded.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/core/time.h"
#include "sim/fpga/fpga_config.h"
#include "sim/fpga/gaze_loop.h"
#include "sim/physics/physics_config.h"
#include "sim/sensors/camera_config.h"
#include "sim/sensors/visual_world.h"

namespace bunnysim {

/// The PD stand-in actuator (until the servo models): tau = kp·(q_target − q) − kd·q̇, clamped.
struct PdConfig {
  double kp_Nm_per_rad = 6.0;
  double kd_Nm_s_per_rad = 0.15;
  /// Torque clamp; 0 means the joint's URDF effort limit.
  double max_torque_Nm = 0.0;
};

struct RobotConfig {
  /// What drives the joints: the PD stand-in on every joint, or the servo models (AX-12+ on the
  /// Dynamixel bus for ax12a joints, Titch44 for titch44 joints, the PD stand-in for the rest).
  enum class Actuation { kPd, kServos };
  /// The robot software that runs (servo actuation only): the standing controller, or nothing
  /// (an external client on the bus, or the servos left at their power-on state).
  enum class Controller { kStand, kNone };
  std::string model_path;  ///< URDF, absolute (resolved against the scene file's folder)
  /// Line of `robot.model` in the scene file (0 when it came from --set), so that a model file
  /// that cannot be read can be reported at the scene line that names it.
  int model_line = 0;
  RobotPlacement placement;
  /// Initial joint positions by name, in radians (the scene gives degrees); joints not listed
  /// start at 0.
  std::map<std::string, double> joint_positions_rad;
  /// Line of each `joints_deg` key in the scene file, so that an unknown joint name found when
  /// the model is loaded can be reported at its line.
  std::map<std::string, int> joint_position_lines;
  /// Standard deviation of a Gaussian perturbation of every initial joint position (rad), drawn
  /// from the robot's random stream: how well the robot is ever placed by hand.
  double initial_joint_noise_rad = 0.0;
  PdConfig pd;
  Actuation actuation = Actuation::kPd;
  Controller controller = Controller::kStand;
  double supply_voltage_V = 11.1;      ///< battery voltage at the servos (3S LiPo nominal)
  double supply_resistance_ohm = 0.0;  ///< source resistance: the supply sags with current
};

/// The playing field drawn on the ground (used by rendering and metrics; physics sees the plane).
struct FieldConfig {
  bool enabled = false;
  double length_m = 6.0;
  double width_m = 4.0;
  double line_width_m = 0.05;
  double centre_circle_diameter_m = 1.2;
  double penalty_mark_distance_m = 1.5;  ///< from the goal line
  double goal_area_depth_m = 0.5;
  double goal_area_width_m = 2.0;
  double border_m = 0.7;  ///< carpet beyond the outer lines
  Eigen::Vector4d carpet_rgba = Eigen::Vector4d(0.10, 0.45, 0.12, 1.0);
  Eigen::Vector4d line_rgba = Eigen::Vector4d(1.0, 1.0, 1.0, 1.0);
  std::string grain_texture_path;  ///< optional grain image multiplying the carpet colour
};

struct RecordConfig {
  bool trajectories = true;          ///< write the CSV trajectories
  double link_pose_rate_hz = 100.0;  ///< rate of links.csv (and base.csv, objects.csv)
  double joint_rate_hz = 100.0;      ///< rate of joint_*.csv
  double flush_interval_s = 1.0;     ///< simulated seconds between flushes to disk
  VideoConfig video;
};

struct Scene {
  std::string source_path;  ///< the scene file as given
  std::string name;         ///< file stem, e.g. "stand"
  std::uint64_t seed = 1;
  Tick duration = 10 * kTicksPerSecond;
  RobotConfig robot;
  PhysicsConfig physics;
  FieldConfig field;
  std::vector<ObjectConfig> objects;
  /// What is drawn besides the field and the objects: lighting, floor, surroundings. The loader
  /// fills every member except field_enabled/field/carpet_grain_path, which the builder copies
  /// from `field`.
  VisualWorldConfig visuals;
  CameraConfig cameras;
  ObserverConfig observer;
  /// The skull FPGA (fpga.*) and its gaze stabiliser (vor.*).
  FpgaConfig fpga;
  VorConfig vor;
  RecordConfig record;
  /// The --set overrides applied, in order, as "key.path=value".
  std::vector<std::string> overrides;
};

}  // namespace bunnysim
