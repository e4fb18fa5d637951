#include "controllers/vergence/eye_geometry.h"

#include <cmath>
#include <limits>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

constexpr double kCountsPerServoDeg = 3.0;  // 1/540 ms counts; Titch44: 1.5-2.5 ms for ±90°
constexpr double kCentreCounts = 1080.0;    // 2.0 ms

}  // namespace

EyeGeometry::EyeGeometry(const RobotModel& model) : model_(model) {
  const char* const kPrefix[] = {"l", "r"};
  const char* const kCamera[] = {"left_eye", "right_eye"};
  const auto zero = model.link_poses();
  for (int e = 0; e < 2; ++e) {
    EyeJoints& eye = eyes_[static_cast<std::size_t>(e)];
    eye.camera = model.find_sensor(kCamera[e]);
    if (eye.camera < 0)
      throw SimError(std::string("eye geometry: no camera '") + kCamera[e] + "' in " +
                     model.source_path());
    const SensorMount& mount = model.sensors()[static_cast<std::size_t>(eye.camera)];
    eye.focal_px = 0.5 * mount.width_px / std::tan(0.5 * mount.horizontal_fov_rad);
    const Eigen::Isometry3d X_WC = zero[static_cast<std::size_t>(mount.link)] * mount.X_LS;
    const char* const kJoint[] = {"_eye_pan", "_eye_tilt"};
    for (int j = 0; j < 2; ++j) {
      const std::string name = std::string(kPrefix[e]) + kJoint[j];
      const int joint = model.find_joint(name);
      if (joint < 0)
        throw SimError("eye geometry: no joint '" + name + "' in " + model.source_path());
      const Joint& spec = model.joints()[static_cast<std::size_t>(joint)];
      eye.joint[static_cast<std::size_t>(j)] = joint;
      eye.movable[static_cast<std::size_t>(j)] = model.movable_index(joint);
      const ActuatorSpec act = spec.actuator.value_or(ActuatorSpec{});
      eye.pwm_channel[static_cast<std::size_t>(j)] = act.pwm_channel;
      eye.direction[static_cast<std::size_t>(j)] = act.direction;
      eye.zero_offset_rad[static_cast<std::size_t>(j)] = act.zero_offset_rad;
      // The joint's axis in the camera frame (the child link frame is the joint frame at zero).
      const Eigen::Vector3d a_W =
          zero[static_cast<std::size_t>(spec.child_link)].linear() * spec.axis_J;
      const Eigen::Vector3d a_C = X_WC.linear().transpose() * a_W;
      const Eigen::Vector3d motion = a_C.cross(Eigen::Vector3d::UnitZ());
      if (j == 0) eye.pan_gain_x = motion.x();
      if (j == 1) eye.tilt_gain_y = motion.y();
    }
    if (std::abs(eye.pan_gain_x) < 0.5 || std::abs(eye.tilt_gain_y) < 0.5) {
      throw SimError(std::string("eye geometry: the pan and tilt joints of ") + kCamera[e] +
                     " do not turn it about its image axes");
    }
  }
  const Joint& pan = model.joints()[static_cast<std::size_t>(eyes_[0].joint[0])];
  head_link_ = pan.parent_link;
}

double EyeGeometry::counts_for_angle(int index, int j, double q_rad) const {
  const EyeJoints& e = eye(index);
  const double servo_rad = e.direction[static_cast<std::size_t>(j)] *
                           (q_rad - e.zero_offset_rad[static_cast<std::size_t>(j)]);
  return kCentreCounts + kCountsPerServoDeg * servo_rad * 180.0 / M_PI;
}

double EyeGeometry::angle_for_counts(int index, int j, double counts) const {
  const EyeJoints& e = eye(index);
  const double servo_rad = (counts - kCentreCounts) / kCountsPerServoDeg * M_PI / 180.0;
  return e.zero_offset_rad[static_cast<std::size_t>(j)] +
         e.direction[static_cast<std::size_t>(j)] * servo_rad;
}

Eigen::Isometry3d EyeGeometry::X_HC(int index, double pan_rad, double tilt_rad) const {
  std::vector<double> q(model_.movable_joints().size(), 0.0);
  const EyeJoints& e = eye(index);
  q[static_cast<std::size_t>(e.movable[0])] = pan_rad;
  q[static_cast<std::size_t>(e.movable[1])] = tilt_rad;
  const auto poses = model_.link_poses(q);
  const SensorMount& mount = model_.sensors()[static_cast<std::size_t>(e.camera)];
  return poses[static_cast<std::size_t>(head_link_)].inverse() *
         poses[static_cast<std::size_t>(mount.link)] * mount.X_LS;
}

double EyeGeometry::fixation_distance_m(const std::array<double, 2>& pan_rad,
                                        const std::array<double, 2>& tilt_rad) const {
  const Eigen::Isometry3d L = X_HC(0, pan_rad[0], tilt_rad[0]);
  const Eigen::Isometry3d R = X_HC(1, pan_rad[1], tilt_rad[1]);
  // Closest points of the rays p = cL + s·dL and q = cR + t·dR.
  const Eigen::Vector3d cL = L.translation(), dL = L.linear().col(2);
  const Eigen::Vector3d cR = R.translation(), dR = R.linear().col(2);
  const Eigen::Vector3d w = cL - cR;
  const double b = dL.dot(dR), d = dL.dot(w), e = dR.dot(w);
  const double denom = 1.0 - b * b;
  if (denom < 1e-12) return std::numeric_limits<double>::infinity();
  const double s = (b * e - d) / denom;
  const double t = (e - b * d) / denom;
  if (s <= 0.0 || t <= 0.0) return std::numeric_limits<double>::infinity();
  return s;
}

std::array<double, 2> EyeGeometry::toe_in_pan_rad(double distance_m) const {
  const Eigen::Isometry3d L0 = X_HC(0, 0.0, 0.0);
  const Eigen::Isometry3d R0 = X_HC(1, 0.0, 0.0);
  const Eigen::Vector3d p_H =
      0.5 * (L0.translation() + R0.translation()) + distance_m * L0.linear().col(2);
  std::array<double, 2> pan = {0.0, 0.0};
  for (int e = 0; e < 2; ++e) {
    double& q = pan[static_cast<std::size_t>(e)];
    // Turn until the point is on the axis: each step centres its image by the small-angle law.
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p_C = X_HC(e, q, 0.0).inverse() * p_H;
      q += std::atan2(p_C.x(), p_C.z()) / eye(e).pan_gain_x;
    }
  }
  return pan;
}

}  // namespace bunnysim
