// The walking pattern generator: command filter, footstep plan, ZMP reference, preview control,
// swing trajectories, torso placement, inverse kinematics, balance offsets and arm swing.
#include "controllers/gait/walk_pattern.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

SimError param_error(const std::string& message) {
  return SimError("walk parameters: " + message, ErrorContext{"", 0, 0, std::nullopt, "gait"});
}

Side other(Side s) {
  return s == Side::kLeft ? Side::kRight : Side::kLeft;
}

// Quintic blend 10s³ − 15s⁴ + 6s⁵: 0 → 1 with zero velocity and acceleration at both ends.
double quintic_blend(double s) {
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

// Lift profile 64·s³(1 − s)³: 0 at both ends with zero velocity and acceleration, 1 at s = ½.
double lift_profile(double s) {
  const double a = s * (1.0 - s);
  return 64.0 * a * a * a;
}

Pose2 interpolate(const Pose2& a, const Pose2& b, double w) {
  return {a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m),
          a.yaw_rad + w * (b.yaw_rad - a.yaw_rad)};
}

Eigen::Isometry3d sole_in_world(const Pose2& p, double lift_m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
  X.translation() = Eigen::Vector3d(p.x_m, p.y_m, lift_m);
  return X;
}

// Moves `v` toward `target` by at most `max_step`.
double rate_limit(double v, double target, double max_step) {
  return v + std::clamp(target - v, -max_step, max_step);
}

bool positive_finite(double v) {
  return std::isfinite(v) && v > 0.0;
}

}  // namespace

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m, a.yaw_rad + b.yaw_rad};
}

Eigen::Vector2d transform_point(const Pose2& pose, const Eigen::Vector2d& p) {
  const Pose2 q = compose(pose, Pose2{p.x(), p.y(), 0.0});
  return {q.x_m, q.y_m};
}

void WalkParams::validate() const {
  if (!positive_finite(control_period_s)) throw param_error("control_period_s must be > 0");
  if (!positive_finite(step_period_s) || step_period_s < 4.0 * control_period_s) {
    throw param_error("step_period_s must be at least 4 control periods, got " +
                      std::to_string(step_period_s));
  }
  if (!(double_support_ratio > 0.0 && double_support_ratio < 0.8)) {
    throw param_error("double_support_ratio must be in (0, 0.8), got " +
                      std::to_string(double_support_ratio));
  }
  if (!positive_finite(start_delay_s) || !positive_finite(start_shift_s) ||
      !positive_finite(stop_shift_s)) {
    throw param_error("start_delay_s, start_shift_s and stop_shift_s must be > 0");
  }
  if (!std::isfinite(turn_spread_m_per_rad) || turn_spread_m_per_rad < 0.0) {
    throw param_error("turn_spread_m_per_rad must be ≥ 0");
  }
  if (!positive_finite(foot_separation_m)) throw param_error("foot_separation_m must be > 0");
  if (!positive_finite(torso_height_m)) throw param_error("torso_height_m must be > 0");
  if (!std::isfinite(torso_pitch_rad) || std::abs(torso_pitch_rad) > 0.5) {
    throw param_error("torso_pitch_rad must be within ±0.5 rad");
  }
  if (!p_TCom_m.allFinite()) throw param_error("p_TCom_m must be finite");
  if (torso_height_m + p_TCom_m.z() <= 0.0) {
    throw param_error("the centre of mass (torso_height_m + p_TCom_m.z) must be above the ground");
  }
  if (com_iterations < 0 || com_iterations > 20) throw param_error("com_iterations must be 0..20");
  if (!std::isfinite(foot_lift_m) || foot_lift_m < 0.0 || foot_lift_m > 0.1) {
    throw param_error("foot_lift_m must be in [0, 0.1] m");
  }
  if (!std::isfinite(zmp_inward_m) || !std::isfinite(zmp_forward_m)) {
    throw param_error("zmp_inward_m and zmp_forward_m must be finite");
  }
  if (!positive_finite(preview_s) || !positive_finite(preview_q_error) ||
      !positive_finite(preview_r_input) || !positive_finite(gravity_mps2)) {
    throw param_error("preview_s, preview_q_error, preview_r_input and gravity_mps2 must be > 0");
  }
  if (!std::isfinite(vx_max_mps) || !std::isfinite(vx_min_mps) || vx_min_mps > 0.0 ||
      vx_max_mps < 0.0 || !std::isfinite(vy_max_mps) || vy_max_mps < 0.0 ||
      !std::isfinite(wz_max_radps) || wz_max_radps < 0.0) {
    throw param_error(
        "velocity limits must be finite with vx_min ≤ 0 ≤ vx_max, vy_max, wz_max ≥ 0");
  }
  if (!positive_finite(ax_max_mps2) || !positive_finite(ay_max_mps2) ||
      !positive_finite(aw_max_radps2)) {
    throw param_error("acceleration limits must be > 0");
  }
  if (!std::isfinite(arm_swing_rad_per_m) || !std::isfinite(arm_swing_max_rad) ||
      arm_swing_max_rad < 0.0) {
    throw param_error("arm swing gain and limit must be finite, the limit ≥ 0");
  }
  const BalanceGains& b = balance;
  if (!std::isfinite(b.hip_pitch_per_pitch_rate_s) ||
      !std::isfinite(b.ankle_pitch_per_pitch_rate_s) ||
      !std::isfinite(b.hip_roll_per_roll_rate_s) || !std::isfinite(b.ankle_roll_per_roll_rate_s) ||
      !std::isfinite(b.max_offset_rad) || b.max_offset_rad < 0.0) {
    throw param_error("balance gains must be finite and max_offset_rad ≥ 0");
  }
}

WalkModel walk_model_from_model(const RobotModel& model) {
  WalkModel m;
  m.left = leg_geometry_from_model(model, Side::kLeft);
  m.right = leg_geometry_from_model(model, Side::kRight);
  m.body = body_mass_from_model(model, m.left, m.right);
  return m;
}

WalkParams walk_params_from_model(const WalkModel& model, WalkParams params) {
  // Torso at the origin of W, soles flat at ±separation/2 under it, shifted so that the centre of
  // mass is above the middle of the foot centres; a few fixed-point passes.
  const double half = 0.5 * params.foot_separation_m;
  Eigen::Vector3d com_T = params.p_TCom_m;
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d centre_mid =
        0.5 * (model.left.foot_centre_S_m + model.right.foot_centre_S_m);
    const double x_sole = com_T.x() - centre_mid.x();
    const double y_shift = com_T.y() - centre_mid.y();
    const Eigen::Isometry3d X_TSl =
        sole_pose(Eigen::Vector3d(x_sole, y_shift + half, -params.torso_height_m), 0.0, 0.0, 0.0);
    const Eigen::Isometry3d X_TSr =
        sole_pose(Eigen::Vector3d(x_sole, y_shift - half, -params.torso_height_m), 0.0, 0.0, 0.0);
    const LegIkResult l = leg_inverse_kinematics(model.left, X_TSl);
    const LegIkResult r = leg_inverse_kinematics(model.right, X_TSr);
    com_T = centre_of_mass_B(model.body, model.left, l.q_rad, model.right, r.q_rad);
  }
  params.p_TCom_m = com_T;
  return params;
}

std::array<double, 14> WalkOutput::joint_angles() const {
  std::array<double, 14> q{};
  for (int j = 0; j < kLegJointCount; ++j) {
    q[static_cast<std::size_t>(j)] = left_q_rad[static_cast<std::size_t>(j)];
    q[static_cast<std::size_t>(j + kLegJointCount)] = right_q_rad[static_cast<std::size_t>(j)];
  }
  q[12] = l_shoulder_pitch_rad;
  q[13] = r_shoulder_pitch_rad;
  return q;
}

namespace {

ZmpPreviewConfig preview_config(const WalkParams& p) {
  p.validate();
  ZmpPreviewConfig c;
  c.dt_s = p.control_period_s;
  c.com_height_m = p.torso_height_m + p.p_TCom_m.z();
  c.gravity_mps2 = p.gravity_mps2;
  c.preview_samples = std::max(1, static_cast<int>(std::lround(p.preview_s / p.control_period_s)));
  c.q_error = p.preview_q_error;
  c.r_input = p.preview_r_input;
  return c;
}

}  // namespace

WalkPatternGenerator::WalkPatternGenerator(WalkModel model, WalkParams params, Pose2 start_W)
    : model_(std::move(model)),
      params_(std::move(params)),
      com_height_m_(params_.torso_height_m + params_.p_TCom_m.z()),
      preview_(preview_config(params_)) {
  // Cycle counts: every duration is a whole number of control periods.
  const double dt = params_.control_period_s;
  step_cycles_ = static_cast<int>(std::lround(params_.step_period_s / dt));
  ds_cycles_ =
      std::clamp(static_cast<int>(std::lround(params_.double_support_ratio * step_cycles_)), 1,
                 step_cycles_ - 2);
  start_delay_cycles_ = std::max(1, static_cast<int>(std::lround(params_.start_delay_s / dt)));
  start_cycles_ = std::max(1, static_cast<int>(std::lround(params_.start_shift_s / dt)));
  stop_cycles_ = std::max(1, static_cast<int>(std::lround(params_.stop_shift_s / dt)));
  const auto n = static_cast<std::size_t>(preview_.config().preview_samples);
  ref_x_.assign(n + 1, 0.0);
  ref_y_.assign(n + 1, 0.0);

  // Standing: feet beside each other, the weight between the foot centres.
  PlannedStep& stand = plan_[0];
  stand.kind = PlannedStep::Kind::kStand;
  stand.start_cycle = 0;
  stand.end_cycle = PlannedStep::kNever;
  stand.ds_cycles = 1;
  stand.centre = start_W;
  stand.left_start = compose(start_W, Pose2{0.0, 0.5 * params_.foot_separation_m, 0.0});
  stand.right_start = compose(start_W, Pose2{0.0, -0.5 * params_.foot_separation_m, 0.0});
  const Eigen::Vector2d mid = 0.5 * (foot_centre_W(stand.left_start, Side::kLeft) +
                                     foot_centre_W(stand.right_start, Side::kRight));
  stand.zmp_start_W = mid;
  stand.zmp_end_W = mid;
  plan_size_ = 1;
  com_x_ = preview_.rest_state(mid.x());
  com_y_ = preview_.rest_state(mid.y());
  compute_output();
}

void WalkPatternGenerator::set_command(const WalkCommand& command) {
  auto finite_or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
  target_.vx_mps =
      std::clamp(finite_or_zero(command.vx_mps), params_.vx_min_mps, params_.vx_max_mps);
  target_.vy_mps =
      std::clamp(finite_or_zero(command.vy_mps), -params_.vy_max_mps, params_.vy_max_mps);
  target_.wz_radps =
      std::clamp(finite_or_zero(command.wz_radps), -params_.wz_max_radps, params_.wz_max_radps);
  target_.walk = command.walk;
  // Combined motion: the command inside the ellipsoid through the three axis limits, so that a
  // step never asks for full forward, sideways and turning motion at once.
  const double vx_limit = target_.vx_mps >= 0.0 ? params_.vx_max_mps : -params_.vx_min_mps;
  auto ratio = [](double v, double limit) { return limit > 0.0 ? v / limit : 0.0; };
  const double r = std::sqrt(std::pow(ratio(target_.vx_mps, vx_limit), 2) +
                             std::pow(ratio(target_.vy_mps, params_.vy_max_mps), 2) +
                             std::pow(ratio(target_.wz_radps, params_.wz_max_radps), 2));
  if (r > 1.0) {
    target_.vx_mps /= r;
    target_.vy_mps /= r;
    target_.wz_radps /= r;
  }
}

void WalkPatternGenerator::set_body_rates(double roll_rate_radps, double pitch_rate_radps) {
  roll_rate_radps_ = std::isfinite(roll_rate_radps) ? roll_rate_radps : 0.0;
  pitch_rate_radps_ = std::isfinite(pitch_rate_radps) ? pitch_rate_radps : 0.0;
}

Eigen::Vector2d WalkPatternGenerator::foot_centre_W(const Pose2& foot, Side side) const {
  const LegGeometry& leg = side == Side::kLeft ? model_.left : model_.right;
  return transform_point(foot, leg.foot_centre_S_m);
}

Eigen::Vector2d WalkPatternGenerator::foot_zmp_point_W(const Pose2& foot, Side side) const {
  const LegGeometry& leg = side == Side::kLeft ? model_.left : model_.right;
  const Eigen::Vector2d p_S(leg.foot_centre_S_m.x() + params_.zmp_forward_m,
                            leg.foot_centre_S_m.y() - side_sign(side) * params_.zmp_inward_m);
  return transform_point(foot, p_S);
}

void WalkPatternGenerator::update_command() {
  // Rate limit toward the target; stopping aims at zero velocity first.
  const double dt = params_.control_period_s;
  const bool stop = !target_.walk;
  filtered_.vx_mps =
      rate_limit(filtered_.vx_mps, stop ? 0.0 : target_.vx_mps, params_.ax_max_mps2 * dt);
  filtered_.vy_mps =
      rate_limit(filtered_.vy_mps, stop ? 0.0 : target_.vy_mps, params_.ay_max_mps2 * dt);
  filtered_.wz_radps =
      rate_limit(filtered_.wz_radps, stop ? 0.0 : target_.wz_radps, params_.aw_max_radps2 * dt);
  filtered_.walk = target_.walk;
}

void WalkPatternGenerator::place_footstep(const Pose2& centre, Side swing,
                                          PlannedStep* step) const {
  // The body centre frame moves by the step displacement; the swing foot lands beside it.
  // Sideways and turning, the foot on the side of the motion leads (it moves two steps' worth)
  // and the other follows back to the nominal separation, so the feet never cross; the centre
  // frame turns about its own origin, the leading foot with it, set out a little further.
  const double T = step_cycles_ * params_.control_period_s;
  const double sg = side_sign(swing);
  const double dx = filtered_.vx_mps * T;
  const double dy = filtered_.vy_mps * sg > 0.0 ? 2.0 * filtered_.vy_mps * T : 0.0;
  const double dyaw = filtered_.wz_radps * sg > 0.0 ? 2.0 * filtered_.wz_radps * T : 0.0;
  step->centre = compose(compose(centre, Pose2{dx, dy, 0.0}), Pose2{0.0, 0.0, dyaw});
  const double half =
      0.5 * params_.foot_separation_m + params_.turn_spread_m_per_rad * std::abs(dyaw);
  step->swing_target = compose(step->centre, Pose2{0.0, sg * half, 0.0});
}

bool WalkPatternGenerator::make_next(const PlannedStep& prev, PlannedStep* next) const {
  if (prev.end_cycle == PlannedStep::kNever) return false;
  const bool stopping = !target_.walk;
  PlannedStep& s = *next;
  s = PlannedStep{};
  s.start_cycle = prev.end_cycle;
  s.left_start = prev.left_start;
  s.right_start = prev.right_start;
  if (prev.kind == PlannedStep::Kind::kStand) {
    // The first step: the foot on the side of the motion swings first (left by default).
    Side swing = Side::kLeft;
    if (target_.vy_mps < 0.0 || (target_.vy_mps == 0.0 && target_.wz_radps < 0.0)) {
      swing = Side::kRight;
    }
    s.kind = PlannedStep::Kind::kWalk;
    s.stance = other(swing);
    s.ds_cycles = start_cycles_;
    s.zmp_start_W = step_zmp(prev, prev.end_cycle);
  } else {
    // Land the previous swing foot; it carries the robot now.
    (prev.stance == Side::kLeft ? s.right_start : s.left_start) = prev.swing_target;
    s.stance = other(prev.stance);
    s.zmp_start_W = prev.zmp_end_W;
    if (stopping && prev.closing) {
      s.kind = PlannedStep::Kind::kStand;
      s.centre = prev.centre;
      s.ds_cycles = stop_cycles_;
      s.end_cycle = PlannedStep::kNever;
      s.zmp_end_W = 0.5 * (foot_centre_W(s.left_start, Side::kLeft) +
                           foot_centre_W(s.right_start, Side::kRight));
      return true;
    }
    s.kind = PlannedStep::Kind::kWalk;
    s.ds_cycles = ds_cycles_;
    constexpr double kStill = 1e-9;
    s.closing = stopping && std::abs(filtered_.vx_mps) < kStill &&
                std::abs(filtered_.vy_mps) < kStill && std::abs(filtered_.wz_radps) < kStill;
  }
  const Pose2& stance_pose = s.stance == Side::kLeft ? s.left_start : s.right_start;
  if (s.closing) {
    // Side by side with the stance foot, the centre between them.
    const double sg = side_sign(other(s.stance));
    s.swing_target = compose(stance_pose, Pose2{0.0, sg * params_.foot_separation_m, 0.0});
    s.centre = compose(stance_pose, Pose2{0.0, 0.5 * sg * params_.foot_separation_m, 0.0});
  } else {
    place_footstep(prev.centre, other(s.stance), &s);
  }
  s.zmp_end_W = foot_zmp_point_W(stance_pose, s.stance);
  s.end_cycle = s.start_cycle + s.ds_cycles + (step_cycles_ - ds_cycles_);
  return true;
}

void WalkPatternGenerator::regenerate_plan() {
  // Future steps from the current one, until the plan covers the preview horizon.
  const std::int64_t horizon = cycle_ + preview_.config().preview_samples + 1;
  plan_size_ = 1;
  while (plan_size_ < plan_.size() && plan_[plan_size_ - 1].end_cycle <= horizon) {
    if (!make_next(plan_[plan_size_ - 1], &plan_[plan_size_])) break;
    ++plan_size_;
  }
}

Eigen::Vector2d WalkPatternGenerator::step_zmp(const PlannedStep& s, std::int64_t cycle) {
  const std::int64_t t = cycle - s.start_cycle;
  if (t >= s.ds_cycles) return s.zmp_end_W;
  const double w = static_cast<double>(std::max<std::int64_t>(t, 0)) / s.ds_cycles;
  return s.zmp_start_W + w * (s.zmp_end_W - s.zmp_start_W);
}

Eigen::Vector2d WalkPatternGenerator::zmp_reference(std::int64_t cycle) const {
  std::size_t i = 0;
  while (i + 1 < plan_size_ && plan_[i + 1].start_cycle <= cycle)
    ++i;
  return step_zmp(plan_[i], cycle);
}

const WalkOutput& WalkPatternGenerator::step() {
  update_command();
  // A walk asked for while standing: the stand ends after the start delay (the preview sees the
  // weight shift coming); called off before that, the stand goes on.
  if (plan_[0].kind == PlannedStep::Kind::kStand) {
    if (target_.walk && plan_[0].end_cycle == PlannedStep::kNever) {
      plan_[0].end_cycle = cycle_ + start_delay_cycles_;
    } else if (!target_.walk && plan_[0].end_cycle != PlannedStep::kNever) {
      plan_[0].end_cycle = PlannedStep::kNever;
    }
  }
  regenerate_plan();

  // Preview control over the ZMP reference from this cycle on.
  {
    std::size_t i = 0;
    for (std::size_t j = 0; j < ref_x_.size(); ++j) {
      const std::int64_t c = cycle_ + static_cast<std::int64_t>(j);
      while (i + 1 < plan_size_ && plan_[i + 1].start_cycle <= c)
        ++i;
      const Eigen::Vector2d p = step_zmp(plan_[i], c);
      ref_x_[j] = p.x();
      ref_y_[j] = p.y();
    }
  }
  preview_.step(&com_x_, ref_x_.data());
  preview_.step(&com_y_, ref_y_.data());

  // Next cycle; move on to the next step when the current one is over.
  ++cycle_;
  if (plan_size_ > 1 && cycle_ >= plan_[0].end_cycle) {
    std::rotate(plan_.begin(), plan_.begin() + 1, plan_.begin() + static_cast<long>(plan_size_));
    --plan_size_;
    ++step_index_;
  }
  regenerate_plan();
  compute_output();
  return output_;
}

void WalkPatternGenerator::compute_output() {
  WalkOutput& o = output_;
  const PlannedStep& s = plan_[0];
  o.cycle = cycle_;
  o.step_index = step_index_;
  o.command = filtered_;
  o.walking = s.kind == PlannedStep::Kind::kWalk;

  // Feet: the stance foot planted, the swing foot on its path during the single support.
  Pose2 left = s.left_start;
  Pose2 right = s.right_start;
  double lift_l = 0.0;
  double lift_r = 0.0;
  o.phase = SupportPhase::kDouble;
  const std::int64_t t = cycle_ - s.start_cycle;
  if (s.kind == PlannedStep::Kind::kWalk && t >= s.ds_cycles) {
    const auto ss = static_cast<double>(s.end_cycle - s.start_cycle - s.ds_cycles);
    const double phase = static_cast<double>(t - s.ds_cycles) / ss;
    const Pose2 swing_from = s.stance == Side::kLeft ? s.right_start : s.left_start;
    const Pose2 swing = interpolate(swing_from, s.swing_target, quintic_blend(phase));
    const double lift = params_.foot_lift_m * lift_profile(phase);
    if (s.stance == Side::kLeft) {
      right = swing;
      lift_r = lift;
      o.phase = SupportPhase::kLeft;
    } else {
      left = swing;
      lift_l = lift;
      o.phase = SupportPhase::kRight;
    }
  }
  o.left_foot = left;
  o.right_foot = right;
  o.X_WSl = sole_in_world(left, lift_l);
  o.X_WSr = sole_in_world(right, lift_r);

  // The LIPM's centre of mass and ZMP.
  o.p_WCom_m = Eigen::Vector3d(com_x_.c_m, com_y_.c_m, com_height_m_);
  o.v_WCom_mps = Eigen::Vector2d(com_x_.cd_mps, com_y_.cd_mps);
  o.p_WZmp_m = Eigen::Vector2d(preview_.zmp(com_x_), preview_.zmp(com_y_));
  o.p_WZmpRef_m = step_zmp(s, cycle_);

  // Torso: heading between the feet, at its height, placed so that the whole-body centre of mass
  // is on the planned one (fixed-point passes over the leg inverse kinematics).
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear() =
      rotation_from_rpy(0.0, params_.torso_pitch_rad, 0.5 * (left.yaw_rad + right.yaw_rad));
  Eigen::Vector3d p_TCom = params_.p_TCom_m;
  LegIkResult ik_l;
  LegIkResult ik_r;
  for (int it = 0; it <= params_.com_iterations; ++it) {
    const Eigen::Vector3d p_WCom_offset = X_WT.linear() * p_TCom;
    X_WT.translation() =
        Eigen::Vector3d(o.p_WCom_m.x() - p_WCom_offset.x(), o.p_WCom_m.y() - p_WCom_offset.y(),
                        params_.torso_height_m);
    const Eigen::Isometry3d X_TW = X_WT.inverse();
    ik_l = leg_inverse_kinematics(model_.left, X_TW * o.X_WSl);
    ik_r = leg_inverse_kinematics(model_.right, X_TW * o.X_WSr);
    if (model_.body.total_mass_kg <= 0.0) break;
    p_TCom = centre_of_mass_B(model_.body, model_.left, ik_l.q_rad, model_.right, ik_r.q_rad);
  }
  o.X_WT = X_WT;
  o.p_WComBody_m = X_WT * p_TCom;
  o.reachable = ik_l.reachable && ik_r.reachable;
  o.within_limits = ik_l.within_limits && ik_r.within_limits;

  // Balance feedback offsets, the same on both legs, then the limits.
  const BalanceGains& g = params_.balance;
  auto offset = [&](double gain, double rate) {
    return std::clamp(gain * rate, -g.max_offset_rad, g.max_offset_rad);
  };
  const double hip_pitch = offset(g.hip_pitch_per_pitch_rate_s, pitch_rate_radps_);
  const double ankle_pitch = offset(g.ankle_pitch_per_pitch_rate_s, pitch_rate_radps_);
  const double hip_roll = offset(g.hip_roll_per_roll_rate_s, roll_rate_radps_);
  const double ankle_roll = offset(g.ankle_roll_per_roll_rate_s, roll_rate_radps_);
  for (int side = 0; side < 2; ++side) {
    const LegGeometry& leg = side == 0 ? model_.left : model_.right;
    LegAngles q = side == 0 ? ik_l.q_rad : ik_r.q_rad;
    q[kHipPitch] += hip_pitch;
    q[kAnklePitch] += ankle_pitch;
    q[kHipRoll] += hip_roll;
    q[kAnkleRoll] += ankle_roll;
    for (std::size_t j = 0; j < q.size(); ++j)
      q[j] = std::clamp(q[j], leg.lower_rad[j], leg.upper_rad[j]);
    (side == 0 ? o.left_q_rad : o.right_q_rad) = q;
  }

  // Arm swing against the legs.
  const Eigen::Isometry3d X_TW = X_WT.inverse();
  const double dx = (X_TW * o.X_WSl).translation().x() - (X_TW * o.X_WSr).translation().x();
  const double arm = std::clamp(params_.arm_swing_rad_per_m * dx, -params_.arm_swing_max_rad,
                                params_.arm_swing_max_rad);
  o.l_shoulder_pitch_rad = arm;
  o.r_shoulder_pitch_rad = -arm;
}

}  // namespace bunnysim
