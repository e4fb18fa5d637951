// The robot stands on flat ground on the PD stand-in actuators (scenes/stand.yaml).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/actuators/ax12_servo.h"
#include "sim/bus/ax12_firmware.h"
#include "sim/record/trajectory_recorder.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_loader.h"
#include "sim/scene/servo_bank.h"

namespace bunnysim {
namespace {

/// Runs `built` for its duration and checks the robot stood: no fall, the base within 1 cm of its
/// starting height, still within 5 mm of where it settled after 0.1 s, upright within 5°.
void expect_stands(BuiltScene& built) {
  auto& watch =
      built.sim->add<TrajectoryRecorder>("recorder", *built.physics, nullptr, TrajectoryRates{});
  built.sim->run_until(ticks_from_seconds(0.1));
  const double settled_m = built.physics->X_WBase().translation().z();
  built.sim->run_until(built.scene.duration);
  const double final_m = built.physics->X_WBase().translation().z();
  EXPECT_FALSE(watch.fell());
  EXPECT_LT(watch.initial_base_height_m() - final_m, 0.01)
      << "base dropped from " << watch.initial_base_height_m() << " m to " << final_m << " m";
  EXPECT_LT(std::abs(settled_m - final_m), 0.005);
  EXPECT_GT(built.physics->X_WBase().linear()(2, 2), std::cos(5.0 * M_PI / 180.0));
}

// Issue 3: stand.yaml holds its pose 30 s through the AX-12+ models, the standing controller
// sending goal positions over the Dynamixel bus.
TEST(StandTest, RobotStandsThirtySecondsOnItsServos) {
  auto built = build_scene(load_scene("scenes/stand.yaml"));
  ASSERT_EQ(built->scene.duration, 30 * kTicksPerSecond);
  ASSERT_NE(built->controller, nullptr);
  expect_stands(*built);
  // 100 Hz goal SYNC_WRITEs over 30 s (edges 0..3000) plus the one torque-enable SYNC_WRITE.
  EXPECT_EQ(built->controller->packets_sent(), 3002);
  // Every AX-12+ has torque on, set by the controller's packet, not by the builder.
  for (const int j : built->model.movable_joints()) {
    const Joint& joint = built->model.joints()[j];
    if (joint.actuator->type != ActuatorSpec::Type::kAx12a) continue;
    const auto* firmware =
        dynamic_cast<const Ax12Firmware*>(built->sim->find("ax12_" + joint.name));
    ASSERT_NE(firmware, nullptr) << joint.name;
    EXPECT_TRUE(firmware->commands().torque_enable) << joint.name;
  }
}

// With no controller the servos keep their power-on state, torque off: the robot collapses onto
// its own limbs. On the exact solver it does so without diverging, for seed 7 too, which on pure
// quick-step diverges at the impact (docs/physics.md, "Falls and impacts").
TEST(StandTest, LimpRobotCollapsesWithoutDivergingOnTheExactSolver) {
  auto built = build_scene(load_scene("scenes/stand.yaml", {"robot.controller=none", "duration_s=3",
                                                            "seed=7", "physics.solver=exact"}));
  auto& watch =
      built->sim->add<TrajectoryRecorder>("recorder", *built->physics, nullptr, TrajectoryRates{});
  EXPECT_NO_THROW(built->sim->run_until(built->scene.duration));
  EXPECT_TRUE(watch.fell());
}

// A 0.5 ms step on quick-step carries seed 7 through the impact too.
TEST(StandTest, LimpRobotCollapsesWithoutDivergingOnQuickStepAtHalfAMillisecond) {
  auto built = build_scene(load_scene("scenes/stand.yaml", {"robot.controller=none", "duration_s=3",
                                                            "seed=7", "physics.step_ms=0.5"}));
  auto& watch =
      built->sim->add<TrajectoryRecorder>("recorder", *built->physics, nullptr, TrajectoryRates{});
  EXPECT_NO_THROW(built->sim->run_until(built->scene.duration));
  EXPECT_TRUE(watch.fell());
  EXPECT_EQ(built->physics->steps_taken(), 6000);
}

// One battery feeds all servos: each servo's voltage is the source voltage less the drop of the
// whole bank's current in the source resistance (Ohm's law; the others' share lags one step).
TEST(StandTest, ServosShareOneBatteryThroughItsSourceResistance) {
  auto built = build_scene(
      load_scene("scenes/stand.yaml", {"duration_s=1", "robot.supply_resistance_ohm=5"}));
  built->sim->run_until(ticks_from_seconds(0.5));
  const auto* bank = dynamic_cast<const ServoBank*>(built->sim->find("servo_bank"));
  ASSERT_NE(bank, nullptr);
  const double total_A = bank->total_supply_current_A();
  EXPECT_GT(total_A, 0.01);  // holding the pose draws current (about 28 mA in all)
  const double expected_V = built->scene.robot.supply_voltage_V - 5.0 * total_A;
  int servos = 0;
  for (const auto& actuator : built->actuators) {
    const auto* servo = dynamic_cast<const Ax12Servo*>(actuator.get());
    if (servo == nullptr) continue;
    ++servos;
    // The voltages use the other servos' currents of the last step, the total is this step's:
    // they differ by the step-to-step change of the holding current (about 20 %, a little more
    // while the FPGA's PWM takes the eye servos over).
    EXPECT_NEAR(servo->servo_voltage_V(), expected_V, 0.3 * 5.0 * total_A);
  }
  EXPECT_EQ(servos, 20);
}

// The skull accelerometer of a robot standing with its head bowed 25° reads the reaction to
// gravity in its own frame: R_WSᵀ·(0, 0, g) from the ground-truth head pose, to within the
// standing jitter (its first-order 17 Hz filter has long settled by 1 s).
TEST(StandTest, SkullAccelerometerReadsTheHeadsTiltWhileStanding) {
  auto built = build_scene(
      load_scene("scenes/stand.yaml", {"duration_s=2", "robot.joints_deg={neck_pitch: 25}"}));
  ASSERT_NE(built->accelerometer, nullptr);
  built->sim->run_until(ticks_from_seconds(1.5));
  const Eigen::Vector3d expected_g =
      built->accelerometer->X_WS().linear().transpose() * Eigen::Vector3d(0, 0, 1.0);
  const Mxd2020e& sensor = built->accelerometer->sensor();
  EXPECT_NEAR(sensor.signal_g(Mxd2020eAxis::kX), expected_g.x(), 0.01);
  EXPECT_NEAR(sensor.signal_g(Mxd2020eAxis::kY), expected_g.y(), 0.01);
  // The bow shows on one of the two axes as sin 25° ≈ 0.42 g.
  EXPECT_NEAR(std::hypot(expected_g.x(), expected_g.y()), std::sin(25.0 * M_PI / 180), 0.03);
}

TEST(StandTest, RobotStandsTenSecondsOnThePdStandIn) {
  auto built =
      build_scene(load_scene("scenes/stand.yaml", {"robot.actuation=pd", "duration_s=10"}));
  expect_stands(*built);
  EXPECT_EQ(built->physics->steps_taken(), 10000);
}

/// RMS speed of every movable joint over [from_s, to_s], sampled at every physics step.
std::vector<double> joint_speed_rms(BuiltScene& built, double from_s, double to_s) {
  built.sim->run_until(ticks_from_seconds(from_s));
  const int count = built.physics->movable_joint_count();
  std::vector<double> sum_sq(static_cast<std::size_t>(count), 0.0);
  int samples = 0;
  const Tick step = built.physics->step_period();
  for (Tick t = built.sim->now() + step; t <= ticks_from_seconds(to_s); t += step) {
    built.sim->run_until(t);
    for (int i = 0; i < count; ++i) {
      const double v = built.physics->joint_state(i).velocity_rad_s;
      sum_sq[static_cast<std::size_t>(i)] += v * v;
    }
    ++samples;
  }
  for (double& value : sum_sq)
    value = std::sqrt(value / samples);
  return sum_sq;
}

// A robot standing on servos holding every joint is, physically, still: ODE's exact solver
// (dWorldStep) shows it so — every joint slower than 0.02 rad/s RMS once settled.
TEST(StandTest, ExactSolverHoldsEveryJointStill) {
  auto built = build_scene(load_scene("scenes/stand.yaml", {"physics.solver=exact"}));
  const std::vector<double> rms = joint_speed_rms(*built, 1.0, 2.0);
  const auto& movable = built->model.movable_joints();
  for (std::size_t i = 0; i < rms.size(); ++i) {
    EXPECT_LT(rms[i], 0.02) << built->model.joints()[movable[i]].name;
  }
}

// The quick-step solver (20 iterations, and ODE builds it without warm starting) leaves residual
// constraint impulses every step, which show as velocity noise on light links. This holds that
// noise to the bounds docs/physics.md states: under 0.05 rad/s RMS (2.9°/s) on the eye joints,
// under 0.3 rad/s RMS on every other joint.
TEST(StandTest, QuickStepJitterStaysWithinTheDocumentedBounds) {
  // The eyes on their fixed pulses (VOR off): with it on they follow the skull's sway, which
  // the stabiliser cannot tell from tilt (docs/vor.md).
  auto built = build_scene(load_scene("scenes/stand.yaml", {"vor.enabled=false"}));
  const std::vector<double> rms = joint_speed_rms(*built, 1.0, 3.0);
  const auto& movable = built->model.movable_joints();
  for (std::size_t i = 0; i < rms.size(); ++i) {
    const std::string& name = built->model.joints()[movable[i]].name;
    const bool eye = name.find("_eye_") != std::string::npos;
    EXPECT_LT(rms[i], eye ? 0.05 : 0.3) << name;
  }
}

// The FPGA's gaze stabiliser in the loop (paper eq. 3, y = y_d + (k·α − g_offset) with k = 3:
// 3 PWM counts of 1/540 ms are one degree of Titch44 travel, docs/fpga.md "Units of eq. 3"):
// bowing the head 20° turns the eyes back by as much, so the left optical axis keeps its
// elevation in the world to within 2° (the skull's sway while standing is about ±1°); with the
// VOR off the axis bows with the head.
TEST(StandTest, GazeStabiliserKeepsTheGazeWhenTheHeadBows) {
  const auto elevation_deg = [](double bow_deg, bool vor) {
    auto built = build_scene(load_scene(
        "scenes/stand.yaml",
        {"duration_s=2", "robot.joints_deg={neck_pitch: " + std::to_string(bow_deg) + "}",
         std::string("vor.enabled=") + (vor ? "true" : "false"), "vor.y_d_counts=[1080, 1080]",
         "vor.g_offset_counts=0"}));
    EXPECT_NE(built->gaze, nullptr);
    attach_cameras(*built);  // for the camera poses only (the frame clock does not run)
    double sum = 0.0;
    int n = 0;
    for (double t = 1.0; t <= 1.5; t += 0.05) {
      built->sim->run_until(ticks_from_seconds(t));
      const Eigen::Vector3d axis_W = built->cameras->X_WC(0).linear().col(2);
      sum += std::asin(axis_W.z()) * 180.0 / M_PI;
      ++n;
    }
    return sum / n;
  };
  const double level_on = elevation_deg(0.0, true);
  const double bowed_on = elevation_deg(20.0, true);
  const double level_off = elevation_deg(0.0, false);
  const double bowed_off = elevation_deg(20.0, false);
  EXPECT_NEAR(bowed_off - level_off, -20.0, 2.0);  // the bow itself, as the eyes see it
  EXPECT_NEAR(bowed_on - level_on, 0.0, 2.0);      // compensated by eq. 3
}

}  // namespace
}  // namespace bunnysim
