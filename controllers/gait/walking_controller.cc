#include "controllers/gait/walking_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "controllers/gait/proprioception.h"
#include "sim/core/error.h"

namespace bunnysim {

namespace {

// AX-12+ position units (e-manual, Goal Position): 0..1023 over 300°, 512 at the centre.
constexpr double kRadPerStep = 300.0 / 1023.0 * std::numbers::pi / 180.0;
constexpr int kCentreStep = 512;
// Control-table addresses (e-manual).
constexpr std::uint8_t kAddrReturnDelay = 5;
constexpr std::uint8_t kAddrTorqueEnable = 24;
// Present Speed units (e-manual): 0.111 rpm; bit 10 set when turning clockwise (negative).
constexpr double kRadPerSecondPerSpeedUnit = 0.111 * 2.0 * std::numbers::pi / 60.0;
constexpr std::uint8_t kAddrComplianceMargin = 26;  // CW margin, CCW margin, CW slope, CCW slope
constexpr std::uint8_t kAddrGoalPosition = 30;
constexpr std::uint8_t kAddrPresentPosition = 36;  // position (2), speed (2), load (2), voltage
constexpr std::uint8_t kPresentBytes = 7;
constexpr std::uint8_t kAddrPunch = 48;
constexpr int kReadAttempts = 3;
// e-manual: 1.5 N·m stall torque at 12 V.
constexpr double kStallTorqueNm = 1.5;
constexpr double kRatedVoltageV = 12.0;

std::uint16_t goal_from_servo_angle(double servo_angle_rad) {
  const double steps = std::round(kCentreStep + servo_angle_rad / kRadPerStep);
  return static_cast<std::uint16_t>(std::clamp(steps, 0.0, 1023.0));
}

// Quintic blend 10s³ − 15s⁴ + 6s⁵: zero velocity and acceleration at both ends.
double blend(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

SimError config_error(const std::string& name, const std::string& message) {
  return SimError(message, ErrorContext{"", 0, 0, std::nullopt, name});
}

WalkPatternGenerator make_generator(const RobotModel& model, const WalkParams& params,
                                    const std::string& name) {
  try {
    WalkModel walk_model = walk_model_from_model(model);
    WalkParams resolved = walk_params_from_model(walk_model, params);
    return WalkPatternGenerator(std::move(walk_model), resolved);
  } catch (const SimError& error) {
    ErrorContext context = error.context();
    if (context.component.empty()) context.component = name;
    throw SimError(error.message(), context);
  }
}

}  // namespace

WalkingController::WalkingController(Simulator& sim, std::string name, BusMaster& master,
                                     const RobotModel& model, WalkingControllerConfig config)
    : Component(sim, std::move(name)),
      master_(master),
      config_(std::move(config)),
      generator_(make_generator(model, config_.params, this->name())),
      tick_(*this, this->name() + ".tick", Phase::kControl,
            ClockDomain::from_frequency("walk_control", 1.0 / config_.params.control_period_s),
            [this](std::int64_t edge) { tick(edge); }) {
  if (!(config_.crouch_s > 0.0) || !std::isfinite(config_.crouch_s)) {
    throw config_error(this->name(), "crouch_s must be > 0 s");
  }
  for (std::size_t i = 1; i < config_.schedule.size(); ++i) {
    if (config_.schedule[i].start < config_.schedule[i - 1].start) {
      throw config_error(this->name(), "the command schedule is not in time order (entry " +
                                           std::to_string(i) + ")");
    }
  }
  crouch_edges_ = std::max<std::int64_t>(
      1, std::llround(config_.crouch_s / generator_.params().control_period_s));

  // Every AX-12+ on the bus, in the model's joint order; the gait's stance for the ones it moves.
  const std::array<double, 14> stance = generator_.output().joint_angles();
  for (const int j : model.movable_joints()) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
    if (!joint.actuator || joint.actuator->type != ActuatorSpec::Type::kAx12a) continue;
    if (joint.actuator->bus_id < 0 || joint.actuator->bus_id > 253) continue;
    Servo servo;
    servo.joint = joint.name;
    servo.id = static_cast<std::uint8_t>(joint.actuator->bus_id);
    servo.direction = joint.actuator->direction;
    servo.zero_offset_rad = joint.actuator->zero_offset_rad;
    for (std::size_t k = 0; k < kWalkJointNames.size(); ++k) {
      if (joint.name == kWalkJointNames[k]) servo.walk_index = static_cast<int>(k);
    }
    if (servo.walk_index >= 0) servo.stance_rad = stance[static_cast<std::size_t>(servo.walk_index)];
    servos_.push_back(servo);
  }
  const std::size_t n = servos_.size();
  goals_.resize(n);
  settings_bytes_.resize(4 * n);
  punch_bytes_.resize(2 * n);
  torque_on_.assign(n, 1);
  entries_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Ax12GaitSettings& s = config_.servo;
    goals_[i].id = servos_[i].id;
    settings_bytes_[4 * i + 0] = s.compliance_margin;
    settings_bytes_[4 * i + 1] = s.compliance_margin;
    settings_bytes_[4 * i + 2] = s.compliance_slope;
    settings_bytes_[4 * i + 3] = s.compliance_slope;
    punch_bytes_[2 * i + 0] = static_cast<std::uint8_t>(s.punch & 0xFFU);
    punch_bytes_[2 * i + 1] = static_cast<std::uint8_t>(s.punch >> 8U);
  }
  tick_.start();
}

double WalkingController::start_angle_rad(const std::string& joint) const {
  return servo_of(joint).start_rad;
}

double WalkingController::goal_angle_rad(const std::string& joint) const {
  return servo_of(joint).goal_rad;
}

const WalkingController::Servo& WalkingController::servo_of(const std::string& joint) const {
  for (const Servo& servo : servos_) {
    if (servo.joint == joint) return servo;
  }
  throw config_error(name(), "no AX-12+ drives joint '" + joint + "'");
}

void WalkingController::start_up() {
  // Return delay 0 (the replies follow the READs at once: 12 READs take 2.2 ms instead of 8 ms),
  // compliance and punch, then torque on: each servo holds its first reported position.
  const std::size_t n = servos_.size();
  if (config_.sense_legs) {
    static constexpr std::uint8_t kZero = 0;
    for (std::size_t i = 0; i < n; ++i)
      entries_[i] = {servos_[i].id, {&kZero, 1}};
    master_.sync_write(kAddrReturnDelay, 1, entries_);
    ++packets_sent_;
  }
  for (std::size_t i = 0; i < n; ++i)
    entries_[i] = {servos_[i].id, {&settings_bytes_[4 * i], 4}};
  master_.sync_write(kAddrComplianceMargin, 4, entries_);
  for (std::size_t i = 0; i < n; ++i)
    entries_[i] = {servos_[i].id, {&punch_bytes_[2 * i], 2}};
  master_.sync_write(kAddrPunch, 2, entries_);
  for (std::size_t i = 0; i < n; ++i)
    entries_[i] = {servos_[i].id, {&torque_on_[i], 1}};
  master_.sync_write(kAddrTorqueEnable, 1, entries_);
  packets_sent_ += 3;
}

void WalkingController::read_position(std::size_t index) {
  ++servos_[index].attempts;
  ++packets_sent_;
  master_.read(servos_[index].id, kAddrPresentPosition, kPresentBytes,
               [this, index](const DxlResult& result) { on_position(index, result); });
}

void WalkingController::on_position(std::size_t index, const DxlResult& result) {
  Servo& servo = servos_[index];
  if (result.ok() && result.status.params().size() >= kPresentBytes) {
    const double servo_angle_rad = (result.u16(0) - kCentreStep) * kRadPerStep;
    servo.start_rad = servo.zero_offset_rad + servo.direction * servo_angle_rad;
    servo.voltage_V = 0.1 * result.status.params()[6];
    servo.read = true;
  } else {
    ++read_failures_;
    if (servo.attempts < kReadAttempts) {
      read_position(index);
      return;
    }
    // Never read: start from the stance (or, for a held joint, from its zero).
    servo.start_rad = servo.walk_index >= 0 ? servo.stance_rad : 0.0;
    ++unread_servos_;
  }
  if (servo.walk_index < 0) servo.stance_rad = servo.start_rad;
  servo.goal_rad = servo.start_rad;
  --replies_pending_;
}

void WalkingController::sense_legs() {
  for (std::size_t i = 0; i < servos_.size(); ++i) {
    if (servos_[i].walk_index < 0 || servos_[i].walk_index >= 2 * kLegJointCount) continue;
    ++sense_pending_;
    ++packets_sent_;
    master_.read(servos_[i].id, kAddrPresentPosition, 4,
                 [this, i](const DxlResult& result) { on_leg_state(i, result); });
  }
}

void WalkingController::on_leg_state(std::size_t index, const DxlResult& result) {
  Servo& s = servos_[index];
  if (result.ok() && result.status.params().size() >= 4) {
    s.sensed_rad = s.zero_offset_rad + s.direction * (result.u16(0) - kCentreStep) * kRadPerStep;
    const std::uint16_t speed = result.u16(2);
    const double servo_rate_rad_s =
        (speed & 0x3FFU) * kRadPerSecondPerSpeedUnit * ((speed & 0x400U) != 0 ? -1.0 : 1.0);
    s.sensed_rad_s = s.direction * servo_rate_rad_s;
  } else {
    ++sense_failures_;
  }
  if (--sense_pending_ == 0) estimate_body_rates();
}

void WalkingController::estimate_body_rates() {
  // The torso's rates through each leg as if its foot stood still, weighted by its support.
  LegAngles q_l{}, qd_l{}, q_r{}, qd_r{};
  for (const Servo& s : servos_) {
    if (s.walk_index < 0 || s.walk_index >= 2 * kLegJointCount) continue;
    const auto j = static_cast<std::size_t>(s.walk_index % kLegJointCount);
    (s.walk_index < kLegJointCount ? q_l : q_r)[j] = s.sensed_rad;
    (s.walk_index < kLegJointCount ? qd_l : qd_r)[j] = s.sensed_rad_s;
  }
  const WalkModel& model = generator_.model();
  Eigen::Vector3d w_T = Eigen::Vector3d::Zero();
  if (sensed_w_left_ > 0.0) w_T += sensed_w_left_ * base_angular_velocity_B(model.left, q_l, qd_l);
  if (sensed_w_left_ < 1.0) {
    w_T += (1.0 - sensed_w_left_) * base_angular_velocity_B(model.right, q_r, qd_r);
  }
  body_rates_ = w_T.head<2>();
}

void WalkingController::send_goals() {
  for (std::size_t i = 0; i < servos_.size(); ++i) {
    const Servo& s = servos_[i];
    goals_[i].value = goal_from_servo_angle(s.direction * (s.goal_rad - s.zero_offset_rad));
  }
  master_.sync_write_u16(kAddrGoalPosition, goals_);
  ++packets_sent_;
}

double WalkingController::support_share_left(const WalkOutput& o) const {
  // All of the weight in left single support, none in right, and in double support the position
  // of the LIPM's ZMP between the two feet's ZMP points.
  if (o.phase == SupportPhase::kLeft) return 1.0;
  if (o.phase == SupportPhase::kRight) return 0.0;
  const Eigen::Vector2d p_l = generator_.foot_zmp_point_W(o.left_foot, Side::kLeft);
  const Eigen::Vector2d p_r = generator_.foot_zmp_point_W(o.right_foot, Side::kRight);
  const Eigen::Vector2d d = p_l - p_r;
  if (d.squaredNorm() <= 0.0) return 0.5;
  return std::clamp((o.p_WZmp_m - p_r).dot(d) / d.squaredNorm(), 0.0, 1.0);
}

void WalkingController::compensate(const WalkOutput& o, const std::array<double, 14>& q_rate,
                                   std::array<double, 14>& q) const {
  const Eigen::Vector2d p_l = generator_.foot_zmp_point_W(o.left_foot, Side::kLeft);
  const Eigen::Vector2d p_r = generator_.foot_zmp_point_W(o.right_foot, Side::kRight);
  const double w_left = support_share_left(o);
  // Gravity and the ground's reaction in the torso frame T; in single support the reaction acts
  // at the LIPM's ZMP, in double support at each foot's ZMP point.
  const WalkModel& model = generator_.model();
  const double g = generator_.params().gravity_mps2;
  const Eigen::Matrix3d R_TW = o.X_WT.linear().transpose();
  const Eigen::Isometry3d X_TW = o.X_WT.inverse();
  const Eigen::Vector3d g_T = R_TW * Eigen::Vector3d(0.0, 0.0, -g);
  // The ground's total reaction: M·(c̈, g), the LIPM's c̈ = (c − p)·g/z_c pointing the force from
  // the ZMP through the centre of mass.
  const double m = model.body.total_mass_kg;
  const Eigen::Vector2d cdd = (o.p_WCom_m.head<2>() - o.p_WZmp_m) * (g / generator_.com_height_m());
  const Eigen::Vector3d f_W = m * Eigen::Vector3d(cdd.x(), cdd.y(), g);
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const double w = left ? w_left : 1.0 - w_left;
    const Eigen::Vector2d p_W = o.phase == SupportPhase::kDouble ? (left ? p_l : p_r) : o.p_WZmp_m;
    const Eigen::Vector3d f_T = R_TW * (w * f_W);
    const Eigen::Vector3d p_T = X_TW * Eigen::Vector3d(p_W.x(), p_W.y(), 0.0);
    const LegAngles& q_leg = left ? o.left_q_rad : o.right_q_rad;
    const auto tau = leg_static_torques_Nm(left ? model.left : model.right, q_leg, g_T, f_T, p_T);
    for (std::size_t j = 0; j < tau.size(); ++j) {
      const std::size_t k = (left ? 0 : kLegJointCount) + j;
      q[k] += ax12_compliance_error_rad(tau[j] + config_.back_emf_damping_Nm_s_per_rad * q_rate[k],
                                        stall_torque_Nm_, config_.servo,
                                        config_.compensation_deadband_Nm);
    }
  }
  // The arms carry no modelled load; their motion only.
  for (std::size_t k = 2 * kLegJointCount; k < q.size(); ++k) {
    q[k] += ax12_compliance_error_rad(config_.back_emf_damping_Nm_s_per_rad * q_rate[k],
                                      stall_torque_Nm_, config_.servo,
                                      config_.compensation_deadband_Nm);
  }
}

void WalkingController::tick(std::int64_t edge) {
  if (servos_.empty()) return;
  switch (stage_) {
    case WalkStage::kStartUp:
      // Edge 0 sets the servos up; edge 1, once every servo has reported a position (the first
      // physics step), reads them.
      if (edge == 0) {
        start_up();
        return;
      }
      stage_ = WalkStage::kReading;
      replies_pending_ = servos_.size();
      for (std::size_t i = 0; i < servos_.size(); ++i)
        read_position(i);
      return;
    case WalkStage::kReading: {
      if (replies_pending_ > 0) return;
      // Every servo has answered: the full torque at the battery's voltage, the compensated
      // stance, and the crouch towards it.
      double sum_V = 0.0;
      int count = 0;
      for (const Servo& s : servos_) {
        if (s.voltage_V <= 0.0) continue;
        sum_V += s.voltage_V;
        ++count;
      }
      stall_torque_Nm_ = kStallTorqueNm * (count > 0 ? sum_V / count : kRatedVoltageV) /
                         kRatedVoltageV;
      std::array<double, 14> stance = generator_.output().joint_angles();
      last_plan_q_ = stance;
      if (config_.compensate_compliance) compensate(generator_.output(), {}, stance);
      for (Servo& s : servos_) {
        if (s.walk_index >= 0) s.stance_rad = stance[static_cast<std::size_t>(s.walk_index)];
      }
      stage_ = WalkStage::kCrouch;
      crouch_first_edge_ = edge;
      [[fallthrough]];
    }
    case WalkStage::kCrouch: {
      // The crouch: from the read pose to the stance; its last edge sends the stance exactly.
      const std::int64_t k = edge - crouch_first_edge_ + 1;
      const double w = blend(static_cast<double>(k) / static_cast<double>(crouch_edges_));
      for (Servo& s : servos_)
        s.goal_rad = s.start_rad + w * (s.stance_rad - s.start_rad);
      send_goals();
      if (k >= crouch_edges_) {
        stage_ = WalkStage::kWalking;
        walk_start_ = tick_.clock().edge(edge + 1);
      }
      return;
    }
    case WalkStage::kWalking: {
      // The command in force, then one generator step.
      const Tick t = now();
      while (next_entry_ < config_.schedule.size() && config_.schedule[next_entry_].start <= t) {
        command_ = config_.schedule[next_entry_].command;
        ++next_entry_;
      }
      generator_.set_command(command_);
      if (config_.sense_legs) generator_.set_body_rates(body_rates_.x(), body_rates_.y());
      const WalkOutput& o = generator_.step();
      std::array<double, 14> q = o.joint_angles();
      std::array<double, 14> q_rate{};
      const double dt = generator_.params().control_period_s;
      for (std::size_t k = 0; k < q.size(); ++k) {
        q_rate[k] = (q[k] - last_plan_q_[k]) / dt;
        last_plan_q_[k] = q[k];
      }
      if (config_.compensate_compliance) compensate(o, q_rate, q);
      for (Servo& s : servos_) {
        if (s.walk_index >= 0) s.goal_rad = q[static_cast<std::size_t>(s.walk_index)];
      }
      send_goals();
      // The legs' state for the next cycle's balance feedback (skipped while the last READs are
      // still out, which at 2.2 ms a cycle does not happen on a healthy bus).
      if (config_.sense_legs && sense_pending_ == 0) {
        sensed_w_left_ = support_share_left(o);
        sense_legs();
      }
      return;
    }
  }
}

}  // namespace bunnysim
