#include "controllers/football/ball_approach.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

int movable_of(const RobotModel& model, const char* joint, const std::string& who) {
  const int j = model.find_joint(joint);
  const int m = j >= 0 ? model.movable_index(j) : -1;
  if (m < 0) throw SimError(who + ": the robot has no movable joint " + joint);
  return m;
}

/// The median distance and the median bearing of `sightings` (each on its own).
BallEstimate median_of(std::vector<BallEstimate> sightings) {
  BallEstimate e;
  if (sightings.empty()) return e;
  const std::size_t mid = sightings.size() / 2;
  std::nth_element(
      sightings.begin(), sightings.begin() + static_cast<std::ptrdiff_t>(mid), sightings.end(),
      [](const BallEstimate& a, const BallEstimate& b) { return a.distance_m < b.distance_m; });
  e.distance_m = sightings[mid].distance_m;
  std::nth_element(
      sightings.begin(), sightings.begin() + static_cast<std::ptrdiff_t>(mid), sightings.end(),
      [](const BallEstimate& a, const BallEstimate& b) { return a.bearing_rad < b.bearing_rad; });
  e.bearing_rad = sightings[mid].bearing_rad;
  e.valid = true;
  return e;
}

}  // namespace

BallApproach::BallApproach(Simulator& sim, std::string name, const RobotModel& model,
                           WalkingController& walk, ProcessorCard* card,
                           const BallApproachConfig& config)
    : Component(sim, std::move(name)),
      model_(model),
      walk_(walk),
      card_(card),
      config_(config),
      eyes_(model),
      tick_(*this, this->name() + ".decide", Phase::kControl,
            ClockDomain::from_frequency("football_decide", config.rate_hz),
            [this](std::int64_t edge) { decide(edge); }) {
  neck_yaw_ = movable_of(model, "neck_yaw", this->name());
  neck_pitch_ = movable_of(model, "neck_pitch", this->name());
  if (card_ != nullptr) task_ = card_->add_task(TaskConfig{this->name(), std::nullopt});
  tick_.start();
}

BallEstimate BallApproach::locate(double cx_px, double cy_px, double eye_pan_rad,
                                  double eye_tilt_rad, double neck_yaw_rad, double neck_pitch_rad,
                                  double torso_height_m, double torso_pitch_rad) const {
  const EyeJoints& left = eyes_.eye(0);
  std::vector<double> q(model_.movable_joints().size(), 0.0);
  q[static_cast<std::size_t>(neck_yaw_)] = neck_yaw_rad;
  q[static_cast<std::size_t>(neck_pitch_)] = neck_pitch_rad;
  q[static_cast<std::size_t>(left.movable[0])] = eye_pan_rad;
  q[static_cast<std::size_t>(left.movable[1])] = eye_tilt_rad;
  const auto poses = model_.link_poses(q);
  const SensorMount& mount = model_.sensors()[static_cast<std::size_t>(left.camera)];
  // The camera in the torso frame T (the model's root), then in the ground frame G.
  const Eigen::Isometry3d X_TC = poses[static_cast<std::size_t>(model_.root_link())].inverse() *
                                 poses[static_cast<std::size_t>(mount.link)] * mount.X_LS;
  Eigen::Isometry3d X_GT = Eigen::Isometry3d::Identity();
  X_GT.translation() = Eigen::Vector3d(0.0, 0.0, torso_height_m);
  X_GT.linear() = Eigen::AngleAxisd(torso_pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Isometry3d X_GC = X_GT * X_TC;
  // The ray through the centroid (optical frame: z forward, x right, y down).
  const Eigen::Vector3d d_C((cx_px - 319.5) / left.focal_px, (cy_px - 239.5) / left.focal_px, 1.0);
  const Eigen::Vector3d d_G = X_GC.linear() * d_C.normalized();
  const Eigen::Vector3d o_G = X_GC.translation();
  BallEstimate e;
  const double drop_m = o_G.z() - config_.ball_radius_m;
  if (d_G.z() >= -1e-6 || drop_m <= 0.0) return e;  // at or above the horizon
  const Eigen::Vector3d p_G = o_G + (drop_m / -d_G.z()) * d_G;
  e.valid = true;
  e.distance_m = std::hypot(p_G.x(), p_G.y());
  e.bearing_rad = std::atan2(p_G.y(), p_G.x());
  return e;
}

void BallApproach::on_sighting(const BallSighting& sighting) {
  latest_ = sighting;
  ++sightings_;
}

void BallApproach::decide(std::int64_t /*edge*/) {
  if (walk_.stage() != WalkStage::kWalking) return;
  if (card_ == nullptr) {
    act();
    return;
  }
  // The ray, the plane and the law: a forward-kinematics pass and a few dozen flops.
  Work work;
  work.add(WorkKind::kCall, 8);
  work.add(WorkKind::kMatrixFlop, 600);
  card_->submit(task_, work, [this](const CompletedJob&) { act(); });
}

void BallApproach::act() {
  const WalkParams& plan = walk_.generator().params();
  WalkCommand command;
  command.walk = true;
  // Only sightings that came in since the last decision count (none: not seen).
  const bool fresh = sightings_ > used_;
  used_ = sightings_;
  if (fresh && latest_.seen) {
    // With the VOR on, the eyes hold the tilt command against every pitch of the head since
    // the stabiliser's calibration at power-on (the robot upright, the neck as placed): the
    // gaze is that of the placed neck and an upright torso, whatever the neck and lean are now.
    const BallSighting& t = latest_;
    const bool vor = t.vor_drives_tilt;
    const BallEstimate sighting =
        locate(t.cx_px, t.cy_px, t.eye_pan_rad, t.eye_tilt_rad, t.neck_yaw_rad,
               vor ? t.neck_start_pitch_rad : t.neck_pitch_rad, plan.torso_height_m,
               vor ? 0.0 : plan.torso_pitch_rad);
    if (sighting.valid) recent_.push_back(sighting);
    if (recent_.size() > static_cast<std::size_t>(config_.median_of))
      recent_.erase(recent_.begin());
    estimate_ = median_of(recent_);
  } else {
    recent_.clear();
    estimate_.valid = false;
  }
  if (estimate_.valid) {
    if (first_seen_at_ < 0) first_seen_at_ = now();
    last_seen_at_ = now();
    last_bearing_rad_ = estimate_.bearing_rad;
  }
  if (step_ != Step::kApproach) {
    walk_.set_command(line_up_and_kick());
    return;
  }
  if (estimate_.valid) {
    const double b = estimate_.bearing_rad;
    const double max_turn = config_.max_turn_deg_s * kRadPerDeg;
    const bool facing = std::abs(b) < config_.walk_bearing_deg * kRadPerDeg;
    const double to_go_m = estimate_.distance_m - config_.stop_distance_m;
    const bool stay = reached_ && to_go_m < config_.restart_margin_m;
    if ((to_go_m <= 0.0 && facing) || stay) {
      // Reached: stand before it.
      if (!reached_) reached_at_ = now();
      reached_ = true;
      command.walk = false;
      if (config_.kick) {
        // Line up with the foot on the ball's side.
        step_ = Step::kLineUp;
        kick_side_ = b >= 0.0 ? KickSide::kLeft : KickSide::kRight;
        line_up_started_at_ = now();
      }
    } else {
      reached_ = false;
      command.wz_radps = std::clamp(config_.turn_gain_per_s * b, -max_turn, max_turn);
      if (facing && to_go_m > 0.0) {
        const double slow = std::clamp(to_go_m / config_.slow_distance_m, 0.0, 1.0);
        command.vx_mps = std::max(0.02, slow * config_.max_speed_m_s);
      }
    }
  } else if (last_seen_at_ < 0 ||
             seconds_from_ticks(now() - last_seen_at_) > config_.search_after_s) {
    // Not seen for a while (or never, once the tracker's scan has had its time): turn in place
    // towards where it was last seen.
    if (last_seen_at_ >= 0 || seconds_from_ticks(now()) > config_.search_after_s) {
      command.wz_radps =
          std::copysign(config_.search_turn_deg_s * kRadPerDeg, last_bearing_rad_ >= 0 ? 1 : -1);
    }
  } else {
    command = walk_.command();  // briefly lost: keep going as before
  }
  walk_.set_command(command);
}

WalkCommand BallApproach::line_up_and_kick() {
  WalkCommand stand;
  stand.walk = false;
  if (step_ == Step::kKick) {
    // Stand through the kick; once it has been played, go after the ball again.
    if (walk_.kicks_done() > kicks_done_at_request_ && !walk_.kicking() && !walk_.pending_kick()) {
      step_ = Step::kApproach;
      reached_ = false;
    }
    return stand;
  }
  if (seconds_from_ticks(now() - line_up_started_at_) > config_.line_up_timeout_s) {
    step_ = Step::kApproach;  // give up; the approach starts over
    reached_ = false;
    return stand;
  }
  if (!estimate_.valid) {
    // Out of sight this close (below the eyes' view): stand and let the tracker find it; give
    // up lining up once the search would start.
    if (last_seen_at_ < 0 || seconds_from_ticks(now() - last_seen_at_) > config_.search_after_s) {
      step_ = Step::kApproach;
      reached_ = false;
    }
    return stand;
  }
  if (estimate_.distance_m > config_.stop_distance_m + config_.restart_margin_m) {
    step_ = Step::kApproach;  // the ball has moved away
    reached_ = false;
    return stand;
  }
  const double x_m = estimate_.distance_m * std::cos(estimate_.bearing_rad);
  const double y_m = estimate_.distance_m * std::sin(estimate_.bearing_rad);
  const double side = kick_side_ == KickSide::kLeft ? 1.0 : -1.0;
  const double error_x_m = x_m - config_.kick_ball_x_m;
  const double error_y_m = y_m - side * config_.kick_ball_y_m;
  const double tolerance_m = config_.line_up_tolerance_m;
  if (std::abs(error_x_m) <= tolerance_m && std::abs(error_y_m) <= tolerance_m) {
    // In place: ask for the kick now. The walking controller stops (a closing step) and kicks
    // once it stands still; judging again after the stop does not work, because the estimate
    // of a ball this close is not trusted then (it jumped by 5–10 cm while the feet closed).
    walk_.request_kick(kick_side_);
    ++kicks_requested_;
    kicks_done_at_request_ = walk_.kicks_done();
    step_ = Step::kKick;
    return stand;
  }
  WalkCommand step;
  step.walk = true;
  const double v_max = config_.line_up_max_speed_m_s;
  step.vx_mps = std::clamp(config_.line_up_gain_per_s * error_x_m, -v_max, v_max);
  step.vy_mps = std::clamp(config_.line_up_gain_per_s * error_y_m, -v_max, v_max);
  return step;
}

}  // namespace bunnysim
