// The Dynamixel AX-12+ servo: its firmware's position controller, a DC motor behind a 254:1
// gearbox with friction and backlash, its sensing and its thermal model (docs/servos.md gives
// every parameter with its source, the algorithms and what is left out).
//
// Inputs:  the control-table values the firmware passes down (set_commands, Ax12Commands), the
//          supply (set_supply), and the joint's state once per physics step (update).
// Outputs: the torque and implicit friction the joint sees (ActuatorOutput), the rotor inertia
//          reflected to the joint (reflected_inertia_kg_m2), and the read-only control-table
//          values the firmware reports (status(), Ax12Status).
//
// The model works in the servo's own frame (position increasing counter-clockwise seen from the
// horn, DESIGN §5, e-manual) and converts to the joint through a JointMapping. Everything is
// deterministic: no random numbers, no wall-clock; the firmware's controller runs on its own
// schedule of integer nanoseconds inside update().
#pragma once

#include <cstdint>
#include <numbers>

#include "sim/actuators/ax12_registers.h"
#include "sim/actuators/servo_mapping.h"
#include "sim/physics/actuator.h"

namespace bunnysim {

/// One AX-12+ position step: 300° over 1023 steps (e-manual: 0–1023 over 0–300°, 0.29°/step).
inline constexpr double kAx12RadPerStep = 300.0 / 1023.0 * std::numbers::pi / 180.0;
/// One unit of Moving Speed and Present Speed: 0.111 rpm (e-manual, addr 32 and 38).
inline constexpr double kAx12RadPerSecondPerSpeedUnit = 0.111 * 2.0 * std::numbers::pi / 60.0;
/// Position that reads the joint's zero (the centre of the 10-bit range).
inline constexpr int kAx12CentrePosition = 512;

/// Every physical constant of the model. Defaults: the e-manual's figures where it gives them,
/// estimates (docs/servos.md, "Parameters") where it does not. All torques, speeds and inertias
/// are referred to the output shaft unless the name says motor.
struct Ax12Parameters {
  // Datasheet figures (ROBOTIS AX-12+/AX-12A e-manual, "Specifications").
  double rated_voltage_V = 12.0;    ///< voltage of the stall and no-load figures
  double stall_torque_Nm = 1.5;     ///< at rated voltage
  double stall_current_A = 1.5;     ///< at rated voltage
  double no_load_speed_rpm = 59.0;  ///< at rated voltage
  double gear_ratio = 254.0;

  // Estimates (docs/servos.md).
  double gear_friction_Nm = 0.03;    ///< Coulomb, gear train (the motor side of the backlash)
  double output_friction_Nm = 0.02;  ///< Coulomb, output bushing and potentiometer wiper
  double viscous_friction_Nm_s_per_rad = 0.008;          ///< gear train, output-referred
  double backlash_rad = 1.0 * std::numbers::pi / 180.0;  ///< total free play at the output
  double rotor_inertia_kg_m2 = 1.0e-7;                   ///< rotor and pinion, about the motor axis
  double thermal_resistance_K_per_W = 15.0;              ///< winding to ambient
  double thermal_time_constant_s = 150.0;                ///< R_th · C_th
  double ambient_temperature_c = 25.0;

  // Supply (the scene's): the voltage at the source and its internal resistance.
  double supply_voltage_V = 11.1;      ///< e-manual: recommended 11.1 V (3-cell Li-Po)
  double source_resistance_ohm = 0.0;  ///< 0: an ideal source, no sag

  // Firmware (docs/servos.md, "Controller").
  double control_period_s = 0.001;       ///< the controller's internal rate: 1 kHz
  double overload_time_s = 1.0;          ///< saturated and stalled this long: overload alarm
  double overload_speed_fraction = 0.1;  ///< "stalled": below this fraction of no-load speed

  // Numerics: the slope of the implicit Coulomb friction (stiction) below its bound.
  double stiction_damping_Nm_s_per_rad = 100.0;
};

/// Motor constants derived from Ax12Parameters (docs/servos.md, "Derived constants").
struct Ax12MotorConstants {
  double resistance_ohm = 0.0;            ///< R = V_rated / I_stall (winding + driver)
  double coulomb_friction_Nm = 0.0;       ///< τ_c = gear + output friction
  double torque_constant_Nm_per_A = 0.0;  ///< K = η·k_e = (τ_stall + τ_c) / I_stall
  double back_emf_V_s_per_rad = 0.0;      ///< k_e, from the no-load point
  double gear_efficiency = 0.0;           ///< η = K / k_e
  double emf_damping_Nm_s_per_rad = 0.0;  ///< K·k_e / R
  double no_load_current_A = 0.0;         ///< (τ_c + b_v·ω0) / K
  double reflected_inertia_kg_m2 = 0.0;   ///< N² · J_rotor
  double thermal_capacity_J_per_K = 0.0;  ///< τ_th / R_th
  double no_load_speed_rad_s = 0.0;       ///< ω0 at rated voltage
};

/// Derives the motor constants. Throws SimError when a parameter is out of range or the
/// figures are inconsistent (a gear efficiency outside (0, 1], a non-positive back-EMF).
Ax12MotorConstants derive_ax12_constants(const Ax12Parameters& params);

/// The compliance slope the firmware uses for a register value: the e-manual's 7 levels,
/// 0–3 → 2, 4–7 → 4, 8–15 → 8, 16–31 → 16, 32–63 → 32, 64–127 → 64, 128–255 → 128 (steps).
int ax12_compliance_slope_steps(std::uint8_t register_value);

/// Present Position for a servo-frame angle: round(512 + θ / step), clamped to 0..1023.
std::uint16_t ax12_position_from_angle(double servo_angle_rad);
/// Servo-frame angle of a position value: (position − 512) · step.
double ax12_angle_from_position(double position);

class Ax12Servo : public Actuator {
 public:
  /// Builds the servo with the torque off and the firmware's default control table
  /// (Ax12Commands{}). Throws SimError when `params` are invalid (derive_ax12_constants) or the
  /// mapping's direction is not ±1.
  explicit Ax12Servo(const Ax12Parameters& params = {}, JointMapping mapping = {});

  /// The control table as the firmware now holds it; takes effect at the controller's next tick.
  /// Shutdown handshake (docs/servos.md, "Alarms"): once status().shut_down is set the model
  /// applies no torque until it has received torque_limit == 0 (the firmware mirroring the
  /// shutdown into its register) followed by torque_limit > 0 (the user writing it again).
  void set_commands(const Ax12Commands& commands);
  [[nodiscard]] const Ax12Commands& commands() const { return commands_; }
  /// The read-only control-table values, as of the controller's last tick.
  [[nodiscard]] const Ax12Status& status() const { return status_; }

  /// The supply at the source (V) and its internal resistance (Ω); the servo's own voltage sags
  /// by R_source × its supply current. Throws SimError on negative or non-finite values.
  void set_supply(double voltage_V, double source_resistance_ohm);

  ActuatorOutput update(const JointState& state, double dt_s) override;
  [[nodiscard]] double reflected_inertia_kg_m2() const override {
    return constants_.reflected_inertia_kg_m2;
  }

  // Ground truth, for recording and tests (the firmware reports only status()).
  [[nodiscard]] const Ax12Parameters& parameters() const { return params_; }
  [[nodiscard]] const Ax12MotorConstants& constants() const { return constants_; }
  [[nodiscard]] const JointMapping& mapping() const { return mapping_; }
  /// Controller output (PWM duty), −1..1 in the servo frame (positive: counter-clockwise).
  [[nodiscard]] double duty() const { return duty_; }
  /// Motor current over the last step (A); positive drives counter-clockwise.
  [[nodiscard]] double motor_current_A() const { return motor_current_A_; }
  /// Current drawn from the supply over the last step (A).
  [[nodiscard]] double supply_current_A() const { return supply_current_A_; }
  /// Voltage at the servo's terminals over the last step (V).
  [[nodiscard]] double servo_voltage_V() const { return servo_voltage_V_; }
  /// Winding temperature (°C), before the firmware's rounding.
  [[nodiscard]] double temperature_c() const { return temperature_c_; }
  /// Highest winding temperature since construction (°C).
  [[nodiscard]] double peak_temperature_c() const { return peak_temperature_c_; }
  /// True while the gear train touches the output (false while crossing the backlash gap).
  [[nodiscard]] bool gear_engaged() const { return engaged_; }
  /// Output angle minus the gear train's (output-referred) angle, within ±backlash/2 (rad).
  [[nodiscard]] double backlash_offset_rad() const { return theta_out_rad_ - theta_gear_rad_; }

 private:
  void control_tick(double theta_rad, double omega_rad_s, std::int64_t elapsed_ns);
  [[nodiscard]] double torque_limit_fraction() const;
  [[nodiscard]] bool wheel_mode() const {
    return commands_.cw_angle_limit == 0 && commands_.ccw_angle_limit == 0;
  }

  Ax12Parameters params_;
  Ax12MotorConstants constants_;
  JointMapping mapping_;
  Ax12Commands commands_;
  Ax12Status status_;

  // Time, in integer nanoseconds of the servo's own clock (its first update is at 0).
  std::int64_t time_ns_ = 0;
  std::int64_t next_control_ns_ = 0;
  std::int64_t last_control_ns_ = 0;
  std::int64_t control_period_ns_ = 0;

  // Firmware state.
  double duty_ = 0.0;       // held between controller ticks (zero-order hold)
  bool bridge_on_ = false;  // H-bridge driving (torque on, limit > 0)
  bool setpoint_valid_ = false;
  double setpoint_steps_ = 0.0;  // moving-speed profile, in position steps
  bool have_last_theta_ = false;
  double last_theta_rad_ = 0.0;  // potentiometer angle at the last tick (speed estimate)
  double overload_timer_s_ = 0.0;
  bool shut_down_ = false;
  bool shutdown_acknowledged_ = false;
  std::uint8_t latched_alarms_ = 0;

  // Electrical and thermal state.
  double supply_voltage_V_ = 0.0;
  double source_resistance_ohm_ = 0.0;
  double servo_voltage_V_ = 0.0;
  double motor_current_A_ = 0.0;
  double supply_current_A_ = 0.0;
  std::uint32_t shutdown_count_ = 0;  ///< shutdowns fired (Ax12Status::shutdown_count)
  double temperature_c_ = 0.0;
  double peak_temperature_c_ = 0.0;

  // Gear train and backlash (servo frame, output-referred).
  bool initialized_ = false;
  bool engaged_ = true;
  int face_ = 1;                 // +1: the gear pushes the output positively, −1: negatively
  double theta_out_rad_ = 0.0;   // output angle at the last update
  double theta_gear_rad_ = 0.0;  // gear train angle
  double omega_gear_rad_s_ = 0.0;

  ActuatorOutput last_output_;
};

}  // namespace bunnysim
