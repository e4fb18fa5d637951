#include "sim/record/gaze_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

}  // namespace

double rms_of(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (const double v : values)
    sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

double p95_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  for (double& v : values)
    v = std::abs(v);
  // Nearest rank: the smallest value with at least 95 % of the values at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(values.size())));
  const auto k = std::clamp<std::size_t>(rank, 1, values.size()) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

GazeMetricsRecorder::GazeMetricsRecorder(Simulator& sim, std::string name,
                                         const PhysicsWorld& physics,
                                         const GazeMetricsConfig& config,
                                         const std::string& camera_sensor,
                                         const std::string& tilt_joint)
    : Component(sim, std::move(name)),
      physics_(physics),
      config_(config),
      clock_(*this, "gaze_metrics", Phase::kSense,
             ClockDomain::from_frequency("gaze_metrics", config.rate_hz),
             [this](std::int64_t edge) { sample(edge); }) {
  const RobotModel& model = physics.model();
  const int sensor = model.find_sensor(camera_sensor);
  if (sensor < 0) fail("metrics: the robot has no camera '" + camera_sensor + "'");
  const SensorMount& mount = model.sensors()[static_cast<std::size_t>(sensor)];
  camera_link_ = mount.link;
  X_LC_ = mount.X_LS;
  const int joint = model.find_joint(tilt_joint);
  if (joint < 0) fail("metrics: the robot has no joint '" + tilt_joint + "'");
  tilt_movable_ = model.movable_index(joint);
  // The head: the parent link of the eye's pan joint (the joint above the tilt's parent).
  const Joint& tilt = model.joints()[static_cast<std::size_t>(joint)];
  const Link& eye_base = model.links()[static_cast<std::size_t>(tilt.parent_link)];
  head_link_ = eye_base.parent_joint >= 0
                   ? model.joints()[static_cast<std::size_t>(eye_base.parent_joint)].parent_link
                   : tilt.parent_link;
  samples_.reserve(static_cast<std::size_t>(config.rate_hz * 120));
  clock_.start();
}

void GazeMetricsRecorder::sample(std::int64_t) {
  const Eigen::Isometry3d X_WC = physics_.X_WL(camera_link_) * X_LC_;
  const Eigen::Vector3d v_C =
      (X_WC.linear().transpose() * (config_.target_W - X_WC.translation())).normalized();
  const double vertical_rad = std::atan2(v_C.y(), v_C.z());
  GazeSample s;
  s.t = now();
  s.gaze_error_deg = std::acos(std::clamp(v_C.z(), -1.0, 1.0)) * kDegPerRad;
  s.vertical_error_deg = vertical_rad * kDegPerRad;
  if (have_last_) {
    const double dt = seconds_from_ticks(now() - last_t_);
    // The angle between consecutive directions (exact for any size), over the interval.
    const double angle = std::atan2(last_v_C_.cross(v_C).norm(), last_v_C_.dot(v_C));
    s.slip_deg_s = angle / dt * kDegPerRad;
    s.vertical_slip_deg_s = (vertical_rad - last_vertical_rad_) / dt * kDegPerRad;
  }
  // The head's pitch, nose down positive: its forward (x) axis below the horizontal.
  const Eigen::Isometry3d X_WH = physics_.X_WL(head_link_);
  s.head_pitch_deg = std::asin(std::clamp(-X_WH.linear().col(0).z(), -1.0, 1.0)) * kDegPerRad;
  s.eye_tilt_deg = physics_.joint_state(tilt_movable_).position_rad * kDegPerRad;
  s.eye_tilt_command_deg =
      tilt_command_ ? tilt_command_() * kDegPerRad : std::numeric_limits<double>::quiet_NaN();
  if (have_last_) samples_.push_back(s);
  have_last_ = true;
  last_v_C_ = v_C;
  last_vertical_rad_ = vertical_rad;
  last_t_ = now();
}

nlohmann::ordered_json GazeMetricsRecorder::metrics() const {
  std::vector<double> error, vertical, slip, vertical_slip;
  for (const GazeSample& s : samples_) {
    if (s.t < config_.start) continue;
    error.push_back(s.gaze_error_deg);
    vertical.push_back(s.vertical_error_deg);
    slip.push_back(s.slip_deg_s);
    vertical_slip.push_back(s.vertical_slip_deg_s);
  }
  nlohmann::ordered_json j;
  j["gaze_error_rms_deg"] = rms_of(error);
  j["gaze_error_p95_deg"] = p95_of(error);
  j["retinal_slip_rms_deg_s"] = rms_of(slip);
  j["retinal_slip_p95_deg_s"] = p95_of(slip);
  j["gaze_error_vertical_rms_deg"] = rms_of(vertical);
  j["gaze_error_vertical_p95_deg"] = p95_of(vertical);
  j["retinal_slip_vertical_rms_deg_s"] = rms_of(vertical_slip);
  j["retinal_slip_vertical_p95_deg_s"] = p95_of(vertical_slip);
  j["samples"] = error.size();
  return j;
}

}  // namespace bunnysim
