#include "sim/sensors/inertial_mount.h"

#include "sim/core/error.h"
#include "sim/physics/physics_world.h"

namespace bunnysim {

const SensorMount& find_sensor_mount(const RobotModel& model, const std::string& name,
                                     SensorMount::Type type, const std::string& what,
                                     const std::string& element) {
  const int index = model.find_sensor(name);
  if (index < 0 || model.sensors()[static_cast<std::size_t>(index)].type != type) {
    ErrorContext context;
    context.file = model.source_path();
    throw SimError("the robot model has no " + what + " '" + name + "' (a <" + element +
                       " name=\"" + name + "\"> element)",
                   context);
  }
  return model.sensors()[static_cast<std::size_t>(index)];
}

InertialMount::InertialMount(const PhysicsWorld& physics, const SensorMount& mount)
    : physics_(physics),
      link_(mount.link),
      X_LS_(mount.X_LS),
      gravity_W_m_s2_(physics.config().gravity_m_s2) {}

Eigen::Isometry3d InertialMount::X_WS() const {
  return physics_.X_WL(link_) * X_LS_;
}

bool InertialMount::sample(Tick dt) {
  // One read of the link's pose and twist per step serves the velocity, the frame and the rate.
  const Eigen::Isometry3d X_WL = physics_.X_WL(link_);
  const Twist twist = physics_.link_twist(link_);
  const Eigen::Vector3d r_W = X_WL.linear() * X_LS_.translation();  // link origin → mount
  const Eigen::Vector3d v_W = twist.v_W_m_s + twist.w_W_rad_s.cross(r_W);
  const bool stepped = has_last_;
  if (stepped) {
    const Eigen::Vector3d a_W = (v_W - last_velocity_W_) / seconds_from_ticks(dt);
    const Eigen::Matrix3d R_SW = (X_WL * X_LS_).linear().transpose();
    specific_force_S_ = R_SW * (a_W - gravity_W_m_s2_);
    w_S_rad_s_ = R_SW * twist.w_W_rad_s;
  }
  last_velocity_W_ = v_W;
  has_last_ = true;
  return stepped;
}

}  // namespace bunnysim
