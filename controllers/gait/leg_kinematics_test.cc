// Leg kinematics: geometry read from models/bunny.urdf against docs/model.md and DESIGN.md §5,
// forward kinematics against RobotModel::link_poses (an independent chain of the URDF joint
// transforms), the inverse kinematics round trip over the walking workspace, the sign conventions
// of docs/model.md, unreachable targets, joint limits, and the whole-body centre of mass.
#include "controllers/gait/leg_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "controllers/gait/body_mass.h"
#include "sim/core/error.h"
#include "sim/model/robot_model.h"

namespace bunnysim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

const RobotModel& bunny() {
  static const RobotModel kModel =
      RobotModel::load(std::string(BUNNYSIM_SOURCE_DIR) + "/models/bunny.urdf");
  return kModel;
}

// A uniform number in [lo, hi) from a 64-bit Mersenne Twister (portable: no std distribution).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

// Angle (rad) of the rotation between two rotation matrices.
double rotation_error_rad(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// The model's movable-joint vector with one leg's angles set.
std::vector<double> model_positions(const RobotModel& model, const LegGeometry& leg,
                                    const LegAngles& q) {
  std::vector<double> positions(model.movable_joints().size(), 0.0);
  for (int j = 0; j < kLegJointCount; ++j) {
    const int m =
        model.movable_index(model.find_joint(leg.joint_names[static_cast<std::size_t>(j)]));
    positions[static_cast<std::size_t>(m)] = q[static_cast<std::size_t>(j)];
  }
  return positions;
}

TEST(LegGeometry, ReadFromTheUrdfMatchesTheDocumentedFigures) {
  // docs/model.md "Geometry and its sources" (DESIGN.md §5 Bioloid type-A offsets): hip yaw axes
  // at (−16, ±33, −65.5) mm, 50 + 32 to the hip pitch axis, thigh and shank 76.4, ankle pitch to
  // roll 32, roll axis to sole 39, foot 101 × 61 centred 5 mm ahead and 8 mm outboard.
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = leg_geometry_from_model(bunny(), side);
    const double s = side_sign(side);
    EXPECT_NEAR(leg.p_BY_m.x(), -0.016, 1e-9);
    EXPECT_NEAR(leg.p_BY_m.y(), s * 0.033, 1e-9);
    EXPECT_NEAR(leg.p_BY_m.z(), -0.0655, 1e-9);
    EXPECT_NEAR(leg.yaw_to_roll_m, 0.050, 1e-9);
    EXPECT_NEAR(leg.roll_to_pitch_m, 0.032, 1e-9);
    EXPECT_NEAR(leg.thigh_m, 0.0764, 1e-9);
    EXPECT_NEAR(leg.shank_m, 0.0764, 1e-9);
    EXPECT_NEAR(leg.ankle_pitch_to_roll_m, 0.032, 1e-9);
    EXPECT_NEAR(leg.ankle_roll_to_sole_m, 0.039, 1e-9);
    EXPECT_NEAR(leg.foot_centre_S_m.x(), 0.005, 1e-9);
    EXPECT_NEAR(leg.foot_centre_S_m.y(), s * 0.008, 1e-9);
    EXPECT_NEAR(leg.foot_size_m.x(), 0.101, 1e-9);
    EXPECT_NEAR(leg.foot_size_m.y(), 0.061, 1e-9);
    for (int sign : leg.axis_sign)
      EXPECT_EQ(sign, 1);  // docs/model.md: axes not mirrored
    // Limits (docs/model.md joint table): roll and yaw limits mirrored, pitch limits shared.
    EXPECT_DOUBLE_EQ(leg.lower_rad[kHipRoll], side == Side::kLeft ? -0.35 : -0.80);
    EXPECT_DOUBLE_EQ(leg.upper_rad[kHipRoll], side == Side::kLeft ? 0.80 : 0.35);
    EXPECT_DOUBLE_EQ(leg.lower_rad[kKnee], 0.0);
    EXPECT_DOUBLE_EQ(leg.upper_rad[kKnee], 2.4);
    EXPECT_DOUBLE_EQ(leg.lower_rad[kAnkleRoll], side == Side::kLeft ? -0.60 : -0.44);
    EXPECT_EQ(leg.joint_names[kKnee], side == Side::kLeft ? "l_knee" : "r_knee");
    EXPECT_GT(leg.link_mass[kHipPitch].mass_kg, 0.05);  // the thigh carries the knee servo
  }
}

TEST(LegKinematics, ZeroPoseSoleIs371mmBelowTheTorso) {
  // docs/model.md "Zero pose": the soles are 371.3 mm below the torso origin, under the hips.
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = leg_geometry_from_model(bunny(), side);
    const Eigen::Isometry3d X_BS = leg_forward_kinematics(leg, LegAngles{});
    EXPECT_NEAR(X_BS.translation().x(), -0.016, 1e-12);
    EXPECT_NEAR(X_BS.translation().y(), side_sign(side) * 0.033, 1e-12);
    EXPECT_NEAR(X_BS.translation().z(), -0.3713, 1e-12);
    EXPECT_TRUE(X_BS.linear().isIdentity(1e-15));
  }
}

TEST(LegKinematics, ForwardKinematicsAgreesWithTheUrdfJointChain) {
  // RobotModel::link_poses composes the URDF <origin> and <axis> of each joint (AngleAxis about
  // axis_J); our chain is built from the extracted lengths. Random angles within the limits.
  std::mt19937_64 rng(20240611);
  double max_pos_err = 0.0;
  double max_rot_err = 0.0;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = leg_geometry_from_model(bunny(), side);
    for (int trial = 0; trial < 500; ++trial) {
      LegAngles q;
      for (int j = 0; j < kLegJointCount; ++j) {
        const auto k = static_cast<std::size_t>(j);
        q[k] = uniform(rng, leg.lower_rad[k], leg.upper_rad[k]);
      }
      const std::vector<Eigen::Isometry3d> X_model =
          bunny().link_poses(model_positions(bunny(), leg, q));
      const auto X_ours = leg_link_poses(leg, q);
      for (int j = 0; j < kLegJointCount; ++j) {
        const Joint& joint = bunny().joints()[static_cast<std::size_t>(
            bunny().find_joint(leg.joint_names[static_cast<std::size_t>(j)]))];
        const Eigen::Isometry3d& a = X_model[static_cast<std::size_t>(joint.child_link)];
        const Eigen::Isometry3d& b = X_ours[static_cast<std::size_t>(j)];
        max_pos_err = std::max(max_pos_err, (a.translation() - b.translation()).norm());
        max_rot_err = std::max(max_rot_err, rotation_error_rad(a.linear(), b.linear()));
      }
      // The sole: the foot link frame moved down to the lowest face of its collision box.
      const Joint& roll =
          bunny()
              .joints()[static_cast<std::size_t>(bunny().find_joint(leg.joint_names[kAnkleRoll]))];
      Eigen::Isometry3d X_BS_model = X_model[static_cast<std::size_t>(roll.child_link)];
      X_BS_model.translate(Eigen::Vector3d(0.0, 0.0, -0.039));
      const Eigen::Isometry3d X_BS = leg_forward_kinematics(leg, q);
      max_pos_err = std::max(max_pos_err, (X_BS.translation() - X_BS_model.translation()).norm());
    }
  }
  EXPECT_LT(max_pos_err, 1e-12);
  EXPECT_LT(max_rot_err, 1e-12);
}

// The walking workspace of the brief: soles ±6 cm forward, ±4 cm lateral of their place under
// the hip yaw axis, 0–4 cm lifted from the walking height (torso 0.345 m above the ground),
// yaw ±30°, roll and pitch ±5°.
struct Workspace {
  double height_m = 0.345;
  double dx_m = 0.06;
  double dy_m = 0.04;
  double lift_m = 0.04;
  double yaw_rad = 30.0 * kDeg;
  double tilt_rad = 5.0 * kDeg;
};

Eigen::Isometry3d workspace_pose(const LegGeometry& leg, const Workspace& w, double fx, double fy,
                                 double fl, double fyaw, double froll, double fpitch) {
  const Eigen::Vector3d p(leg.p_BY_m.x() + fx * w.dx_m, leg.p_BY_m.y() + fy * w.dy_m,
                          -w.height_m + fl * w.lift_m);
  return sole_pose(p, froll * w.tilt_rad, fpitch * w.tilt_rad, fyaw * w.yaw_rad);
}

TEST(LegKinematics, InverseThenForwardReturnsTheTargetOverTheWalkingWorkspace) {
  const Workspace w;
  std::mt19937_64 rng(7);
  double max_pos_err = 0.0;
  double max_rot_err = 0.0;
  int samples = 0;
  int out_of_limits_on_ground = 0;
  int out_of_limits_lifted = 0;
  int flag_mismatches = 0;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = leg_geometry_from_model(bunny(), side);
    auto check = [&](const Eigen::Isometry3d& target) {
      const LegIkResult ik = leg_inverse_kinematics(leg, target, LegIkOptions{false});
      ASSERT_TRUE(ik.reachable);
      // The flags agree with the angles returned (unclamped here).
      bool inside = true;
      for (std::size_t j = 0; j < ik.q_rad.size(); ++j) {
        const bool ok = ik.q_rad[j] >= leg.lower_rad[j] && ik.q_rad[j] <= leg.upper_rad[j];
        inside = inside && ok;
        if (ok == static_cast<bool>(ik.limited_mask & (1u << j))) ++flag_mismatches;
      }
      if (inside != ik.within_limits) ++flag_mismatches;
      if (!ik.within_limits) {
        ++(target.translation().z() < -w.height_m + 1e-9 ? out_of_limits_on_ground
                                                         : out_of_limits_lifted);
      }
      const Eigen::Isometry3d X = leg_forward_kinematics(leg, ik.q_rad);
      max_pos_err = std::max(max_pos_err, (X.translation() - target.translation()).norm());
      max_rot_err = std::max(max_rot_err, rotation_error_rad(X.linear(), target.linear()));
      ++samples;
    };
    // Grid: every corner and mid point of the six-dimensional box (3^6 poses) ...
    for (int i = 0; i < 729; ++i) {
      int k = i;
      double f[6];
      for (double& v : f) {
        v = (k % 3) - 1.0;
        k /= 3;
      }
      check(workspace_pose(leg, w, f[0], f[1], 0.5 * (f[2] + 1.0), f[3], f[4], f[5]));
    }
    // ... and random poses inside it.
    for (int i = 0; i < 20000; ++i) {
      check(workspace_pose(leg, w, uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, 0, 1),
                           uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)));
    }
  }
  // Brief: 0.1 mm and 0.01°; the closed form reaches rounding error.
  EXPECT_LT(max_pos_err, 1e-4);
  EXPECT_LT(max_rot_err, 0.01 * kDeg);
  EXPECT_LT(max_pos_err, 1e-12);
  EXPECT_LT(max_rot_err, 1e-9);
  EXPECT_EQ(samples, 2 * (729 + 20000));
  EXPECT_EQ(flag_mismatches, 0);
  // Feet on the ground, the whole box is inside the URDF joint limits. Lifted, the rear and
  // outer corners break them (mostly ankle pitch, −1.1 rad: the shank nearly horizontal with the
  // foot behind the hip and high); the gait never goes there (walk_pattern_test checks its
  // envelope), and the brief asks only that they be reported.
  EXPECT_EQ(out_of_limits_on_ground, 0);
  EXPECT_LT(out_of_limits_lifted, samples / 4);
  std::printf(
      "IK round trip over %d poses: max position error %.3g m, max rotation error %.3g deg; "
      "outside the joint limits: %d on the ground, %d lifted\n",
      samples, max_pos_err, max_rot_err / kDeg, out_of_limits_on_ground, out_of_limits_lifted);
}

TEST(LegKinematics, InverseRecoversTheJointAnglesOfAForwardPose) {
  // The closed form returns the knee-forward branch; angles drawn on that branch come back.
  std::mt19937_64 rng(99);
  double max_err = 0.0;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = leg_geometry_from_model(bunny(), side);
    for (int trial = 0; trial < 2000; ++trial) {
      LegAngles q;
      q[kHipYaw] = uniform(rng, -0.6, 0.6);
      q[kHipRoll] = uniform(rng, -0.3, 0.3);
      q[kHipPitch] = uniform(rng, -1.2, 0.4);
      q[kKnee] = uniform(rng, 0.05, 2.2);
      q[kAnklePitch] = uniform(rng, -1.0, 1.0);
      q[kAnkleRoll] = uniform(rng, -0.4, 0.4);
      const LegIkResult ik = leg_inverse_kinematics(leg, leg_forward_kinematics(leg, q));
      ASSERT_TRUE(ik.reachable);
      for (std::size_t j = 0; j < q.size(); ++j)
        max_err = std::max(max_err, std::abs(ik.q_rad[j] - q[j]));
    }
  }
  EXPECT_LT(max_err, 1e-9);
}

TEST(LegKinematics, SignConventionsFollowDocsModel) {
  // docs/model.md "positive rotation means": hip yaw + turns left; l_hip_roll + swings the left
  // leg out, r_hip_roll + swings the right leg in; hip pitch + swings the leg back; knee + bends;
  // ankle pitch + toes down; ankle roll + raises the foot's left edge.
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = leg_geometry_from_model(bunny(), side);
    const double s = side_sign(side);
    const Eigen::Vector3d home(leg.p_BY_m.x(), leg.p_BY_m.y(), -0.345);
    auto solve = [&](const Eigen::Vector3d& dp, double roll, double pitch, double yaw) {
      const LegIkResult ik = leg_inverse_kinematics(leg, sole_pose(home + dp, roll, pitch, yaw));
      EXPECT_TRUE(ik.reachable && ik.within_limits);
      return ik.q_rad;
    };
    const LegAngles stand = solve(Eigen::Vector3d::Zero(), 0, 0, 0);
    EXPECT_GT(stand[kKnee], 0.3);        // crouched: knee bent
    EXPECT_LT(stand[kHipPitch], 0.0);    // thigh forward
    EXPECT_LT(stand[kAnklePitch], 0.0);  // shank tilted forward over a flat foot
    EXPECT_NEAR(stand[kHipPitch] + stand[kKnee] + stand[kAnklePitch], 0.0, 1e-12);
    EXPECT_NEAR(stand[kHipYaw], 0.0, 1e-12);
    EXPECT_NEAR(stand[kHipRoll], 0.0, 1e-12);
    EXPECT_NEAR(stand[kAnkleRoll], 0.0, 1e-12);
    // Foot forward: the hip pitch goes more negative (leg swings forward).
    EXPECT_LT(solve({0.03, 0, 0}, 0, 0, 0)[kHipPitch], stand[kHipPitch] - 0.1);
    // Foot outward: hip roll has the side's sign; ankle roll compensates.
    const LegAngles out = solve({0, s * 0.03, 0}, 0, 0, 0);
    EXPECT_GT(s * out[kHipRoll], 0.1);
    EXPECT_NEAR(out[kAnkleRoll], -out[kHipRoll], 1e-12);
    // Foot turned left: hip yaw positive.
    EXPECT_NEAR(solve({0, 0, 0}, 0, 0, 0.3)[kHipYaw], 0.3, 1e-12);
    // Toes down (sole pitched +): ankle pitch increases (by more than 0.1: the ankle, 39 mm above
    // the sole point held fixed, moves back, and the shank tilts further).
    EXPECT_GT(solve({0, 0, 0}, 0, 0.1, 0)[kAnklePitch] - stand[kAnklePitch], 0.1);
    // Left edge up (sole rolled +): ankle roll positive.
    EXPECT_GT(solve({0, 0, 0}, 0.1, 0, 0)[kAnkleRoll], 0.05);
  }
}

TEST(LegKinematics, UnreachableTargetIsClampedAndFlaggedNeverNaN) {
  const LegGeometry leg = leg_geometry_from_model(bunny(), Side::kLeft);
  // 10 cm below the straight leg (sole at 0.3713 m below the torso at full extension).
  const Eigen::Isometry3d target = sole_pose(Eigen::Vector3d(0.03, 0.033, -0.4713), 0.0, 0.0, 0.0);
  const LegIkResult ik = leg_inverse_kinematics(leg, target);
  EXPECT_FALSE(ik.reachable);
  EXPECT_GT(ik.reach_excess_m, 0.09);
  for (double q : ik.q_rad)
    EXPECT_TRUE(std::isfinite(q));
  EXPECT_DOUBLE_EQ(ik.q_rad[kKnee], 0.0);
  // The stretched leg points at the target: the sole lands on the line towards it.
  const Eigen::Vector3d got = leg_forward_kinematics(leg, ik.q_rad).translation();
  EXPECT_LT((got - target.translation()).norm(), 0.11);
  EXPECT_GT(got.x(), 0.0);
  // A target at the hip itself (degenerate) gives finite angles too.
  const LegIkResult at_hip = leg_inverse_kinematics(
      leg, sole_pose(Eigen::Vector3d(-0.016, 0.033, -0.0655), 0.0, 0.0, 0.0));
  EXPECT_FALSE(at_hip.reachable);
  for (double q : at_hip.q_rad)
    EXPECT_TRUE(std::isfinite(q));
}

TEST(LegKinematics, JointLimitsAreReportedAndClamped) {
  const LegGeometry leg = leg_geometry_from_model(bunny(), Side::kLeft);
  // Hip yaw 1.0 rad: beyond the ±0.80 limit of docs/model.md.
  const Eigen::Isometry3d target = sole_pose(Eigen::Vector3d(-0.016, 0.033, -0.345), 0, 0, 1.0);
  const LegIkResult clamped = leg_inverse_kinematics(leg, target);
  EXPECT_TRUE(clamped.reachable);
  EXPECT_FALSE(clamped.within_limits);
  EXPECT_EQ(clamped.limited_mask, 1u << kHipYaw);
  EXPECT_DOUBLE_EQ(clamped.q_rad[kHipYaw], 0.80);
  const LegIkResult raw = leg_inverse_kinematics(leg, target, LegIkOptions{false});
  EXPECT_FALSE(raw.within_limits);
  EXPECT_NEAR(raw.q_rad[kHipYaw], 1.0, 1e-12);
  // The left sole 12 cm inward (under the other leg): past l_hip_roll's −0.35 rad inner limit.
  const LegIkResult inward = leg_inverse_kinematics(
      leg, sole_pose(Eigen::Vector3d(-0.016, 0.033 - 0.12, -0.30), 0, 0, 0), LegIkOptions{false});
  EXPECT_TRUE(inward.reachable);
  EXPECT_FALSE(inward.within_limits);
  EXPECT_TRUE(inward.limited_mask & (1u << kHipRoll));
  EXPECT_LT(inward.q_rad[kHipRoll], -0.35);
}

TEST(LegKinematics, NonFiniteTargetThrows) {
  const LegGeometry leg = leg_geometry_from_model(bunny(), Side::kRight);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(0.0, std::nan(""), -0.3);
  EXPECT_THROW((void)leg_inverse_kinematics(leg, target), SimError);
}

TEST(LegKinematics, RpyHelpersFollowUrdf) {
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d R = rotation_from_rpy(0.1, -0.2, 0.3);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                       .matrix();
  EXPECT_TRUE(R.isApprox(expected, 1e-15));
  const Eigen::Vector3d rpy = rpy_from_rotation(R);
  EXPECT_NEAR(rpy.x(), 0.1, 1e-15);
  EXPECT_NEAR(rpy.y(), -0.2, 1e-15);
  EXPECT_NEAR(rpy.z(), 0.3, 1e-15);
}

// A small two-legged URDF with the Bunny's leg shape; `defect` changes one thing.
std::string leg_urdf(const std::string& defect) {
  const char* mass = R"(<inertial><mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>)";
  std::string out = R"(<robot name="legs"><link name="torso">)" + std::string(mass) + "</link>\n";
  const char* sfx[] = {"hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"};
  const char* axes[] = {"0 0 1", "1 0 0", "0 1 0", "0 1 0", "0 1 0", "1 0 0"};
  const char* xyz[] = {"-0.016 Y -0.0655", "0 0 -0.05",   "0 0 -0.032",
                       "0 0 -0.0764",      "0 0 -0.0764", "0 0 -0.032"};
  for (const char* p : {"l_", "r_"}) {
    std::string parent = "torso";
    for (int j = 0; j < 6; ++j) {
      const std::string child = std::string(p) + "link" + std::to_string(j);
      std::string origin = xyz[j];
      if (j == 0) origin.replace(origin.find('Y'), 1, std::string(p) == "l_" ? "0.033" : "-0.033");
      std::string axis = axes[j];
      const std::string name = std::string(p) + sfx[j];
      if (defect == "lateral_knee" && name == "l_knee") origin = "0 0.01 -0.0764";
      if (defect == "tilted_axis" && name == "r_ankle_roll") axis = "1 1 0";
      if (defect == "flipped_knee" && name == "l_knee") axis = "0 -1 0";
      if (defect == "missing" && name == "r_ankle_pitch") continue;
      out += "<joint name=\"" + name + "\" type=\"revolute\"><origin xyz=\"" + origin +
             "\"/><parent link=\"" + parent + "\"/><child link=\"" + child + "\"/><axis xyz=\"" +
             axis +
             "\"/><limit lower=\"-2.4\" upper=\"2.4\" effort=\"1.5\" velocity=\"6\"/></joint>\n";
      out += "<link name=\"" + child + "\">" + mass;
      if (j == 5 && defect != "no_sole") {
        out +=
            R"(<collision><origin xyz="0.005 0 -0.035"/><geometry><box size="0.1 0.06 0.008"/></geometry></collision>)";
      }
      out += "</link>\n";
      parent = child;
    }
  }
  return out + "</robot>\n";
}

TEST(LegGeometry, ForeignLegsLoadAndBadShapesAreRejectedWithTheJointNamed) {
  const RobotModel good = RobotModel::parse(leg_urdf(""), "legs.urdf", "/tmp");
  const LegGeometry leg = leg_geometry_from_model(good, Side::kRight);
  EXPECT_NEAR(leg.ankle_roll_to_sole_m, 0.039, 1e-12);
  EXPECT_NEAR(leg.foot_centre_S_m.x(), 0.005, 1e-12);
  // A flipped axis is accepted, with its sign: the IK still round-trips.
  const RobotModel flipped = RobotModel::parse(leg_urdf("flipped_knee"), "legs.urdf", "/tmp");
  const LegGeometry fl = leg_geometry_from_model(flipped, Side::kLeft);
  EXPECT_EQ(fl.axis_sign[kKnee], -1);
  const Eigen::Isometry3d target = sole_pose(Eigen::Vector3d(0.02, 0.04, -0.33), 0.05, 0.0, 0.2);
  const LegIkResult ik = leg_inverse_kinematics(fl, target, LegIkOptions{false});
  EXPECT_LT(ik.q_rad[kKnee], 0.0);
  EXPECT_LT((leg_forward_kinematics(fl, ik.q_rad).translation() - target.translation()).norm(),
            1e-12);

  auto expect_error = [](const std::string& defect, Side side, const std::string& needle) {
    const RobotModel m = RobotModel::parse(leg_urdf(defect), "legs.urdf", "/tmp");
    try {
      (void)leg_geometry_from_model(m, side);
      ADD_FAILURE() << defect << ": no error";
    } catch (const SimError& e) {
      EXPECT_NE(e.message().find(needle), std::string::npos) << e.message();
      EXPECT_EQ(e.context().file, "legs.urdf");
      EXPECT_EQ(e.context().component, "gait");
    }
  };
  expect_error("lateral_knee", Side::kLeft, "'l_knee' origin");
  expect_error("tilted_axis", Side::kRight, "'r_ankle_roll' axis");
  expect_error("missing", Side::kRight, "'r_ankle_pitch' not found");
  expect_error("no_sole", Side::kLeft, "no collision geometry");
}

TEST(BodyMass, CentreOfMassAgreesWithTheModelAtAnyLegPose) {
  // docs/model.md "figures": 2.250 kg, centre of mass at (−10.9, 0.0, −68.8) mm at the zero pose.
  const LegGeometry left = leg_geometry_from_model(bunny(), Side::kLeft);
  const LegGeometry right = leg_geometry_from_model(bunny(), Side::kRight);
  const BodyMassModel body = body_mass_from_model(bunny(), left, right);
  EXPECT_NEAR(body.total_mass_kg, 2.25, 1e-6);
  const Eigen::Vector3d zero = centre_of_mass_B(body, left, LegAngles{}, right, LegAngles{});
  EXPECT_NEAR(zero.x(), -0.0109, 0.00005);
  EXPECT_NEAR(zero.y(), 0.0, 0.00005);
  EXPECT_NEAR(zero.z(), -0.0688, 0.00005);
  // Random leg angles: the same sum over RobotModel::link_poses.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    LegAngles ql;
    LegAngles qr;
    for (std::size_t j = 0; j < ql.size(); ++j) {
      ql[j] = uniform(rng, left.lower_rad[j], left.upper_rad[j]);
      qr[j] = uniform(rng, right.lower_rad[j], right.upper_rad[j]);
    }
    std::vector<double> positions = model_positions(bunny(), left, ql);
    const std::vector<double> pr = model_positions(bunny(), right, qr);
    for (std::size_t i = 0; i < positions.size(); ++i)
      positions[i] += pr[i];
    const auto X = bunny().link_poses(positions);
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < X.size(); ++i) {
      const Inertial& in = bunny().links()[i].inertial;
      moment += in.mass_kg * (X[i] * in.p_LCm);
    }
    const Eigen::Vector3d expected = moment / bunny().total_mass_kg();
    EXPECT_LT((centre_of_mass_B(body, left, ql, right, qr) - expected).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace bunnysim
