#include "sim/sensors/skull_accelerometer.h"

#include "sim/physics/physics_world.h"

namespace bunnysim {

SkullAccelerometer::SkullAccelerometer(Simulator& sim, std::string name,
                                       const PhysicsWorld& physics, const RobotModel& model,
                                       const Mxd2020eParameters& params,
                                       const std::string& sensor_name)
    : Component(sim, std::move(name)),
      mount_(physics, find_sensor_mount(model, sensor_name, SensorMount::Type::kAccelerometer,
                                        "accelerometer", "bunny:accelerometer")),
      sensor_(params, RandomStream(rng())),
      step_(*this, this->name() + ".step", Phase::kSense,
            ClockDomain("physics", physics.step_period()),
            [this, dt = physics.step_period()](std::int64_t) {
              if (mount_.sample(dt)) {
                sensor_.update(mount_.specific_force_S(), dt);
              }
            }) {}

void SkullAccelerometer::start() {
  step_.start();
}

}  // namespace bunnysim
