#include "controllers/gait/walking_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "controllers/gait/proprioception.h"
#include "sim/core/error.h"

namespace bunnysim {

namespace {

// AX-12+ units and control-table addresses (e-manual): positions 0..1023 over 300° with 512 at
// the centre; speeds in 0.111 rpm with bit 10 set when turning clockwise (negative).
constexpr double kRadPerStep = 300.0 / 1023.0 * std::numbers::pi / 180.0;
constexpr int kCentreStep = 512;
constexpr double kRadPerSecondPerSpeedUnit = 0.111 * 2.0 * std::numbers::pi / 60.0;
constexpr std::uint8_t kAddrReturnDelay = 5;
constexpr std::uint8_t kAddrTorqueEnable = 24;
constexpr std::uint8_t kAddrComplianceMargin = 26;  // CW margin, CCW margin, CW slope, CCW slope
constexpr std::uint8_t kAddrGoalPosition = 30;
constexpr std::uint8_t kAddrPresentPosition = 36;  // position (2), speed (2), load (2), voltage
constexpr std::uint8_t kStartBytes = 7;            // position … voltage
constexpr std::uint8_t kLegStateBytes = 4;         // position, speed
constexpr std::uint8_t kAddrPunch = 48;
constexpr int kReadAttempts = 3;
// e-manual: 1.5 N·m stall torque at 12 V.
constexpr double kStallTorqueNm = 1.5;
constexpr double kRatedVoltageV = 12.0;
constexpr std::size_t kLegServos = 2 * kLegJointCount;  // walk indices 0..11 are the legs

std::uint16_t goal_from_servo_angle(double servo_angle_rad) {
  const double steps = std::round(kCentreStep + servo_angle_rad / kRadPerStep);
  return static_cast<std::uint16_t>(std::clamp(steps, 0.0, 1023.0));
}

double joint_rate_from_speed(std::uint16_t speed, int direction) {
  const double magnitude = (speed & 0x3FFU) * kRadPerSecondPerSpeedUnit;
  return direction * ((speed & 0x400U) != 0 ? -magnitude : magnitude);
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
    const WalkParams resolved = walk_params_from_model(walk_model, params);
    return WalkPatternGenerator(std::move(walk_model), resolved);
  } catch (const SimError& error) {
    ErrorContext context = error.context();
    if (context.component.empty()) context.component = name;
    throw SimError(error.message(), context);
  }
}

// The fall detector with the skull accelerometer's mount of the model (sensor frame in `head`),
// the URDF's default when the model has none there.
FallDetector make_fall_detector(const RobotModel& model, const FallDetectorConfig& config,
                                const std::string& name) {
  Eigen::Matrix3d R_HS = skull_accelerometer_R_HS();
  const int sensor = model.find_sensor("skull_accelerometer");
  if (sensor >= 0) {
    const SensorMount& mount = model.sensors()[static_cast<std::size_t>(sensor)];
    if (mount.link >= 0 && model.links()[static_cast<std::size_t>(mount.link)].name == "head") {
      R_HS = mount.X_LS.linear();
    }
  }
  try {
    return FallDetector(config, R_HS);
  } catch (const SimError& error) {
    ErrorContext context = error.context();
    context.component = name;
    throw SimError(error.message(), context);
  }
}

bool is_leg(int walk_index) {
  return walk_index >= 0 && static_cast<std::size_t>(walk_index) < kLegServos;
}

}  // namespace

WalkParams servo_walk_params() {
  WalkParams p;
  p.step_period_s = 0.3;
  p.double_support_ratio = 0.1;
  p.foot_lift_m = 0.01;
  p.torso_height_m = 0.345;
  p.torso_pitch_rad = 0.03;
  p.zmp_inward_m = 0.025;
  return p;
}

WalkingController::WalkingController(Simulator& sim, std::string name, BusMaster& master,
                                     const RobotModel& model, WalkingControllerConfig config)
    : Component(sim, std::move(name)),
      master_(master),
      config_(std::move(config)),
      generator_(make_generator(model, config_.params, this->name())),
      fall_detector_(make_fall_detector(model, config_.fall, this->name())),
      kick_(generator_.model(), generator_.params(), config_.kick),
      tick_(*this, this->name() + ".tick", Phase::kControl,
            ClockDomain::from_frequency("walk_control", 1.0 / config_.params.control_period_s),
            [this](std::int64_t edge) { tick(edge); }) {
  if (!(config_.crouch_s > 0.0) || !std::isfinite(config_.crouch_s)) {
    throw config_error(this->name(), "crouch_s must be > 0 s");
  }
  if (!config_.command_scale.allFinite() || !(config_.command_scale.minCoeff() > 0.0)) {
    throw config_error(this->name(), "command_scale must be three finite factors > 0");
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
    if (servo.walk_index >= 0) {
      servo.stance_rad = stance[static_cast<std::size_t>(servo.walk_index)];
    }
    if (joint.name == "neck_pitch") neck_pitch_servo_ = static_cast<int>(servos_.size());
    if (joint.name == "neck_yaw") neck_yaw_servo_ = static_cast<int>(servos_.size());
    servos_.push_back(servo);
  }
  const std::size_t n = servos_.size();
  goals_.resize(n);
  settings_bytes_.resize(4 * n);
  punch_bytes_.resize(2 * n);
  torque_on_.assign(n, 1);
  entries_.resize(n);
  const Ax12GaitSettings& s = config_.servo;
  for (std::size_t i = 0; i < n; ++i) {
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

void WalkingController::set_goal(std::uint8_t id, std::uint16_t position) {
  if (stage_ == WalkStage::kStartUp || stage_ == WalkStage::kReading) {
    throw config_error(name(), "set_goal(" + std::to_string(id) +
                                   "): the start-up READs have not returned yet (see goal())");
  }
  for (Servo& s : servos_) {
    if (s.id != id) continue;
    if (s.walk_index >= 0) {
      throw config_error(name(), "set_goal(" + std::to_string(id) + "): servo of joint '" +
                                     s.joint + "' is moved by the gait");
    }
    // After a fall every servo's torque is off and no goal is written any more (docs/gait.md).
    if (stage_ == WalkStage::kFallen) return;
    // The crouch blends towards stance_rad; afterwards goal_rad is sent as it is.
    s.stance_rad = s.zero_offset_rad + s.direction * (position - kCentreStep) * kRadPerStep;
    if (stage_ == WalkStage::kWalking) s.goal_rad = s.stance_rad;
    return;
  }
  throw config_error(name(), "set_goal(" + std::to_string(id) + "): no AX-12+ of that ID");
}

bool WalkingController::standing_still() const {
  if (stage_ != WalkStage::kWalking || kicking_) return false;
  const PlannedStep& now_step = generator_.plan().front();
  const WalkOutput& g = generator_.output();
  constexpr double kAtRestMps = 0.002;
  return now_step.kind == PlannedStep::Kind::kStand && now_step.end_cycle == PlannedStep::kNever &&
         g.cycle >= now_step.start_cycle + now_step.ds_cycles && g.v_WCom_mps.norm() < kAtRestMps;
}

std::optional<std::uint16_t> WalkingController::goal(std::uint8_t id) const {
  if (stage_ == WalkStage::kStartUp || stage_ == WalkStage::kReading ||
      stage_ == WalkStage::kFallen) {
    return std::nullopt;
  }
  for (const Servo& s : servos_) {
    if (s.id != id) continue;
    const double target =
        s.walk_index >= 0 || stage_ == WalkStage::kWalking ? s.goal_rad : s.stance_rad;
    return goal_from_servo_angle(s.direction * (target - s.zero_offset_rad));
  }
  return std::nullopt;
}

const WalkingController::Servo& WalkingController::servo_of(const std::string& joint) const {
  for (const Servo& servo : servos_) {
    if (servo.joint == joint) return servo;
  }
  throw config_error(name(), "no AX-12+ drives joint '" + joint + "'");
}

void WalkingController::start_up() {
  const std::size_t n = servos_.size();
  // Return delay 0: the leg READs of a cycle then take 2.2 ms instead of 8.
  if (config_.sense_legs) {
    static constexpr std::uint8_t kZero = 0;
    for (std::size_t i = 0; i < n; ++i)
      entries_[i] = {servos_[i].id, {&kZero, 1}};
    master_.sync_write(kAddrReturnDelay, 1, entries_);
    ++packets_sent_;
  }
  // Compliance and punch, then torque on: each servo holds its first reported position.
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

void WalkingController::read_start(std::size_t index) {
  ++servos_[index].attempts;
  ++packets_sent_;
  master_.read(servos_[index].id, kAddrPresentPosition, kStartBytes,
               [this, index](const DxlResult& result) { on_start(index, result); });
}

void WalkingController::on_start(std::size_t index, const DxlResult& result) {
  Servo& servo = servos_[index];
  if (result.ok() && result.status.params().size() >= kStartBytes) {
    const double servo_angle_rad = (result.u16(0) - kCentreStep) * kRadPerStep;
    servo.start_rad = servo.zero_offset_rad + servo.direction * servo_angle_rad;
    servo.voltage_V = 0.1 * result.status.params()[6];
  } else {
    ++read_failures_;
    if (servo.attempts < kReadAttempts) {
      read_start(index);
      return;
    }
    // Never read: start from the stance (a held joint from its zero).
    servo.start_rad = servo.walk_index >= 0 ? servo.stance_rad : 0.0;
    ++unread_servos_;
  }
  if (servo.walk_index < 0) servo.stance_rad = servo.start_rad;
  servo.goal_rad = servo.start_rad;
  servo.sensed_rad = servo.start_rad;
  --replies_pending_;
}

void WalkingController::begin_crouch(std::int64_t edge) {
  // The full torque at the battery's voltage, then the compensated stance to crouch into.
  double sum_V = 0.0;
  int count = 0;
  for (const Servo& s : servos_) {
    if (s.voltage_V <= 0.0) continue;
    sum_V += s.voltage_V;
    ++count;
  }
  stall_torque_Nm_ = kStallTorqueNm * (count > 0 ? sum_V / count : kRatedVoltageV) / kRatedVoltageV;
  std::array<double, 14> stance = generator_.output().joint_angles();
  last_plan_q_ = stance;
  if (config_.compensate_compliance) compensate(generator_.output(), {}, stance);
  for (Servo& s : servos_) {
    if (s.walk_index >= 0) s.stance_rad = stance[static_cast<std::size_t>(s.walk_index)];
  }
  sensed_plan_l_ = generator_.output().left_q_rad;
  sensed_plan_r_ = generator_.output().right_q_rad;
  stage_ = WalkStage::kCrouch;
  crouch_first_edge_ = edge;
}

void WalkingController::send_goals() {
  for (std::size_t i = 0; i < servos_.size(); ++i) {
    const Servo& s = servos_[i];
    goals_[i].value = goal_from_servo_angle(s.direction * (s.goal_rad - s.zero_offset_rad));
  }
  master_.sync_write_u16(kAddrGoalPosition, goals_);
  ++packets_sent_;
}

void WalkingController::read_legs() {
  for (std::size_t i = 0; i < servos_.size(); ++i) {
    if (!is_leg(servos_[i].walk_index)) continue;
    ++sense_pending_;
    ++packets_sent_;
    master_.read(servos_[i].id, kAddrPresentPosition, kLegStateBytes,
                 [this, i](const DxlResult& result) { on_leg_state(i, result); });
  }
}

void WalkingController::on_leg_state(std::size_t index, const DxlResult& result) {
  Servo& s = servos_[index];
  if (result.ok() && result.status.params().size() >= kLegStateBytes) {
    s.sensed_rad = s.zero_offset_rad + s.direction * (result.u16(0) - kCentreStep) * kRadPerStep;
    s.sensed_rad_s = joint_rate_from_speed(result.u16(2), s.direction);
  } else {
    ++sense_failures_;
  }
  if (--sense_pending_ == 0) estimate_torso();
}

void WalkingController::estimate_torso() {
  LegAngles q_l{}, qd_l{}, q_r{}, qd_r{};
  for (const Servo& s : servos_) {
    if (!is_leg(s.walk_index)) continue;
    const bool left = s.walk_index < kLegJointCount;
    const auto j = static_cast<std::size_t>(s.walk_index % kLegJointCount);
    (left ? q_l : q_r)[j] = s.sensed_rad;
    (left ? qd_l : qd_r)[j] = s.sensed_rad_s;
  }
  // Rates: through each leg as if its foot stood still, weighted by its support; low-passed
  // (first order, exact for an input held over the control period).
  const WalkModel& model = generator_.model();
  const double w = sensed_w_left_;
  Eigen::Vector3d w_T = Eigen::Vector3d::Zero();
  if (w > 0.0) w_T += w * base_angular_velocity_B(model.left, q_l, qd_l);
  if (w < 1.0) w_T += (1.0 - w) * base_angular_velocity_B(model.right, q_r, qd_r);
  const double tau = config_.stabilizer.rate_filter_s;
  const double a = tau > 0.0 ? 1.0 - std::exp(-generator_.params().control_period_s / tau) : 1.0;
  body_rates_ += a * (Eigen::Vector2d(w_T.head<2>()) - body_rates_);
  // Tilt: through the leg that carries most of the weight, less what the plan gives it.
  const bool left = w >= 0.5;
  const LegGeometry& leg = left ? model.left : model.right;
  tilt_error_ = base_tilt_on_sole(leg, left ? q_l : q_r) -
                base_tilt_on_sole(leg, left ? sensed_plan_l_ : sensed_plan_r_);
}

double WalkingController::support_share_left(const WalkOutput& o) const {
  if (kicking_) return kick_.support_share_left();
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
  // Gravity and the ground's reaction in the torso frame T. The total reaction is M·(c̈, g), the
  // LIPM's c̈ = (c − p)·g/z_c pointing it from the ZMP through the centre of mass; in single
  // support it acts at the LIPM's ZMP, in double support shared at the feet's ZMP points.
  const WalkModel& model = generator_.model();
  const double g = generator_.params().gravity_mps2;
  const Eigen::Matrix3d R_TW = o.X_WT.linear().transpose();
  const Eigen::Isometry3d X_TW = o.X_WT.inverse();
  const Eigen::Vector3d g_T = R_TW * Eigen::Vector3d(0.0, 0.0, -g);
  const Eigen::Vector2d cdd = (o.p_WCom_m.head<2>() - o.p_WZmp_m) * (g / generator_.com_height_m());
  const Eigen::Vector3d f_W = model.body.total_mass_kg * Eigen::Vector3d(cdd.x(), cdd.y(), g);
  const double b = config_.back_emf_damping_Nm_s_per_rad;
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const double w = left ? w_left : 1.0 - w_left;
    const Eigen::Vector2d p_W = o.phase == SupportPhase::kDouble ? (left ? p_l : p_r) : o.p_WZmp_m;
    const Eigen::Vector3d f_T = R_TW * (w * f_W);
    const Eigen::Vector3d p_T = X_TW * Eigen::Vector3d(p_W.x(), p_W.y(), 0.0);
    const auto tau = leg_static_torques_Nm(left ? model.left : model.right,
                                           left ? o.left_q_rad : o.right_q_rad, g_T, f_T, p_T);
    // Not the hip yaw: it carries the feet's yaw friction moments, which a point contact cannot
    // apportion; compensating the model's estimate turned the robot 20 % faster than commanded.
    for (std::size_t j = kHipYaw + 1; j < tau.size(); ++j) {
      const std::size_t k = (left ? 0 : kLegJointCount) + j;
      q[k] += ax12_compliance_error_rad(tau[j] + b * q_rate[k], stall_torque_Nm_, config_.servo);
    }
  }
  // The shoulders carry no modelled load: their motion only.
  for (std::size_t k = kLegServos; k < q.size(); ++k) {
    q[k] += ax12_compliance_error_rad(b * q_rate[k], stall_torque_Nm_, config_.servo);
  }
}

void WalkingController::stabilize(const WalkOutput& o, std::array<double, 14>& q) const {
  const AnkleStabilizer& k = config_.stabilizer;
  const double limit = k.max_offset_rad;
  double pitch = k.pitch_gain * tilt_error_.y();
  double roll = k.roll_gain * tilt_error_.x();
  double hip_roll = 0.0;
  // The rates: the legs' estimate, and/or the body IMU's once its offset is known.
  const ImuBalance& imu = config_.imu;
  const bool use_imu = imu.enabled && imu_ready_;
  if (!use_imu || !imu.replace_leg_rates) {
    pitch += k.pitch_rate_gain_s * body_rates_.y();
    roll += k.roll_rate_gain_s * body_rates_.x();
  }
  if (use_imu) {
    pitch += imu.pitch_rate_gain_s * imu_rates_.y();
    roll += imu.roll_rate_gain_s * imu_rates_.x();
    hip_roll = std::clamp(imu.hip_roll_rate_gain_s * imu_rates_.x(), -limit, limit);
  }
  pitch = std::clamp(pitch, -limit, limit);
  roll = std::clamp(roll, -limit, limit);
  const double w_left = support_share_left(o);
  q[kAnklePitch] += w_left * pitch;
  q[kAnkleRoll] += w_left * roll;
  q[kHipRoll] += w_left * hip_roll;
  q[kLegJointCount + kAnklePitch] += (1.0 - w_left) * pitch;
  q[kLegJointCount + kAnkleRoll] += (1.0 - w_left) * roll;
  q[kLegJointCount + kHipRoll] += (1.0 - w_left) * hip_roll;
}

void WalkingController::poll_imu() {
  if (!imu_source_ || !config_.imu.enabled) return;
  const std::optional<BodyImuSample> sample = imu_source_();
  if (!sample || (last_imu_time_ && sample->time <= *last_imu_time_)) return;
  const double dt_s = last_imu_time_ ? seconds_from_ticks(sample->time - *last_imu_time_) : 0.0;
  last_imu_time_ = sample->time;
  // Counts → rad/s by the datasheet's sensitivity (the count's centre voltage).
  const ImuBalance& k = config_.imu;
  const double volts_per_count = k.adc_reference_V / std::ldexp(1.0, k.adc_bits);
  const double rad_s_per_volt = std::numbers::pi / 180.0 / k.gyro_sensitivity_V_per_deg_s;
  Eigen::Vector2d raw;
  for (int i = 0; i < 2; ++i) {
    const double volts = (sample->counts[static_cast<std::size_t>(i)] + 0.5) * volts_per_count;
    raw[i] = (volts - k.gyro_zero_rate_V) * rad_s_per_volt;
  }
  // The zero-rate offset: the mean over the crouch (the torso ends as level as it began), then
  // a slow low pass of the reading while walking.
  if (stage_ == WalkStage::kCrouch) {
    imu_crouch_sum_ += raw;
    ++imu_crouch_samples_;
    return;
  }
  if (stage_ != WalkStage::kWalking) return;
  if (!imu_ready_) {
    if (imu_crouch_samples_ > 0) {
      imu_offset_ = imu_crouch_sum_ / static_cast<double>(imu_crouch_samples_);
    }
    imu_ready_ = true;
  } else if (k.offset_tracking_s > 0.0 && dt_s > 0.0) {
    imu_offset_ += (1.0 - std::exp(-dt_s / k.offset_tracking_s)) * (raw - imu_offset_);
  }
  const Eigen::Vector2d rate = raw - imu_offset_;
  const double a =
      k.rate_filter_s > 0.0 && dt_s > 0.0 ? 1.0 - std::exp(-dt_s / k.rate_filter_s) : 1.0;
  imu_rates_ += a * (rate - imu_rates_);
}

void WalkingController::walk_cycle() {
  // The command in force, then one generator step.
  const Tick t = now();
  while (next_entry_ < config_.schedule.size() && config_.schedule[next_entry_].start <= t) {
    const WalkScheduleEntry& entry = config_.schedule[next_entry_];
    if (entry.kick) {
      kick_request_ = entry.kick;
    } else {
      command_ = entry.command;
    }
    ++next_entry_;
  }
  // A kick asked for starts once the gait stands on both feet with nothing planned and its
  // centre of mass at rest; until then the gait is told to stop. While it plays the generator
  // is not stepped, and it goes on from the very stance the kick ends in.
  if (!kicking_ && kick_request_) {
    if (standing_still()) {
      kick_.start(*kick_request_, generator_.output());
      kick_request_.reset();
      kicking_ = true;
      kick_started_at_ = t;
    }
  }
  if (!kicking_) {
    WalkCommand command = command_;
    if (kick_request_) command.walk = false;
    // The stride calibration (1, 1, 1 leaves the command as it is).
    command.vx_mps *= config_.command_scale.x();
    command.vy_mps *= config_.command_scale.y();
    command.wz_radps *= config_.command_scale.z();
    generator_.set_command(command);
  }
  const WalkOutput& o = kicking_ ? kick_.step() : generator_.step();
  std::array<double, 14> q = o.joint_angles();
  std::array<double, 14> q_rate{};
  const double dt = generator_.params().control_period_s;
  for (std::size_t k = 0; k < q.size(); ++k) {
    q_rate[k] = (q[k] - last_plan_q_[k]) / dt;
    last_plan_q_[k] = q[k];
  }
  if (config_.compensate_compliance) compensate(o, q_rate, q);
  if (config_.sense_legs) stabilize(o, q);
  for (Servo& s : servos_) {
    if (s.walk_index >= 0) s.goal_rad = q[static_cast<std::size_t>(s.walk_index)];
  }
  send_goals();
  // The legs' state for the next cycle (skipped while the last READs are still out, which at
  // 2.2 ms a cycle does not happen on a healthy bus).
  if (config_.sense_legs && sense_pending_ == 0) {
    sensed_w_left_ = support_share_left(o);
    sensed_plan_l_ = o.left_q_rad;
    sensed_plan_r_ = o.right_q_rad;
    read_legs();
  }
  if (kicking_ && kick_.done()) {
    kicking_ = false;
    ++kicks_done_;
  }
}

bool WalkingController::poll_accelerometer() {
  if (!accelerometer_) return false;
  const std::optional<std::array<DutyCyclePeriod, 2>> periods = accelerometer_();
  if (!periods) return false;
  const DutyCyclePeriod& x = (*periods)[0];
  const DutyCyclePeriod& y = (*periods)[1];
  const Tick start = std::max(x.start, y.start);
  if (last_accelerometer_start_ && start <= *last_accelerometer_start_) return false;
  last_accelerometer_start_ = start;
  // The neck's commanded angles: what the software knows of the head's pose on the torso.
  const auto commanded = [this](int servo) {
    return servo >= 0 ? servos_[static_cast<std::size_t>(servo)].goal_rad : 0.0;
  };
  if (!fall_detector_.update(x, y, commanded(neck_pitch_servo_), commanded(neck_yaw_servo_))) {
    return false;
  }
  fall_detected_at_ = now();
  if (!config_.stop_on_fall || stage_ == WalkStage::kFallen) return false;
  // Stop: no more goals or READs, and every servo's torque off in one SYNC_WRITE.
  stage_ = WalkStage::kFallen;
  static constexpr std::uint8_t kTorqueOff = 0;
  for (std::size_t i = 0; i < servos_.size(); ++i)
    entries_[i] = {servos_[i].id, {&kTorqueOff, 1}};
  master_.sync_write(kAddrTorqueEnable, 1, entries_);
  ++packets_sent_;
  return true;
}

void WalkingController::tick(std::int64_t edge) {
  if (servos_.empty()) return;
  // Fall detection, once the neck's angles are known (from the crouch on; after a fall the
  // estimate is kept up to date).
  if (stage_ != WalkStage::kStartUp && stage_ != WalkStage::kReading && poll_accelerometer()) {
    return;
  }
  poll_imu();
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
        read_start(i);
      return;
    case WalkStage::kReading:
      if (replies_pending_ > 0) return;
      begin_crouch(edge);
      [[fallthrough]];
    case WalkStage::kCrouch: {
      // From the read pose to the stance; the crouch's last edge sends the stance exactly.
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
    case WalkStage::kWalking:
      walk_cycle();
      return;
    case WalkStage::kFallen:
      return;
  }
}

}  // namespace bunnysim
