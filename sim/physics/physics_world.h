// The ODE world of one simulation: the robot's rigid bodies (links merged across fixed joints,
// each body at its centre of mass), hinge joints with limits, collision geometry, the ground
// plane and the scene's objects. It is the component whose periodic event, in Phase::kPhysics at
// tick t = k·dt, brings the world from t − dt to t (DESIGN.md §3).
//
// Inputs:  one Actuator per movable joint (set_actuator), asked once per step.
// Outputs: ground-truth state (link poses, joint states, object poses) for sensors and recording;
//          controllers never read it.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/model/robot_model.h"
#include "sim/physics/actuator.h"
#include "sim/physics/physics_config.h"

namespace bunnysim {

class OdeScene;  // the ODE handles, kept out of this header

/// Linear and angular velocity of a frame, both in world coordinates.
struct Twist {
  Eigen::Vector3d v_W_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_W_rad_s = Eigen::Vector3d::Zero();
};

class PhysicsWorld : public Component {
 public:
  /// Builds the world. `model` must outlive the world. The robot starts at `placement` with its
  /// joints at `placement.joint_positions_rad` (all zero when empty). Throws SimError when the
  /// model cannot be simulated (a movable joint without mass below it, an unsupported joint type).
  PhysicsWorld(Simulator& sim, std::string name, const RobotModel& model, PhysicsConfig config,
               std::vector<ObjectConfig> objects, const RobotPlacement& placement);
  ~PhysicsWorld() override;

  /// Starts the periodic step event (the first step runs at tick dt).
  ///
  /// With `placement.base_motion.enabled` the robot's root body is kinematic for the whole run
  /// (carried on a trolley): before each step it gets the velocity that takes it along the path
  /// over that step, after the step its pose is set to the path's pose exactly (the starting
  /// orientation, the starting position plus BaseMotion::displacement_m), so the base follows
  /// the path to rounding; the other bodies follow it through their joints. Where the path's
  /// velocity changes (start, stop), every other body of the robot gets the same change of
  /// velocity in that step, so the robot is set moving as one piece (docs/physics.md).
  void start();
  /// Advances the world by one step now (what the periodic event does), on the configured
  /// solver; quick-step hands the step to the exact solver while the robot moves violently
  /// (PhysicsConfig::exact_above_rad_s). Throws SimError naming the body and the simulated time
  /// when the state diverges (NaN, inf, runaway velocity).
  void step();

  /// The actuator of movable joint `index` (RobotModel::movable_joints() order); not owned.
  /// A joint without an actuator is passive. The actuator's reflected inertia is added to the
  /// joint's child body (replacing that of an earlier actuator of the same joint).
  void set_actuator(int movable_index, Actuator* actuator);

  [[nodiscard]] const RobotModel& model() const { return model_; }
  [[nodiscard]] const PhysicsConfig& config() const { return config_; }
  [[nodiscard]] const std::vector<ObjectConfig>& objects() const { return objects_; }
  [[nodiscard]] Tick step_period() const { return config_.step; }
  [[nodiscard]] std::int64_t steps_taken() const { return steps_taken_; }
  /// Steps that quick-step handed to the exact solver (PhysicsConfig::exact_above_rad_s).
  [[nodiscard]] std::int64_t exact_steps() const { return exact_steps_; }

  // Ground truth, at the last physics tick.
  [[nodiscard]] int movable_joint_count() const;
  [[nodiscard]] JointState joint_state(int movable_index) const;
  /// Torque the actuator applied over the last step: explicit part plus implicit damping.
  [[nodiscard]] double joint_torque_Nm(int movable_index) const;
  /// Contact points between geometries in the last step.
  [[nodiscard]] int contact_count() const;
  /// Pose of link `link` in the world.
  [[nodiscard]] Eigen::Isometry3d X_WL(int link) const;
  [[nodiscard]] Twist link_twist(int link) const;
  /// Pose and velocity of the model's root link (the robot's base).
  [[nodiscard]] Eigen::Isometry3d X_WBase() const { return X_WL(model_.root_link()); }
  /// Pose of scene object `index` in the world (static objects: their fixed pose).
  [[nodiscard]] Eigen::Isometry3d X_WObject(int index) const;
  [[nodiscard]] Twist object_twist(int index) const;
  /// Centre of mass of the whole robot in the world.
  [[nodiscard]] Eigen::Vector3d p_WRobotCm() const;

 private:
  void check_divergence() const;
  /// Whether quick-step should hand this step to the exact solver (exact_above_rad_s).
  bool exact_wanted();
  /// Pose and velocity of the kinematic base at the end of `steps` steps (base motion only).
  void place_kinematic_base(std::int64_t steps);

  const RobotModel& model_;
  PhysicsConfig config_;
  std::vector<ObjectConfig> objects_;
  std::unique_ptr<OdeScene> ode_;
  std::vector<Actuator*> actuators_;
  std::vector<ActuatorOutput> outputs_;  // of the current step, sized once
  std::vector<double> armature_kg_m2_;   // reflected inertia added to each joint's child body
  std::vector<double> applied_torque_Nm_;
  std::int64_t steps_taken_ = 0;
  std::int64_t exact_steps_ = 0;
  std::int64_t exact_until_step_ = 0;  // steps before this one run exact
  // The carried base (placement.base_motion): its motion and its body's starting pose.
  BaseMotion base_motion_;
  Eigen::Isometry3d X_WBaseBody0_ = Eigen::Isometry3d::Identity();
  PeriodicEvent step_event_;
};

}  // namespace bunnysim
