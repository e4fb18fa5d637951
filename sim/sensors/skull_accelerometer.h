// The MXD2020E in the skull, fed by physics: after every physics step it takes the specific
// force at its mount (the acceleration of the mount point less gravity, in the sensor frame) and
// advances the sensor model (sim/sensors/mxd2020e.h). The FPGA reads its duty-cycle outputs.
//
// Inputs:  the physics state at each step (pose and velocity of the mount's link).
// Outputs: the sensor's duty-cycle periods (DOUTX, DOUTY); ground truth specific_force_S().
//
// The mount's motion comes from sim/sensors/inertial_mount.h.
#pragma once

#include <Eigen/Core>
#include <string>

#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/model/robot_model.h"
#include "sim/sensors/inertial_mount.h"
#include "sim/sensors/mxd2020e.h"

namespace bunnysim {

class PhysicsWorld;

class SkullAccelerometer : public Component {
 public:
  /// The accelerometer `sensor_name` of `model` (a <bunny:accelerometer> element). Throws
  /// SimError when the model has none of that name.
  SkullAccelerometer(Simulator& sim, std::string name, const PhysicsWorld& physics,
                     const RobotModel& model, const Mxd2020eParameters& params = {},
                     const std::string& sensor_name = "skull_accelerometer");

  /// Takes the initial state now and updates the sensor after every following physics step.
  void start();

  [[nodiscard]] const Mxd2020e& sensor() const { return sensor_; }
  /// The specific force at the mount over the last step, in the sensor frame (m/s²).
  [[nodiscard]] const Eigen::Vector3d& specific_force_S() const {
    return mount_.specific_force_S();
  }
  /// The sensor frame in the world now.
  [[nodiscard]] Eigen::Isometry3d X_WS() const { return mount_.X_WS(); }

 private:
  InertialMount mount_;
  Mxd2020e sensor_;
  PeriodicEvent step_;
};

}  // namespace bunnysim
