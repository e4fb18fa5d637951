#include "sim/actuators/ax12_servo.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "sim/core/error.h"

namespace bunnysim {
namespace {

constexpr double kFullScale = 1023.0;  // 10-bit register full scale (torque, punch, load)
constexpr std::uint16_t kDirectionBit = 1U << 10U;
// A contact between gear and output opens only when the torque it would have to carry is at
// least this far on the wrong side (N·m): a small hysteresis against solver noise.
constexpr double kContactHysteresisNm = 1e-3;

[[noreturn]] void fail(const std::string& message) {
  ErrorContext context;
  context.component = "ax12";
  throw SimError(message, context);
}

void require(bool ok, const char* name, double value, const char* expected) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream out;
  out << "Ax12Parameters." << name << " must be " << expected << " (got " << value << ")";
  fail(out.str());
}

double sign(double x) {
  return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}

// 10-bit magnitude with bit 10 set for the clockwise (negative) direction.
std::uint16_t signed_register(double value) {
  const double magnitude = std::min(std::round(std::abs(value)), kFullScale);
  auto out = static_cast<std::uint16_t>(magnitude);
  if (value < 0.0 && out != 0) out = static_cast<std::uint16_t>(out | kDirectionBit);
  return out;
}

}  // namespace

Ax12MotorConstants derive_ax12_constants(const Ax12Parameters& p) {
  require(p.rated_voltage_V > 0.0, "rated_voltage_V", p.rated_voltage_V, "> 0");
  require(p.stall_torque_Nm > 0.0, "stall_torque_Nm", p.stall_torque_Nm, "> 0");
  require(p.stall_current_A > 0.0, "stall_current_A", p.stall_current_A, "> 0");
  require(p.no_load_speed_rpm > 0.0, "no_load_speed_rpm", p.no_load_speed_rpm, "> 0");
  require(p.gear_ratio >= 1.0, "gear_ratio", p.gear_ratio, ">= 1");
  require(p.gear_friction_Nm >= 0.0, "gear_friction_Nm", p.gear_friction_Nm, ">= 0");
  require(p.output_friction_Nm >= 0.0, "output_friction_Nm", p.output_friction_Nm, ">= 0");
  require(p.viscous_friction_Nm_s_per_rad >= 0.0, "viscous_friction_Nm_s_per_rad",
          p.viscous_friction_Nm_s_per_rad, ">= 0");
  require(p.backlash_rad >= 0.0 && p.backlash_rad < 0.2, "backlash_rad", p.backlash_rad,
          "in [0, 0.2)");
  require(p.rotor_inertia_kg_m2 > 0.0, "rotor_inertia_kg_m2", p.rotor_inertia_kg_m2, "> 0");
  require(p.thermal_resistance_K_per_W > 0.0, "thermal_resistance_K_per_W",
          p.thermal_resistance_K_per_W, "> 0");
  require(p.thermal_time_constant_s > 0.0, "thermal_time_constant_s", p.thermal_time_constant_s,
          "> 0");
  require(p.ambient_temperature_c > -273.15, "ambient_temperature_c", p.ambient_temperature_c,
          "> -273.15");
  require(p.supply_voltage_V >= 0.0, "supply_voltage_V", p.supply_voltage_V, ">= 0");
  require(p.source_resistance_ohm >= 0.0, "source_resistance_ohm", p.source_resistance_ohm, ">= 0");
  require(p.control_period_s >= 1e-6 && p.control_period_s <= 0.1, "control_period_s",
          p.control_period_s, "in [1e-6, 0.1] s");
  require(p.overload_time_s > 0.0, "overload_time_s", p.overload_time_s, "> 0");
  require(p.overload_speed_fraction > 0.0 && p.overload_speed_fraction < 1.0,
          "overload_speed_fraction", p.overload_speed_fraction, "in (0, 1)");
  require(p.stiction_damping_Nm_s_per_rad > 0.0, "stiction_damping_Nm_s_per_rad",
          p.stiction_damping_Nm_s_per_rad, "> 0");

  Ax12MotorConstants k;
  k.no_load_speed_rad_s = p.no_load_speed_rpm * 2.0 * std::numbers::pi / 60.0;
  // Stall: ω = 0, I = V/R, τ_stall = K·I_stall − τ_c.
  k.coulomb_friction_Nm = p.gear_friction_Nm + p.output_friction_Nm;
  k.resistance_ohm = p.rated_voltage_V / p.stall_current_A;
  k.torque_constant_Nm_per_A = (p.stall_torque_Nm + k.coulomb_friction_Nm) / p.stall_current_A;
  // No load: K·(V − k_e·ω0)/R = τ_c + b_v·ω0, solved for k_e.
  const double friction_at_no_load_Nm =
      k.coulomb_friction_Nm + p.viscous_friction_Nm_s_per_rad * k.no_load_speed_rad_s;
  k.no_load_current_A = friction_at_no_load_Nm / k.torque_constant_Nm_per_A;
  k.back_emf_V_s_per_rad =
      (p.rated_voltage_V - k.resistance_ohm * k.no_load_current_A) / k.no_load_speed_rad_s;
  if (!(k.back_emf_V_s_per_rad > 0.0)) {
    fail("Ax12Parameters: friction at the no-load point (" +
         std::to_string(friction_at_no_load_Nm) +
         " N·m) leaves no back-EMF; expected friction well below the stall torque");
  }
  k.gear_efficiency = k.torque_constant_Nm_per_A / k.back_emf_V_s_per_rad;
  if (!(k.gear_efficiency > 0.0 && k.gear_efficiency <= 1.0)) {
    fail("Ax12Parameters: stall and no-load figures give a gear efficiency of " +
         std::to_string(k.gear_efficiency) + " (expected in (0, 1])");
  }
  k.emf_damping_Nm_s_per_rad =
      k.torque_constant_Nm_per_A * k.back_emf_V_s_per_rad / k.resistance_ohm;
  k.reflected_inertia_kg_m2 = p.gear_ratio * p.gear_ratio * p.rotor_inertia_kg_m2;
  // The back-EMF damping is applied explicitly: stable while b·dt/J_r stays well below 2 at the
  // longest physics step (1 ms). Ask for b·1 ms/J_r <= 1.
  if (k.emf_damping_Nm_s_per_rad * 1e-3 > k.reflected_inertia_kg_m2) {
    fail("Ax12Parameters: reflected inertia " + std::to_string(k.reflected_inertia_kg_m2) +
         " kg·m² is too small for the back-EMF damping " +
         std::to_string(k.emf_damping_Nm_s_per_rad) +
         " N·m·s/rad (expected gear_ratio²·rotor_inertia >= damping × 1 ms)");
  }
  k.thermal_capacity_J_per_K = p.thermal_time_constant_s / p.thermal_resistance_K_per_W;
  return k;
}

int ax12_compliance_slope_steps(std::uint8_t register_value) {
  if (register_value < 4) return 2;
  int steps = 4;
  while (steps < 128 && register_value >= 2 * steps)
    steps *= 2;
  return steps;
}

std::uint16_t ax12_position_from_angle(double servo_angle_rad) {
  const double position = kAx12CentrePosition + servo_angle_rad / kAx12RadPerStep;
  return static_cast<std::uint16_t>(std::clamp(std::round(position), 0.0, kFullScale));
}

double ax12_angle_from_position(double position) {
  return (position - kAx12CentrePosition) * kAx12RadPerStep;
}

Ax12Servo::Ax12Servo(const Ax12Parameters& params, JointMapping mapping)
    : params_(params), constants_(derive_ax12_constants(params)), mapping_(mapping) {
  if (mapping_.direction != 1 && mapping_.direction != -1) {
    fail("Ax12Servo: direction must be +1 or -1 (got " + std::to_string(mapping_.direction) + ")");
  }
  if (!std::isfinite(mapping_.zero_offset_rad)) fail("Ax12Servo: zero offset must be finite");
  control_period_ns_ = std::llround(params_.control_period_s * 1e9);
  supply_voltage_V_ = params_.supply_voltage_V;
  source_resistance_ohm_ = params_.source_resistance_ohm;
  servo_voltage_V_ = supply_voltage_V_;
  temperature_c_ = params_.ambient_temperature_c;
  peak_temperature_c_ = temperature_c_;
  status_.present_voltage_dv =
      static_cast<std::uint8_t>(std::clamp(std::round(servo_voltage_V_ * 10.0), 0.0, 255.0));
  status_.present_temperature_c =
      static_cast<std::uint8_t>(std::clamp(std::round(temperature_c_), 0.0, 255.0));
}

void Ax12Servo::set_commands(const Ax12Commands& commands) {
  // Shutdown handshake: the firmware mirrors the shutdown as torque limit 0; a later non-zero
  // torque limit (the user writing it again) restores torque.
  if (shut_down_) {
    if (commands.torque_limit == 0) {
      shutdown_acknowledged_ = true;
    } else if (shutdown_acknowledged_) {
      shut_down_ = false;
      shutdown_acknowledged_ = false;
      latched_alarms_ = 0;
      overload_timer_s_ = 0.0;
    }
  }
  if (!commands.torque_enable) setpoint_valid_ = false;
  commands_ = commands;
}

void Ax12Servo::set_supply(double voltage_V, double source_resistance_ohm) {
  if (!(std::isfinite(voltage_V) && voltage_V >= 0.0)) {
    fail("Ax12Servo: supply voltage must be >= 0 V (got " + std::to_string(voltage_V) + ")");
  }
  if (!(std::isfinite(source_resistance_ohm) && source_resistance_ohm >= 0.0)) {
    fail("Ax12Servo: source resistance must be >= 0 ohm (got " +
         std::to_string(source_resistance_ohm) + ")");
  }
  supply_voltage_V_ = voltage_V;
  source_resistance_ohm_ = source_resistance_ohm;
}

double Ax12Servo::torque_limit_fraction() const {
  if (shut_down_) return 0.0;
  return std::min(commands_.torque_limit, commands_.max_torque) / kFullScale;
}

// One tick of the firmware: sense, compute the duty, detect alarms, shut down.
void Ax12Servo::control_tick(double theta_rad, double omega_rad_s, std::int64_t elapsed_ns) {
  const Ax12Commands& c = commands_;

  // Sensing: potentiometer on the output shaft, 10-bit ADC; speed from its change over the
  // last tick.
  const std::uint16_t present = ax12_position_from_angle(theta_rad);
  double speed_rad_s = omega_rad_s;
  if (have_last_theta_ && elapsed_ns > 0) {
    speed_rad_s = (theta_rad - last_theta_rad_) / (static_cast<double>(elapsed_ns) * 1e-9);
  }
  last_theta_rad_ = theta_rad;
  have_last_theta_ = true;
  const double dt_s = static_cast<double>(elapsed_ns) * 1e-9;

  // Controller output (duty).
  const double limit = torque_limit_fraction();
  double duty = 0.0;
  bool moving = false;
  if (!c.torque_enable) {
    setpoint_valid_ = false;
  } else if (wheel_mode()) {
    // Wheel mode: Moving Speed is the output ratio, bit 10 the direction (1 = clockwise).
    setpoint_valid_ = false;
    const double ratio = (c.moving_speed & 0x3FFU) / kFullScale;
    const double direction = (c.moving_speed & kDirectionBit) != 0 ? -1.0 : 1.0;
    duty = direction * std::min(ratio, limit);
    moving = duty != 0.0;
  } else {
    // Joint mode: the goal within the angle limits, approached at the moving speed.
    const double lo = std::min(c.cw_angle_limit, c.ccw_angle_limit);
    const double hi = std::max(c.cw_angle_limit, c.ccw_angle_limit);
    const double goal = std::clamp(static_cast<double>(c.goal_position & 0x3FFU), lo, hi);
    if (!setpoint_valid_) {
      setpoint_steps_ = present;
      setpoint_valid_ = true;
    }
    const int cw_slope = ax12_compliance_slope_steps(c.cw_compliance_slope);
    const int ccw_slope = ax12_compliance_slope_steps(c.ccw_compliance_slope);
    const unsigned speed = c.moving_speed & 0x3FFU;
    if (speed == 0) {
      setpoint_steps_ = goal;  // no speed control: the goal itself
    } else {
      const double step =
          speed * kAx12RadPerSecondPerSpeedUnit / kAx12RadPerStep * std::max(dt_s, 0.0);
      setpoint_steps_ += std::clamp(goal - setpoint_steps_, -step, step);
      // Anti-windup: the profile never leads the output by more than the saturation distance.
      const double lead = std::max(c.cw_compliance_margin, c.ccw_compliance_margin) +
                          std::max(cw_slope, ccw_slope) + 1.0;
      setpoint_steps_ = std::clamp(setpoint_steps_, present - lead, present + lead);
    }
    // Compliance: error > 0 means the output is clockwise of the target (CW margin and slope)
    // and the servo drives counter-clockwise.
    const double error = setpoint_steps_ - present;
    const double margin = error > 0.0 ? c.cw_compliance_margin : c.ccw_compliance_margin;
    const double slope = error > 0.0 ? cw_slope : ccw_slope;
    const double magnitude = std::abs(error);
    if (magnitude > margin) {
      const double punch = std::min(std::min<double>(c.punch, kFullScale) / kFullScale, limit);
      const double ramp = punch + (limit - punch) * (magnitude - margin) / slope;
      duty = sign(error) * std::min(ramp, limit);
    }
    moving = setpoint_steps_ != goal ||
             std::abs(goal - present) > std::max(c.cw_compliance_margin, c.ccw_compliance_margin);
  }
  bridge_on_ = c.torque_enable && limit > 0.0;
  if (!bridge_on_) duty = 0.0;

  // Overload: output saturated at the torque limit while the shaft hardly turns.
  const double no_load_rad_s =
      constants_.no_load_speed_rad_s * servo_voltage_V_ / params_.rated_voltage_V;
  const bool saturated = bridge_on_ && std::abs(duty) >= limit - 1e-12;
  const bool stalled = std::abs(speed_rad_s) < params_.overload_speed_fraction * no_load_rad_s;
  overload_timer_s_ = saturated && stalled ? overload_timer_s_ + dt_s : 0.0;

  // Sensed voltage and temperature, then the alarm conditions now present.
  const double voltage_dv = std::clamp(std::round(servo_voltage_V_ * 10.0), 0.0, 255.0);
  const double temperature = std::clamp(std::round(temperature_c_), 0.0, 255.0);
  std::uint8_t alarms = 0;
  if (voltage_dv < c.lowest_limit_voltage_dv || voltage_dv > c.highest_limit_voltage_dv) {
    alarms |= kAx12ErrorInputVoltage;
  }
  if (!wheel_mode() &&
      ((c.goal_position & 0x3FFU) < std::min(c.cw_angle_limit, c.ccw_angle_limit) ||
       (c.goal_position & 0x3FFU) > std::max(c.cw_angle_limit, c.ccw_angle_limit))) {
    alarms |= kAx12ErrorAngleLimit;
  }
  if (temperature > c.highest_limit_temperature_c) alarms |= kAx12ErrorOverheating;
  if (overload_timer_s_ >= params_.overload_time_s) alarms |= kAx12ErrorOverload;

  // Shutdown: an alarm listed in Alarm Shutdown sets the torque limit to 0.
  const auto shutdown_alarms = static_cast<std::uint8_t>(alarms & c.alarm_shutdown);
  if (!shut_down_ && shutdown_alarms != 0) {
    shut_down_ = true;
    shutdown_acknowledged_ = false;
    latched_alarms_ = shutdown_alarms;
    ++shutdown_count_;
  }
  if (shut_down_) {
    duty = 0.0;
    bridge_on_ = false;
    moving = false;
  }
  duty_ = duty;

  // The read-only control table.
  status_.present_position = present;
  status_.present_speed = signed_register(speed_rad_s / kAx12RadPerSecondPerSpeedUnit);
  status_.present_load = signed_register(duty * kFullScale);
  status_.present_voltage_dv = static_cast<std::uint8_t>(voltage_dv);
  status_.present_temperature_c = static_cast<std::uint8_t>(temperature);
  status_.moving = moving;
  status_.alarm_bits = static_cast<std::uint8_t>(alarms | latched_alarms_);
  status_.shut_down = shut_down_;
  status_.shutdown_count = shutdown_count_;
}

ActuatorOutput Ax12Servo::update(const JointState& state, double dt_s) {
  const std::int64_t dt_ns = std::llround(dt_s * 1e9);
  if (!(dt_ns > 0)) return last_output_;
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  const double d = mapping_.direction;
  const double theta = mapping_.servo_angle_rad(state.position_rad);
  const double omega = d * state.velocity_rad_s;
  const double half_gap = 0.5 * params_.backlash_rad;
  const double j_rotor = constants_.reflected_inertia_kg_m2;
  const double tau_gear = params_.gear_friction_Nm;
  const double tau_out = params_.output_friction_Nm;
  const double tau_total = constants_.coulomb_friction_Nm;
  const double b_v = params_.viscous_friction_Nm_s_per_rad;
  theta_out_rad_ = theta;

  // First call: the gear train sits in the middle of its gap (or engaged, without backlash).
  if (!initialized_) {
    initialized_ = true;
    theta_gear_rad_ = theta;
    omega_gear_rad_s_ = omega;
    engaged_ = half_gap == 0.0;
    face_ = 1;
  }

  // Friction the solver applied over the last step: clamp(−b·q̇_end, ±bound) (physics.md). While
  // it held the output still it balanced the other torques on it, so it tells which way the
  // output presses on the gear; saturated, the output was sliding.
  double friction_prev_Nm = 0.0;
  bool sliding = std::abs(omega) > 1e-6;
  if (last_output_.damping_Nm_s_per_rad > 0.0 && last_output_.damping_max_torque_Nm > 0.0) {
    const double bound = last_output_.damping_max_torque_Nm;
    friction_prev_Nm = std::clamp(-last_output_.damping_Nm_s_per_rad * omega, -bound, bound);
    sliding = last_output_.damping_Nm_s_per_rad * std::abs(omega) >= bound;
  }

  // Backlash: the gear train catches the output at either face of the gap; the impact is
  // inelastic. Merging the momenta takes the impulse J_r·(ω_gear − ω_out) on the output (whose
  // body already carries J_r, added by physics). When that impulse slows the output it is
  // applied implicitly, as a one-step raise of the friction bound (it cannot overshoot, whatever
  // the inertia on the other side of the joint); when it would speed the output up it is
  // dropped, and the gear simply takes the output's speed: an explicit impulse overshoots, and
  // grows, in a floating chain of parallel joints that all carry reflected inertia.
  double impact_Nm = 0.0;
  if (!engaged_) {
    const double offset = theta - theta_gear_rad_;
    if (offset <= -half_gap || offset >= half_gap) {
      face_ = offset <= -half_gap ? 1 : -1;
      engaged_ = true;
      const double momentum = j_rotor * (omega_gear_rad_s_ - omega);
      if (momentum * omega < 0.0) impact_Nm = std::abs(momentum) / dt;
    }
  }

  // The firmware's controller, on its own schedule (zero-order hold between its ticks).
  while (next_control_ns_ <= time_ns_) {
    control_tick(theta, omega, next_control_ns_ - last_control_ns_);
    last_control_ns_ = next_control_ns_;
    next_control_ns_ += control_period_ns_;
  }

  // Electrical: PWM duty u on an H-bridge; the motor sees u·V_servo, the supply u·I. The
  // servo's voltage sags by R_source·u·I (solved with the present speed).
  const double r = constants_.resistance_ohm;
  const double k_e = constants_.back_emf_V_s_per_rad;
  const double k_t = constants_.torque_constant_Nm_per_A;
  const double omega_motor = engaged_ ? omega : omega_gear_rad_s_;
  const double u = duty_;
  if (bridge_on_) {
    servo_voltage_V_ = (supply_voltage_V_ + source_resistance_ohm_ * u * k_e * omega_motor / r) /
                       (1.0 + source_resistance_ohm_ * u * u / r);
    motor_current_A_ = (u * servo_voltage_V_ - k_e * omega_motor) / r;
  } else {
    servo_voltage_V_ = supply_voltage_V_;  // coasting: the bridge is open
    motor_current_A_ = 0.0;
  }
  supply_current_A_ = u * motor_current_A_;
  const double drive_Nm = k_t * motor_current_A_;  // K·u·V/R − K·k_e·ω/R

  // Does the contact still carry torque of its face's sign? Quasi-static (the rotor's own
  // inertial torque neglected): sliding, the gear side's balance gives it; at rest, the torque
  // pressing the output (−load = drive + friction held) less what the output friction holds.
  if (engaged_ && half_gap > 0.0) {
    double contact_Nm = 0.0;
    if (sliding) {
      contact_Nm = drive_Nm - b_v * omega - tau_gear * sign(omega);
    } else {
      const double push_Nm = drive_Nm - b_v * omega + friction_prev_Nm;
      contact_Nm = push_Nm - std::clamp(push_Nm, -tau_out, tau_out);
    }
    if (face_ * contact_Nm < -kContactHysteresisNm) {
      engaged_ = false;
      theta_gear_rad_ = theta + face_ * half_gap;
      omega_gear_rad_s_ = omega;
    }
  }

  ActuatorOutput out;
  if (engaged_) {
    // Gear and output move as one: drive and viscous friction explicit (stable: the reflected
    // inertia bounds b·dt/I), all Coulomb friction implicit (true stiction).
    theta_gear_rad_ = theta + face_ * half_gap;
    omega_gear_rad_s_ = omega;
    out.torque_Nm = d * (drive_Nm - b_v * omega);
    if (tau_total + impact_Nm > 0.0) {
      out.damping_Nm_s_per_rad = params_.stiction_damping_Nm_s_per_rad;
      out.damping_max_torque_Nm = tau_total + impact_Nm;
    }
  } else {
    // Inside the gap: the output is free but for its own friction; the gear train (inertia J_r)
    // turns on its own, its linear part integrated implicitly, its Coulomb friction as a bounded
    // impulse (so that it sticks).
    const double b_lin = (bridge_on_ ? constants_.emf_damping_Nm_s_per_rad : 0.0) + b_v;
    const double tau_u = bridge_on_ ? k_t * u * servo_voltage_V_ / r : 0.0;
    const double denominator = 1.0 + dt * b_lin / j_rotor;
    const double omega_free = (omega_gear_rad_s_ + dt * tau_u / j_rotor) / denominator;
    const double coulomb_dv = dt * tau_gear / j_rotor / denominator;
    omega_gear_rad_s_ =
        std::abs(omega_free) <= coulomb_dv ? 0.0 : omega_free - sign(omega_free) * coulomb_dv;
    theta_gear_rad_ += omega_gear_rad_s_ * dt;
    if (tau_out > 0.0) {
      out.damping_Nm_s_per_rad = params_.stiction_damping_Nm_s_per_rad;
      out.damping_max_torque_Nm = tau_out;
    }
  }

  // Thermal: one node, I²R in, (T − T_ambient)/R_th out, integrated exactly over the step.
  const double power_W = motor_current_A_ * motor_current_A_ * r;
  const double steady_c =
      params_.ambient_temperature_c + power_W * params_.thermal_resistance_K_per_W;
  temperature_c_ =
      steady_c + (temperature_c_ - steady_c) * std::exp(-dt / params_.thermal_time_constant_s);
  peak_temperature_c_ = std::max(peak_temperature_c_, temperature_c_);

  time_ns_ += dt_ns;
  last_output_ = out;
  return out;
}

}  // namespace bunnysim
