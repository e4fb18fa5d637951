// Parameters of the physics world, as a scene file gives them (docs/scenes.md, section
// `physics` and `world`). Plain data: the scene loader fills these, PhysicsWorld reads them.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "sim/core/time.h"

namespace bunnysim {

/// Contact between any two geometries (ODE dContact surface parameters).
struct ContactConfig {
  double friction_mu = 0.9;  ///< Coulomb friction coefficient (rubber-soled feet on carpet)
  double soft_erp = 0.2;     ///< error reduction of contact constraints
  double soft_cfm = 1e-5;    ///< constraint force mixing of contacts (softness), m/N·(1/s)
  double bounce = 0.0;       ///< restitution, 0..1
  double bounce_min_velocity_m_s = 0.1;
  int max_contacts_per_pair = 4;
};

struct PhysicsConfig {
  enum class Solver { kQuickStep, kExactStep };
  Tick step = kTicksPerMillisecond;  ///< fixed step; 1 ms default, 0.5 ms allowed
  Solver solver = Solver::kQuickStep;
  int quickstep_iterations = 20;
  double quickstep_sor = 1.3;
  /// Quick-step hands a step to the exact solver while any robot body turns faster than this
  /// (rad/s): motion that no servo makes, only a fall or an impact, where quick-step's fixed
  /// iterations do not converge on the light, servo-laden links and the robot can diverge
  /// (docs/physics.md, "Falls and impacts"). 0: never. Ignored by the exact solver.
  double exact_above_rad_s = 30.0;
  /// How long the exact solver keeps the steps after the last one above exact_above_rad_s.
  Tick exact_hold = 100 * kTicksPerMillisecond;
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.80665);
  double erp = 0.2;   ///< joint error reduction
  double cfm = 1e-6;  ///< joint constraint force mixing
  ContactConfig contact;
  /// A body faster than this is reported as diverged (the run stops with an error).
  double max_linear_speed_m_s = 100.0;
  double max_angular_speed_rad_s = 1000.0;
  bool ground_plane = true;  ///< the plane z = 0
};

/// An object of the world: a dynamic ball, or static geometry (boxes, cylinders, goals, poles).
struct ObjectConfig {
  enum class Kind { kBall, kBox, kCylinder, kGoal, kPole };
  std::string name;
  Kind kind = Kind::kBox;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();  ///< position: centre (ball, box); base centre
                                                    ///< on the ground (cylinder, goal, pole)
  double yaw_rad = 0.0;                             ///< rotation about world z
  Eigen::Vector4d rgba = Eigen::Vector4d(1.0, 1.0, 1.0, 1.0);
  // kBall
  double radius_m = 0.0325;         ///< also kCylinder, kPole
  double mass_kg = 0.0;             ///< kBall (> 0); static objects have no mass
  double rolling_resistance = 0.0;  ///< dimensionless C_rr: resisting moment C_rr·N·r
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< kBall initial velocity
  // kBox
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  // kCylinder, kPole, kGoal
  double height_m = 0.0;
  // kGoal: opening width between posts, depth of the goal box, post/bar radius
  double width_m = 0.0;
  double depth_m = 0.0;
  double post_radius_m = 0.0;
  // kPole: colour bands from bottom to top (each rgba), drawn on equal thirds of the height
  std::vector<Eigen::Vector4d> band_rgba;
  // Appearance only (the renderer; physics ignores these):
  std::string texture_path;      ///< image on the faces (box, cylinder side); absolute, or empty
  double texture_tile_m = 0;     ///< size of one repeat of the texture, m; 0: once per face
  std::string visual_mesh_path;  ///< a mesh file drawn instead of the primitive (object frame)
  Eigen::Vector3d visual_mesh_scale = Eigen::Vector3d::Ones();
  bool collides = true;  ///< false: drawn only, no collision geometry (static objects)
};

/// The robot carried on a trolley (scene key `robot.base_motion`): its root body is kinematic for
/// the whole run (ODE dBodySetKinematic: infinite mass, moved by its velocity, pushing whatever is
/// joined to it), translating at a constant velocity over [start, stop) and at rest before and
/// after. The base's orientation never changes. The rest of the robot hangs on its joints and
/// actuators as usual; a change of the base's velocity is given to every body at once.
struct BaseMotion {
  bool enabled = false;
  Eigen::Vector3d velocity_W_m_s = Eigen::Vector3d::Zero();  ///< in the world frame
  Tick start = 0;                                            ///< the motion starts (tick)
  /// The motion stops; kNever (the default) keeps it going to the end of the run.
  Tick stop = kNever;
  static constexpr Tick kNever = std::numeric_limits<Tick>::max();

  /// Displacement of the base from its starting position at tick `t`:
  /// velocity · (clamp(t, start, stop) − start).
  [[nodiscard]] Eigen::Vector3d displacement_m(Tick t) const {
    return velocity_W_m_s * seconds_from_ticks(moving_ticks(t));
  }
  /// Mean velocity over [from, to) (to > from): velocity times the share of it spent moving
  /// (exactly `velocity_W_m_s` for an interval inside [start, stop)).
  [[nodiscard]] Eigen::Vector3d mean_velocity_m_s(Tick from, Tick to) const {
    const Tick moving = moving_ticks(to) - moving_ticks(from);
    if (moving == to - from) return velocity_W_m_s;
    return velocity_W_m_s * (static_cast<double>(moving) / static_cast<double>(to - from));
  }
  /// Time spent moving from the start of the run to tick `t`: clamp(t, start, stop) − start.
  [[nodiscard]] Tick moving_ticks(Tick t) const {
    return std::min(std::max(t, start), stop) - start;
  }
};

/// Where the robot starts.
struct RobotPlacement {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();  ///< base position on the ground
  double yaw_rad = 0.0;
  /// Height of the base link frame; unset: the robot is lowered until its lowest collision point
  /// is `ground_clearance_m` above the ground.
  bool base_z_given = false;
  double base_z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double ground_clearance_m = 0.0;
  /// Carried on a trolley (kinematic base) when enabled; see BaseMotion.
  BaseMotion base_motion;
  /// Initial positions of the movable joints (rad), in RobotModel::movable_joints() order.
  std::vector<double> joint_positions_rad;
};

}  // namespace bunnysim
