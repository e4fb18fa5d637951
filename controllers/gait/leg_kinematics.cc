// Leg geometry from the robot model, forward kinematics and the closed-form inverse kinematics.
#include "controllers/gait/leg_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

constexpr double kPi = std::numbers::pi;

// The canonical axis of each leg joint (LegJoint order): yaw z, roll x, pitch y ×3, roll x.
const std::array<Eigen::Vector3d, kLegJointCount>& canonical_axes() {
  static const std::array<Eigen::Vector3d, kLegJointCount> kAxes = {
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
      Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  return kAxes;
}

Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix();
}
Eigen::Matrix3d rot_y(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix();
}
Eigen::Matrix3d rot_z(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix();
}

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // in [−π, π]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// Angle of a vector in the sagittal (x–z) plane of a leg, measured from straight down (−z)
// toward forward (+x). A rotation by θ about +y lowers it by θ: angle(Ry(θ)u) = angle(u) − θ.
double sagittal_angle(double ux, double uz) {
  return std::atan2(ux, -uz);
}

SimError model_error(const RobotModel& model, int line, const std::string& message) {
  return SimError(message, ErrorContext{model.source_path(), line, 0, std::nullopt, "gait"});
}

// Lowest point and x–y extent of a link's collision geometry in its own frame.
struct LinkBounds {
  Eigen::AlignedBox3d box;
};

void extend_by_collision(const RobotModel& model, const CollisionElement& c, LinkBounds* out) {
  const Geometry& g = c.geometry;
  auto add_box = [&](const Eigen::Vector3d& half) {
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                   (i & 4) ? half.z() : -half.z());
      out->box.extend(c.X_LG * corner);
    }
  };
  switch (g.kind) {
    case Geometry::Kind::kBox:
      add_box(0.5 * g.box_size_m);
      break;
    case Geometry::Kind::kSphere:
      out->box.extend(c.X_LG.translation() - Eigen::Vector3d::Constant(g.radius_m));
      out->box.extend(c.X_LG.translation() + Eigen::Vector3d::Constant(g.radius_m));
      break;
    case Geometry::Kind::kCylinder:
      add_box(Eigen::Vector3d(g.radius_m, g.radius_m, 0.5 * g.length_m));
      break;
    case Geometry::Kind::kCapsule:
      add_box(Eigen::Vector3d(g.radius_m, g.radius_m, 0.5 * g.length_m + g.radius_m));
      break;
    case Geometry::Kind::kMesh:
      if (g.mesh_index >= 0 && g.mesh_index < static_cast<int>(model.meshes().size())) {
        for (const Eigen::Vector3f& v :
             model.meshes()[static_cast<std::size_t>(g.mesh_index)].vertices_m) {
          out->box.extend(c.X_LG * v.cast<double>());
        }
      }
      break;
  }
}

}  // namespace

LegGeometry leg_geometry_from_model(const RobotModel& model, Side side) {
  LegGeometry leg;
  leg.side = side;
  const std::string prefix = side == Side::kLeft ? "l_" : "r_";
  constexpr double kTol = 1e-9;

  int expected_parent = model.root_link();
  std::array<double, kLegJointCount> offset_down_m = {};
  for (int j = 0; j < kLegJointCount; ++j) {
    const std::string name = prefix + kLegJointSuffixes[static_cast<std::size_t>(j)];
    const int index = model.find_joint(name);
    if (index < 0) {
      throw model_error(model, 0,
                        "joint '" + name +
                            "' not found: the walking gait expects the six leg "
                            "joints " +
                            prefix + "hip_yaw … " + prefix + "ankle_roll");
    }
    const Joint& joint = model.joints()[static_cast<std::size_t>(index)];
    leg.joint_names[static_cast<std::size_t>(j)] = name;
    if (joint.type != Joint::Type::kRevolute) {
      throw model_error(model, joint.source_line,
                        "joint '" + name + "' must be revolute (with limits) for the walking gait");
    }
    if (joint.parent_link != expected_parent) {
      const std::string parent = expected_parent >= 0
                                     ? model.links()[static_cast<std::size_t>(expected_parent)].name
                                     : "?";
      throw model_error(model, joint.source_line,
                        "joint '" + name + "' must have link '" + parent +
                            "' as its parent: the leg is expected as one chain from the base");
    }
    if (!joint.X_PJ.linear().isIdentity(kTol)) {
      throw model_error(model, joint.source_line,
                        "joint '" + name +
                            "' has a rotated origin; the analytic leg inverse "
                            "kinematics expects rpy=\"0 0 0\" (leg frames parallel to the base)");
    }
    const Eigen::Vector3d& canonical = canonical_axes()[static_cast<std::size_t>(j)];
    if ((joint.axis_J - canonical).norm() < kTol) {
      leg.axis_sign[static_cast<std::size_t>(j)] = 1;
    } else if ((joint.axis_J + canonical).norm() < kTol) {
      leg.axis_sign[static_cast<std::size_t>(j)] = -1;
    } else {
      throw model_error(model, joint.source_line,
                        "joint '" + name + "' axis must be ±(" + std::to_string(canonical.x()) +
                            " " + std::to_string(canonical.y()) + " " +
                            std::to_string(canonical.z()) + ") for the walking gait");
    }
    const Eigen::Vector3d p = joint.X_PJ.translation();
    if (j == 0) {
      leg.p_BY_m = p;
    } else {
      if (std::abs(p.x()) > kTol || std::abs(p.y()) > kTol || p.z() > kTol) {
        throw model_error(model, joint.source_line,
                          "joint '" + name +
                              "' origin must lie straight below its parent joint "
                              "(xyz=\"0 0 -d\"): the analytic leg inverse kinematics needs it");
      }
      offset_down_m[static_cast<std::size_t>(j)] = -p.z();
    }
    leg.lower_rad[static_cast<std::size_t>(j)] = joint.lower_rad;
    leg.upper_rad[static_cast<std::size_t>(j)] = joint.upper_rad;
    const Link& child = model.links()[static_cast<std::size_t>(joint.child_link)];
    leg.link_mass[static_cast<std::size_t>(j)] = {child.inertial.mass_kg, child.inertial.p_LCm};
    expected_parent = joint.child_link;
  }
  leg.yaw_to_roll_m = offset_down_m[kHipRoll];
  leg.roll_to_pitch_m = offset_down_m[kHipPitch];
  leg.thigh_m = offset_down_m[kKnee];
  leg.shank_m = offset_down_m[kAnklePitch];
  leg.ankle_pitch_to_roll_m = offset_down_m[kAnkleRoll];
  if (leg.thigh_m <= 0.0 || leg.shank_m <= 0.0) {
    throw model_error(model, 0,
                      "the " + prefix + "knee and " + prefix +
                          "ankle_pitch origins must be below "
                          "their parents (thigh and shank lengths > 0)");
  }

  // The sole: the lowest face of the foot link's collision geometry, in the foot frame.
  const Link& foot = model.links()[static_cast<std::size_t>(expected_parent)];
  LinkBounds bounds;
  for (const CollisionElement& c : foot.collisions)
    extend_by_collision(model, c, &bounds);
  if (bounds.box.isEmpty()) {
    throw model_error(model, foot.source_line,
                      "foot link '" + foot.name +
                          "' has no collision geometry: the walking gait "
                          "takes its sole from it");
  }
  if (bounds.box.min().z() >= 0.0) {
    throw model_error(model, foot.source_line,
                      "foot link '" + foot.name +
                          "': the sole (lowest collision point) must be "
                          "below the ankle roll axis");
  }
  leg.ankle_roll_to_sole_m = -bounds.box.min().z();
  leg.foot_centre_S_m = bounds.box.center().head<2>();
  leg.foot_size_m = bounds.box.sizes().head<2>();
  return leg;
}

Eigen::Matrix3d rotation_from_rpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return rot_z(yaw_rad) * rot_y(pitch_rad) * rot_x(roll_rad);
}

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return {roll, pitch, yaw};
}

Eigen::Isometry3d sole_pose(const Eigen::Vector3d& p_BS_m, double roll_rad, double pitch_rad,
                            double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation_from_rpy(roll_rad, pitch_rad, yaw_rad);
  X.translation() = p_BS_m;
  return X;
}

std::array<Eigen::Isometry3d, kLegJointCount> leg_link_poses(const LegGeometry& leg,
                                                             const LegAngles& q_rad) {
  // Joint offsets (straight down) before each joint, and each joint's rotation.
  const std::array<double, kLegJointCount> down = {
      0.0,         leg.yaw_to_roll_m, leg.roll_to_pitch_m,
      leg.thigh_m, leg.shank_m,       leg.ankle_pitch_to_roll_m};
  std::array<Eigen::Isometry3d, kLegJointCount> X_BL;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = leg.p_BY_m;
  for (int j = 0; j < kLegJointCount; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (j > 0) X.translate(Eigen::Vector3d(0.0, 0.0, -down[k]));
    const double theta = leg.axis_sign[k] * q_rad[k];
    X.rotate(Eigen::AngleAxisd(theta, canonical_axes()[k]));
    X_BL[k] = X;
  }
  return X_BL;
}

Eigen::Isometry3d leg_forward_kinematics(const LegGeometry& leg, const LegAngles& q_rad) {
  Eigen::Isometry3d X_BS = leg_link_poses(leg, q_rad)[kAnkleRoll];
  X_BS.translate(Eigen::Vector3d(0.0, 0.0, -leg.ankle_roll_to_sole_m));
  return X_BS;
}

LegIkResult leg_inverse_kinematics(const LegGeometry& leg, const Eigen::Isometry3d& X_BS,
                                   const LegIkOptions& options) {
  if (!X_BS.matrix().allFinite()) {
    throw SimError("leg inverse kinematics: the sole pose target is not finite",
                   ErrorContext{"", 0, 0, std::nullopt, "gait"});
  }
  LegIkResult result;
  const Eigen::Matrix3d& R = X_BS.linear();
  const double l1 = leg.thigh_m;
  const double l2 = leg.shank_m;

  // Ankle roll joint A (the foot link origin) and hip roll joint H (on the yaw axis, so it does
  // not move with the hip yaw), both in B; the ankle roll axis x_a.
  const Eigen::Vector3d p_BA = X_BS.translation() + R.col(2) * leg.ankle_roll_to_sole_m;
  const Eigen::Vector3d p_BH = leg.p_BY_m - Eigen::Vector3d(0.0, 0.0, leg.yaw_to_roll_m);
  const Eigen::Vector3d d = p_BA - p_BH;
  const Eigen::Vector3d x_a = R.col(0);

  // Hip yaw. The pitch axes (hip, knee, ankle) share one direction y_p, normal to the leg plane;
  // H, A, the hip roll axis x_h = Rz(θ1)·x and the ankle roll axis x_a all lie in that plane
  // (every offset between them is along a link's z, itself in the plane). So y_p ∥ n = x_a × d,
  // and x_h ⊥ n fixes θ1: cos θ1·n_x + sin θ1·n_y = 0. Of its two roots, π apart, we take the one
  // with |θ1| ≤ π/2 (the other is far outside any hip yaw range: ±0.8 rad on the Bunny).
  const Eigen::Vector3d n = x_a.cross(d);
  double theta1;
  if (std::hypot(n.x(), n.y()) > 1e-12 * std::max(1.0, n.norm())) {
    theta1 = std::atan2(-n.x(), n.y());
    if (std::cos(theta1) < 0.0) theta1 = wrap_angle(theta1 + kPi);
  } else {
    // Degenerate (n vertical or zero: leg horizontal, or foot axis along the leg): yaw with the
    // foot.
    theta1 = std::atan2(x_a.y(), x_a.x());
  }

  // Hip roll: in the yawed frame, y_p = Rx(θ2)·y = (0, cos θ2, sin θ2) ∥ n, with cos θ2 > 0.
  const Eigen::Matrix3d R_yaw_inv = rot_z(-theta1);
  const Eigen::Vector3d n_y = R_yaw_inv * n;
  double theta2 = 0.0;
  if (std::hypot(n_y.y(), n_y.z()) > 1e-15) {
    theta2 = n_y.y() >= 0.0 ? std::atan2(n_y.z(), n_y.y()) : std::atan2(-n_y.z(), -n_y.y());
  }

  // Foot rotation left for the pitch chain and the ankle roll: M = Ry(θ3+θ4+θ5) · Rx(θ6).
  const Eigen::Matrix3d R_leg_inv = rot_x(-theta2) * R_yaw_inv;
  const Eigen::Matrix3d M = R_leg_inv * R;
  const double theta6 = std::atan2(-M(1, 2), M(1, 1));
  const double pitch_sum = std::atan2(-M(2, 0), M(0, 0));

  // Planar two-link problem in the leg plane (frame after yaw and roll, origin at H): from the
  // hip pitch axis P_h = (0, 0, −roll_to_pitch) to the ankle pitch axis P_a, which sits
  // ankle_pitch_to_roll above A along the ankle block's z = Ry(pitch_sum)·z.
  const Eigen::Vector3d d_L = R_leg_inv * d;
  const Eigen::Vector3d p_a =
      d_L +
      leg.ankle_pitch_to_roll_m * Eigen::Vector3d(std::sin(pitch_sum), 0.0, std::cos(pitch_sum));
  const Eigen::Vector3d v = p_a - Eigen::Vector3d(0.0, 0.0, -leg.roll_to_pitch_m);
  const double v_len = std::hypot(v.x(), v.z());
  double cos_knee = (v_len * v_len - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (cos_knee > 1.0) {
    result.reachable = false;
    result.reach_excess_m = v_len - (l1 + l2);
    cos_knee = 1.0;
  } else if (cos_knee < -1.0) {
    // Closer than |l1 − l2| (impossible with equal thigh and shank unless v = 0).
    result.reachable = false;
    result.reach_excess_m = std::abs(l1 - l2) - v_len;
    cos_knee = -1.0;
  }
  const double theta4 = std::acos(cos_knee);  // knee ≥ 0: the shank swings backward
  // Thigh then shank from P_h: Ry(θ3)·[(0,0,−l1) + Ry(θ4)·(0,0,−l2)] = v.
  const double theta3 = sagittal_angle(-l2 * std::sin(theta4), -l1 - l2 * std::cos(theta4)) -
                        sagittal_angle(v.x(), v.z());
  const double theta5 = pitch_sum - theta3 - theta4;

  // URDF angles, limits.
  const std::array<double, kLegJointCount> theta = {theta1, theta2, theta3, theta4, theta5, theta6};
  for (int j = 0; j < kLegJointCount; ++j) {
    const auto k = static_cast<std::size_t>(j);
    double q = wrap_angle(leg.axis_sign[k] * theta[k]);
    constexpr double kLimitTol = 1e-9;
    if (q < leg.lower_rad[k] - kLimitTol || q > leg.upper_rad[k] + kLimitTol) {
      result.within_limits = false;
      result.limited_mask = static_cast<std::uint8_t>(result.limited_mask | (1u << j));
      if (options.clamp_to_limits) q = std::clamp(q, leg.lower_rad[k], leg.upper_rad[k]);
    }
    result.q_rad[k] = q;
  }
  return result;
}

}  // namespace bunnysim
