// The AX-12+ model against its published figures. Sources: the ROBOTIS AX-12+/AX-12A e-manual
// (specifications: 1.5 N·m stall at 12 V / 1.5 A, 59 rpm no load at 12 V, 254:1, 0.29°/step over
// 0–300°; control table: 0.111 rpm per Moving Speed step, torque limit 0–1023, compliance slope
// levels, alarm shutdown), and the model's own documented constants (docs/servos.md).
#include "sim/actuators/ax12_servo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "sim/actuators/actuator_test_rig.h"
#include "sim/core/error.h"

namespace bunnysim {
namespace {

using testing::HingeRig;
using testing::LoadedActuator;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kRpm = 2.0 * kPi / 60.0;  // rad/s per rpm
constexpr double kLoadInertia = 1e-3;      // kg·m², a small link (the rig's load)

Ax12Parameters at_12_volts() {
  Ax12Parameters p;
  p.supply_voltage_V = 12.0;  // the e-manual's figures are at 12 V
  return p;
}

Ax12Commands drive_to(std::uint16_t goal) {
  Ax12Commands c;
  c.torque_enable = true;
  c.goal_position = goal;
  return c;
}

// Steady speed (rpm) of the output between t0 and t1 against a constant load torque opposing
// the motion, the servo driving from position 10 towards 1023 (moving speed `speed`).
double steady_speed_rpm(double load_Nm, std::uint16_t moving_speed, double t0_s, double t1_s,
                        Tick step = kTicksPerMillisecond) {
  Ax12Servo servo(at_12_volts());
  Ax12Commands c = drive_to(1023);
  c.moving_speed = moving_speed;
  servo.set_commands(c);
  LoadedActuator loaded(servo);
  loaded.load_Nm = -load_Nm;
  HingeRig rig(kLoadInertia, ax12_angle_from_position(10), step);
  rig.attach(loaded);
  rig.start();
  rig.run_until(t0_s);
  const double q0 = rig.joint().position_rad;
  rig.run_until(t1_s);
  const double q1 = rig.joint().position_rad;
  return (q1 - q0) / (t1_s - t0_s) / kRpm;
}

// Stall torque (N·m): the output held near `hold_rad` by a stiff spring, the servo driving
// towards position 1023; the servo's torque at rest is what the spring carries.
double stall_torque_Nm(std::uint16_t torque_limit) {
  Ax12Servo servo(at_12_volts());
  Ax12Commands c = drive_to(1023);
  c.torque_limit = torque_limit;
  servo.set_commands(c);
  LoadedActuator loaded(servo);
  loaded.spring_Nm_per_rad = 100.0;
  loaded.spring_damping_Nm_s_per_rad = 4.0;
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(loaded);
  rig.start();
  rig.run_until(0.5);  // at rest long before the overload detector (1 s)
  EXPECT_FALSE(servo.status().shut_down);
  EXPECT_LT(std::abs(rig.joint().velocity_rad_s), 1e-3);
  return -loaded.external_torque_Nm(rig.joint());
}

// --- Derived constants (docs/servos.md, "Derived constants") ---

TEST(Ax12ConstantsTest, ReproduceTheDatasheetPointsExactly) {
  const Ax12Parameters p;
  const Ax12MotorConstants k = derive_ax12_constants(p);
  // R = 12 V / 1.5 A (e-manual stall point).
  EXPECT_DOUBLE_EQ(k.resistance_ohm, 8.0);
  // Stall at 12 V: K·V/R − τ_c = 1.5 N·m.
  EXPECT_NEAR(k.torque_constant_Nm_per_A * 12.0 / 8.0 - k.coulomb_friction_Nm, 1.5, 1e-12);
  // No load at 12 V: ω0 = (K·V/R − τ_c) / (K·k_e/R + b_v) = 59 rpm.
  const double omega0 = (k.torque_constant_Nm_per_A * 12.0 / 8.0 - k.coulomb_friction_Nm) /
                        (k.emf_damping_Nm_s_per_rad + p.viscous_friction_Nm_s_per_rad);
  EXPECT_NEAR(omega0 / kRpm, 59.0, 1e-9);
  // DESIGN §6: back-EMF ≈ 1.94 V·s/rad (12 V / 6.18 rad/s, friction-free), efficiency ≈ 0.5.
  EXPECT_GT(k.back_emf_V_s_per_rad, 1.7);
  EXPECT_LT(k.back_emf_V_s_per_rad, 12.0 / (59.0 * kRpm));
  EXPECT_GT(k.gear_efficiency, 0.45);
  EXPECT_LT(k.gear_efficiency, 0.65);
  // Reflected inertia N²·J = 254² · 1e-7.
  EXPECT_NEAR(k.reflected_inertia_kg_m2, 254.0 * 254.0 * 1e-7, 1e-12);
}

TEST(Ax12ConstantsTest, RejectsBadParameters) {
  Ax12Parameters p;
  p.gear_friction_Nm = -0.1;
  EXPECT_THROW(derive_ax12_constants(p), SimError);
  p = Ax12Parameters{};
  p.stall_current_A = 0.0;
  EXPECT_THROW(Ax12Servo{p}, SimError);
  p = Ax12Parameters{};
  p.viscous_friction_Nm_s_per_rad = 1.0;  // friction eats the whole no-load point
  EXPECT_THROW(derive_ax12_constants(p), SimError);
  EXPECT_THROW(Ax12Servo(Ax12Parameters{}, JointMapping{0, 0.0}), SimError);
  Ax12Servo servo;
  EXPECT_THROW(servo.set_supply(-1.0, 0.0), SimError);
  try {
    p = Ax12Parameters{};
    p.gear_ratio = 0.5;
    derive_ax12_constants(p);
    FAIL() << "expected a SimError";
  } catch (const SimError& e) {
    EXPECT_NE(e.message().find("gear_ratio"), std::string::npos) << e.message();
  }
}

// e-manual (compliance slope): 7 levels with representative values 2, 4, ..., 128.
TEST(Ax12ControllerTest, ComplianceSlopeIsQuantisedToSevenLevels) {
  const std::vector<std::pair<int, int>> table = {
      {0, 2},   {3, 2},   {4, 4},   {7, 4},    {8, 8},     {15, 8},    {16, 16},   {31, 16},
      {32, 32}, {63, 32}, {64, 64}, {127, 64}, {128, 128}, {254, 128}, {255, 128}, {25, 16}};
  for (const auto& [value, steps] : table) {
    EXPECT_EQ(ax12_compliance_slope_steps(static_cast<std::uint8_t>(value)), steps) << value;
  }
}

// --- Speed and torque at 12 V (e-manual specifications) ---

// e-manual: no-load speed 59 rpm at 12 V, ±10 %.
TEST(Ax12ServoTest, NoLoadSpeedAt12Volts) {
  const double rpm = steady_speed_rpm(0.0, 0, 0.3, 0.6);
  std::cout << "[ measured ] no-load speed at 12 V: " << rpm << " rpm\n";
  EXPECT_NEAR(rpm, 59.0, 5.9);
}

// The controller's own rate (1 kHz) is independent of the physics step: at 0.5 ms steps it
// runs every other step and the no-load speed is the same.
TEST(Ax12ServoTest, HalfMillisecondPhysicsStepGivesTheSameSpeed) {
  const double rpm_1ms = steady_speed_rpm(0.0, 0, 0.3, 0.6);
  const double rpm_half = steady_speed_rpm(0.0, 0, 0.3, 0.6, kTicksPerMillisecond / 2);
  EXPECT_NEAR(rpm_half, rpm_1ms, 0.01 * rpm_1ms);
}

// e-manual: stall torque 1.5 N·m at 12 V, ±10 %.
TEST(Ax12ServoTest, StallTorqueAt12Volts) {
  const double torque = stall_torque_Nm(1023);
  std::cout << "[ measured ] stall torque at 12 V: " << torque << " N·m\n";
  EXPECT_NEAR(torque, 1.5, 0.15);
}

// A DC motor's speed falls linearly with load between the two datasheet points:
// ω(τ) = 59 rpm · (1 − τ / 1.5 N·m), checked at 0.5 and 1.0 N·m (±10 %), and the three measured
// speeds lie on one line (the middle one within 2 % of the mean of its neighbours).
TEST(Ax12ServoTest, SpeedFallsLinearlyWithLoad) {
  const double w0 = steady_speed_rpm(0.0, 0, 0.3, 0.6);
  const double w1 = steady_speed_rpm(0.5, 0, 0.3, 1.0);
  const double w2 = steady_speed_rpm(1.0, 0, 0.3, 1.2);
  std::cout << "[ measured ] speed at 0 / 0.5 / 1.0 N·m: " << w0 << " / " << w1 << " / " << w2
            << " rpm\n";
  EXPECT_NEAR(w1, 59.0 * (1.0 - 0.5 / 1.5), 0.1 * 59.0 * (1.0 - 0.5 / 1.5));
  EXPECT_NEAR(w2, 59.0 * (1.0 - 1.0 / 1.5), 0.1 * 59.0 * (1.0 - 1.0 / 1.5));
  EXPECT_NEAR(w1, 0.5 * (w0 + w2), 0.02 * w1);
}

// e-manual (Moving Speed): 0.111 rpm per step; 300 → 33.3 rpm, ±10 % (below the 59 rpm no-load
// speed, so the limit, not the motor, sets the speed).
TEST(Ax12ServoTest, MovingSpeed300LimitsTheSpeedTo33Rpm) {
  const double rpm = steady_speed_rpm(0.0, 300, 0.3, 1.0);
  std::cout << "[ measured ] moving speed 300: " << rpm << " rpm\n";
  EXPECT_NEAR(rpm, 33.3, 3.33);
}

// e-manual (Torque Limit): the output is limited to value/1023 of the maximum; 512 halves the
// stall torque (±10 %).
TEST(Ax12ServoTest, TorqueLimit512HalvesTheStallTorque) {
  const double full = stall_torque_Nm(1023);
  const double half = stall_torque_Nm(512);
  std::cout << "[ measured ] stall torque, torque limit 512: " << half << " N·m\n";
  EXPECT_NEAR(half / full, 0.5, 0.05);
}

// --- Position control ---

// A 60° step with the default compliance (margin 1, slope 32, punch 32) at 11.1 V settles inside
// the compliance margin: |goal − present| <= 1 step, and stays there.
TEST(Ax12ServoTest, SixtyDegreeStepSettlesInsideTheComplianceMargin) {
  Ax12Servo servo;  // 11.1 V default
  servo.set_commands(drive_to(512));
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(servo);
  rig.start();
  rig.run_until(0.3);
  const auto goal = static_cast<std::uint16_t>(512 + std::lround(60.0 * kDeg / kAx12RadPerStep));
  servo.set_commands(drive_to(goal));
  const double t_step = rig.time_s();
  double last_outside_s = t_step;
  double peak_rad = 0.0;
  rig.run_until(t_step + 2.0, [&] {
    const int error = static_cast<int>(goal) - static_cast<int>(servo.status().present_position);
    if (std::abs(error) > 1) last_outside_s = rig.time_s();
    peak_rad = std::max(peak_rad, rig.joint().position_rad);
  });
  const double settle_s = last_outside_s - t_step;
  std::cout << "[ measured ] 60° step: settles inside the margin after " << settle_s
            << " s, overshoot " << (peak_rad - ax12_angle_from_position(goal)) / kDeg << "°\n";
  EXPECT_LE(std::abs(static_cast<int>(goal) - static_cast<int>(servo.status().present_position)),
            1);
  EXPECT_LT(settle_s, 1.0);
  EXPECT_FALSE(servo.status().moving);
  // The travel itself at about no-load speed: 60° at 59 rpm · 11.1/12 takes ≈ 0.18 s.
  EXPECT_GT(settle_s, 0.15);
}

// The same run twice gives bit-identical trajectories (no randomness, no wall-clock).
TEST(Ax12ServoTest, Deterministic) {
  const auto run = [] {
    Ax12Servo servo;
    servo.set_commands(drive_to(700));
    HingeRig rig(kLoadInertia, 0.0);
    rig.attach(servo);
    rig.start();
    std::vector<double> trace;
    rig.run_until(0.5, [&] {
      trace.push_back(rig.joint().position_rad);
      trace.push_back(servo.temperature_c());
    });
    return trace;
  };
  EXPECT_EQ(run(), run());
}

// --- Sensing (e-manual control table) ---

// Present Position: 10 bits over 300° (0.29°/step), 512 at the joint's zero; the reading changes
// by one step every 300/1023°, in the mapping's direction, about its zero offset.
TEST(Ax12SensingTest, PresentPositionReadsIn029DegreeSteps) {
  EXPECT_EQ(ax12_position_from_angle(0.0), 512);
  EXPECT_EQ(ax12_position_from_angle(150.0 * kDeg), 1023);
  EXPECT_EQ(ax12_position_from_angle(-150.2 * kDeg), 0);  // 0.5 rounds up at −150.0°
  EXPECT_EQ(ax12_position_from_angle(-170.0 * kDeg), 0);
  EXPECT_EQ(ax12_position_from_angle(0.29 * kDeg), 513);

  for (const int direction : {1, -1}) {
    const double zero = 0.2;
    Ax12Parameters p;
    p.backlash_rad = 0.0;
    Ax12Servo servo(p, JointMapping{direction, zero});
    std::vector<double> change_angles_deg;
    int previous = -1;
    for (int i = 0; i <= 2000; ++i) {
      const double theta = (-3.0 + 0.003 * i) * kDeg;  // servo-frame sweep, 0.003° a sample
      servo.update(JointState{zero + direction * theta, 0.0}, 0.001);
      const int position = servo.status().present_position;
      EXPECT_EQ(position, ax12_position_from_angle(theta));
      if (previous >= 0 && position != previous) {
        EXPECT_EQ(position, previous + 1);
        change_angles_deg.push_back(theta / kDeg);
      }
      previous = position;
    }
    ASSERT_GE(change_angles_deg.size(), 15U);
    for (std::size_t i = 1; i < change_angles_deg.size(); ++i) {
      EXPECT_NEAR(change_angles_deg[i] - change_angles_deg[i - 1], 300.0 / 1023.0, 0.004);
    }
  }
}

// Present Speed: magnitude in 0.111 rpm units, bit 10 for clockwise; Present Voltage in 0.1 V.
TEST(Ax12SensingTest, PresentSpeedAndVoltageFormats) {
  Ax12Parameters p;
  p.backlash_rad = 0.0;
  Ax12Servo servo(p);
  const double omega = -1.0;  // rad/s, clockwise
  for (int i = 0; i < 10; ++i)
    servo.update(JointState{omega * 0.001 * i, omega}, 0.001);
  const int expected = static_cast<int>(std::lround(1.0 / kAx12RadPerSecondPerSpeedUnit));
  EXPECT_EQ(servo.status().present_speed, expected | 1024);
  EXPECT_EQ(servo.status().present_voltage_dv, 111);
}

// Present Load is the controller's output (its PWM duty), not the torque: at no load and full
// speed it reads 1023 while the output carries almost no torque.
TEST(Ax12SensingTest, PresentLoadIsTheControllerOutput) {
  Ax12Servo servo(at_12_volts());
  servo.set_commands(drive_to(1023));
  HingeRig rig(kLoadInertia, ax12_angle_from_position(10));
  rig.attach(servo);
  rig.start();
  rig.run_until(0.4);
  EXPECT_EQ(servo.status().present_load, 1023);               // counter-clockwise, full
  EXPECT_LT(std::abs(rig.world().joint_torque_Nm(0)), 0.05);  // true torque ≈ 0
  // Driving clockwise sets bit 10.
  servo.set_commands(drive_to(0));
  rig.run_until(0.45);
  EXPECT_EQ(servo.status().present_load, 1023 | 1024);
}

// The servo's voltage sags by R_source·I: stalled at 12 V behind 1 Ω, V = 12 / (1 + 1/8).
TEST(Ax12SensingTest, SupplyVoltageSagsWithCurrent) {
  Ax12Parameters p = at_12_volts();
  p.backlash_rad = 0.0;
  Ax12Servo servo(p);
  servo.set_supply(12.0, 1.0);
  servo.set_commands(drive_to(1023));
  for (int i = 0; i < 5; ++i)
    servo.update(JointState{0.0, 0.0}, 0.001);
  EXPECT_NEAR(servo.servo_voltage_V(), 12.0 / (1.0 + 1.0 / 8.0), 1e-9);
  EXPECT_EQ(servo.status().present_voltage_dv, 107);
  EXPECT_NEAR(servo.supply_current_A(), servo.servo_voltage_V() / 8.0, 1e-9);
  // Below the lowest limit voltage (6.0 V): input voltage alarm.
  servo.set_supply(5.0, 0.0);
  for (int i = 0; i < 3; ++i)
    servo.update(JointState{0.0, 0.0}, 0.001);
  EXPECT_NE(servo.status().alarm_bits & kAx12ErrorInputVoltage, 0);
}

// A goal outside the angle limits raises the angle-limit alarm; wheel mode (both limits 0)
// drives at the Moving Speed's output ratio, bit 10 clockwise.
TEST(Ax12ControllerTest, AngleLimitAlarmAndWheelMode) {
  Ax12Parameters p;
  p.backlash_rad = 0.0;
  Ax12Servo servo(p);
  Ax12Commands c = drive_to(900);
  c.ccw_angle_limit = 800;
  servo.set_commands(c);
  servo.update(JointState{0.0, 0.0}, 0.001);
  EXPECT_NE(servo.status().alarm_bits & kAx12ErrorAngleLimit, 0);
  c.cw_angle_limit = 0;
  c.ccw_angle_limit = 0;
  c.moving_speed = 1024 | 512;
  servo.set_commands(c);
  servo.update(JointState{0.0, 0.0}, 0.001);
  EXPECT_NEAR(servo.duty(), -512.0 / 1023.0, 1e-12);
  EXPECT_EQ(servo.status().alarm_bits & kAx12ErrorAngleLimit, 0);
}

// --- Thermal model, alarms and shutdown ---

struct StallRun {
  double shutdown_s = -1.0;
  double overload_s = -1.0;
  double overheat_s = -1.0;
};

// Stalls the servo (spring hold, goal far away) at 12 V for `duration_s`.
StallRun stall(Ax12Servo& servo, double duration_s, HingeRig& rig, LoadedActuator& loaded) {
  loaded.spring_Nm_per_rad = 100.0;
  loaded.spring_damping_Nm_s_per_rad = 4.0;
  StallRun run;
  rig.run_until(duration_s, [&] {
    const Ax12Status& s = servo.status();
    if (run.overload_s < 0 && (s.alarm_bits & kAx12ErrorOverload) != 0)
      run.overload_s = rig.time_s();
    if (run.overheat_s < 0 && (s.alarm_bits & kAx12ErrorOverheating) != 0) {
      run.overheat_s = rig.time_s();
    }
    if (run.shutdown_s < 0 && s.shut_down) run.shutdown_s = rig.time_s();
  });
  return run;
}

// Default Alarm Shutdown (0x24: overheating, overload): a stalled servo raises the overload
// alarm after the documented 1 s and shuts down (torque limit 0): its torque drops to zero.
TEST(Ax12AlarmTest, StalledServoShutsDownOnOverload) {
  Ax12Servo servo(at_12_volts());
  servo.set_commands(drive_to(1023));
  LoadedActuator loaded(servo);
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(loaded);
  rig.start();
  const StallRun run = stall(servo, 1.5, rig, loaded);
  std::cout << "[ measured ] stalled at 12 V: overload shutdown at " << run.shutdown_s << " s\n";
  EXPECT_NEAR(run.overload_s, 1.0, 0.05);  // saturated from t ≈ 0, stalled within ~20 ms
  EXPECT_DOUBLE_EQ(run.shutdown_s, run.overload_s);
  EXPECT_TRUE(servo.status().shut_down);
  EXPECT_NE(servo.status().alarm_bits & kAx12ErrorOverload, 0);
  EXPECT_EQ(servo.duty(), 0.0);
  EXPECT_EQ(servo.status().present_load, 0);
  // The spring has pushed the output back: the servo no longer carries the 1.5 N·m.
  EXPECT_LT(std::abs(loaded.external_torque_Nm(rig.joint())), 0.1);
  EXPECT_GT(servo.temperature_c(), servo.parameters().ambient_temperature_c + 1.0);
}

// The winding heats with I²R and cools to ambient through R_th (one node, τ = 150 s). With only
// overheating in Alarm Shutdown, the overload alarm shows but does not shut down; the servo
// shuts down when the reading exceeds the 70 °C limit, at
//   t = −τ·ln(1 − (70.5 °C − 25 °C) / (I²·R·R_th)),  I = 12 V / 8 Ω  (±5 %),
// and cools afterwards.
TEST(Ax12AlarmTest, StalledServoHeatsAndShutsDownOnOverheating) {
  Ax12Servo servo(at_12_volts());
  Ax12Commands c = drive_to(1023);
  c.alarm_shutdown = kAx12ErrorOverheating;
  servo.set_commands(c);
  LoadedActuator loaded(servo);
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(loaded);
  rig.start();
  const StallRun run = stall(servo, 40.0, rig, loaded);
  const Ax12Parameters& p = servo.parameters();
  const double power_W = 1.5 * 1.5 * 8.0;
  const double expected_s =
      -p.thermal_time_constant_s *
      std::log(1.0 - (70.5 - p.ambient_temperature_c) / (power_W * p.thermal_resistance_K_per_W));
  std::cout << "[ measured ] stalled at 12 V: overheating shutdown at " << run.shutdown_s
            << " s (model " << expected_s << " s)\n";
  EXPECT_NEAR(run.overload_s, 1.0, 0.05);
  EXPECT_NEAR(run.shutdown_s, expected_s, 0.05 * expected_s);
  EXPECT_DOUBLE_EQ(run.overheat_s, run.shutdown_s);
  EXPECT_TRUE(servo.status().shut_down);
  EXPECT_EQ(servo.status().alarm_bits & kAx12ErrorOverheating, kAx12ErrorOverheating);
  const double hot_c = servo.temperature_c();
  rig.run_until(70.0);
  EXPECT_LT(servo.temperature_c(), hot_c - 5.0);
  // The peak is the temperature the shutdown fired at (the reading rounds above 70 °C), kept
  // while the winding cools.
  EXPECT_NEAR(servo.peak_temperature_c(), 70.5, 0.05);
  EXPECT_GT(servo.peak_temperature_c(), hot_c);
}

// Alarm Shutdown 0: the alarms show, the servo keeps driving.
TEST(Ax12AlarmTest, NoShutdownWhenAlarmShutdownIsZero) {
  Ax12Servo servo(at_12_volts());
  Ax12Commands c = drive_to(1023);
  c.alarm_shutdown = 0;
  servo.set_commands(c);
  LoadedActuator loaded(servo);
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(loaded);
  rig.start();
  const StallRun run = stall(servo, 35.0, rig, loaded);
  EXPECT_LT(run.shutdown_s, 0.0);
  EXPECT_GT(run.overheat_s, 0.0);
  EXPECT_EQ(servo.status().alarm_bits & (kAx12ErrorOverheating | kAx12ErrorOverload),
            kAx12ErrorOverheating | kAx12ErrorOverload);
  EXPECT_DOUBLE_EQ(servo.duty(), 1.0);
}

// The shutdown handshake: torque stays off until the firmware has mirrored torque limit 0 and
// the user has written a non-zero torque limit again; a stale non-zero value does not clear it.
TEST(Ax12AlarmTest, ShutdownClearsWhenTheTorqueLimitIsWrittenAgain) {
  Ax12Servo servo(at_12_volts());
  Ax12Commands c = drive_to(1023);
  servo.set_commands(c);
  LoadedActuator loaded(servo);
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(loaded);
  rig.start();
  stall(servo, 1.2, rig, loaded);
  ASSERT_TRUE(servo.status().shut_down);
  servo.set_commands(c);  // a stale register image: still shut down
  rig.run_until(1.25);
  EXPECT_TRUE(servo.status().shut_down);
  EXPECT_EQ(servo.duty(), 0.0);
  c.torque_limit = 0;  // the firmware mirrors the shutdown
  servo.set_commands(c);
  rig.run_until(1.3);
  EXPECT_TRUE(servo.status().shut_down);
  c.torque_limit = 1023;  // the user writes the torque limit again
  servo.set_commands(c);
  rig.run_until(1.35);
  EXPECT_FALSE(servo.status().shut_down);
  EXPECT_DOUBLE_EQ(servo.duty(), 1.0);
  EXPECT_EQ(servo.status().alarm_bits & kAx12ErrorOverload, 0);
  // Still stalled: the overload detector fires again a second later.
  stall(servo, 2.5, rig, loaded);
  EXPECT_TRUE(servo.status().shut_down);
}

// --- Backlash ---

// With the torque off the gear train is held by its friction and the output swings across the
// backlash gap: reversing a small external torque (between the output's own friction and the
// total) moves the output by
// the documented backlash (1°, ±10 %), and Present Position by about 1° / 0.29° steps.
TEST(Ax12BacklashTest, FreePlayOnReversalIsTheBacklash) {
  Ax12Servo servo;  // torque off by default
  LoadedActuator loaded(servo);
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(loaded);
  rig.start();
  loaded.load_Nm = 0.035;  // above the output's 0.02, below the total 0.05 N·m friction
  rig.run_until(0.5);
  const double q_plus = rig.joint().position_rad;
  const int pos_plus = servo.status().present_position;
  EXPECT_TRUE(servo.gear_engaged());
  loaded.load_Nm = -0.035;
  rig.run_until(1.0);
  const double q_minus = rig.joint().position_rad;
  const int pos_minus = servo.status().present_position;
  loaded.load_Nm = 0.035;
  rig.run_until(1.5);
  const double q_plus_again = rig.joint().position_rad;
  const double backlash = servo.parameters().backlash_rad;
  std::cout << "[ measured ] free play on reversal: " << (q_plus - q_minus) / kDeg << "°\n";
  EXPECT_NEAR(q_plus - q_minus, backlash, 0.1 * backlash);
  EXPECT_NEAR(q_plus_again - q_minus, backlash, 0.1 * backlash);
  EXPECT_NEAR(pos_plus - pos_minus, backlash / kAx12RadPerStep, 1.0);
  // A torque above the friction turns the whole gear train.
  loaded.load_Nm = 0.2;
  rig.run_until(2.0);
  EXPECT_GT(rig.joint().position_rad - q_plus_again, 10.0 * backlash);
}

// Driven, the gear presses the output on the face of the direction it drives; on a reversal of
// the goal it crosses the gap to the other face before the output follows.
TEST(Ax12BacklashTest, GearChangesFaceOnReversal) {
  Ax12Servo servo;
  servo.set_commands(drive_to(700));
  HingeRig rig(kLoadInertia, 0.0);
  rig.attach(servo);
  rig.start();
  const double half = 0.5 * servo.parameters().backlash_rad;
  rig.run_until(0.1);  // accelerating counter-clockwise
  EXPECT_TRUE(servo.gear_engaged());
  EXPECT_NEAR(servo.backlash_offset_rad(), -half, 1e-12);
  servo.set_commands(drive_to(300));
  bool crossed = false;
  rig.run_until(0.25, [&] { crossed = crossed || !servo.gear_engaged(); });
  EXPECT_TRUE(crossed);
  EXPECT_LT(rig.joint().velocity_rad_s, -1.0);  // now driving clockwise
  EXPECT_TRUE(servo.gear_engaged());
  EXPECT_NEAR(servo.backlash_offset_rad(), half, 1e-12);
}

}  // namespace
}  // namespace bunnysim
