// The motion of an inertial sensor fixed to a robot link, as the sensor feels it: the specific
// force at the mount point and the link's angular velocity, both in the sensor frame. Shared by
// the skull accelerometer (skull_accelerometer.h) and the body IMU (body_imu.h).
//
// The acceleration is the mount point's velocity change over a physics step divided by the step,
// the mean acceleration of that step (ODE integrates velocities first, so this is what it
// applied); the angular velocity is the link's at the end of the step.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "sim/core/time.h"
#include "sim/model/robot_model.h"

namespace bunnysim {

class PhysicsWorld;

/// The mount `name` of `model`, which must be of `type`. Throws SimError naming the model file
/// and the element expected (`element`, e.g. "bunny:imu") when there is none of that name and
/// type; `what` names the sensor in the message ("IMU", "accelerometer").
[[nodiscard]] const SensorMount& find_sensor_mount(const RobotModel& model, const std::string& name,
                                                   SensorMount::Type type, const std::string& what,
                                                   const std::string& element);

/// The mount point's motion, sampled once per physics step (the sensor components call
/// sample() after every step).
class InertialMount {
 public:
  /// A sensor fixed at `mount` (its link and X_LS) of the robot in `physics`.
  InertialMount(const PhysicsWorld& physics, const SensorMount& mount);

  /// Takes the physics state now. The first call only records the mount's velocity and returns
  /// false; each later one, made one step `dt` after the last, computes the step's specific
  /// force and the angular velocity and returns true.
  bool sample(Tick dt);

  /// The sensor frame in the world now.
  [[nodiscard]] Eigen::Isometry3d X_WS() const;
  /// The specific force at the mount over the last step, in the sensor frame (m/s²): what an
  /// accelerometer at rest on the ground reads as +1 g upwards.
  [[nodiscard]] const Eigen::Vector3d& specific_force_S() const { return specific_force_S_; }
  /// The mount's angular velocity at the end of the last step, in the sensor frame (rad/s).
  [[nodiscard]] const Eigen::Vector3d& w_S_rad_s() const { return w_S_rad_s_; }

 private:
  const PhysicsWorld& physics_;
  int link_ = -1;
  Eigen::Isometry3d X_LS_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gravity_W_m_s2_;
  bool has_last_ = false;
  Eigen::Vector3d last_velocity_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_S_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_S_rad_s_ = Eigen::Vector3d::Zero();
};

}  // namespace bunnysim
