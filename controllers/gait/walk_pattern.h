// Omnidirectional walking pattern generator of the Bunny: a velocity command in, the twelve leg
// joint angles and the two shoulder pitch angles out, once per control period (100 Hz).
//
// Inputs:  set_command(vx, vy, wz, walk) at any time (rate limited inside);
//          set_body_rates(roll rate, pitch rate) from the body IMU (balance feedback, default off).
// Outputs: step() → WalkOutput for the next control cycle: joint angles in URDF conventions and
//          the plan behind them (CoM, ZMP and its reference, feet, torso, support phase) for
//          logging and tests; plan() → the current and the planned footsteps.
//
// Scheme (docs/gait.md): footsteps are placed from the filtered command, the ZMP reference
// follows them (a linear transfer in each double support, the stance foot's centre in single
// support), ZMP preview control of the linear inverted pendulum (zmp_preview.h) turns it into a
// centre-of-mass trajectory, the torso is placed so that the whole-body centre of mass
// (body_mass.h) sits on it, the swing foot follows a quintic/polynomial lift, and the analytic leg
// inverse kinematics (leg_kinematics.h) gives the joint angles.
//
// Why preview control rather than an analytic LIPM solution per step: the reference it tracks is
// any ZMP path, so the double support (a ZMP ramp between the feet), the start and stop weight
// shifts and commands that change in the middle of a walk all come out of one linear controller
// with continuous CoM position, velocity and acceleration (the input is the jerk); the analytic
// per-step solution needs a ZMP that jumps between feet, or per-case boundary conditions, to do
// the same. It costs N = 160 multiply-adds per axis per cycle, with gains computed once.
//
// Frames: W is the odometry frame of the walk (x, y on the ground, z up; the robot starts at the
// pose given to the constructor), T the torso (base link) frame, S a sole frame (leg_kinematics.h).
// Deterministic (integer cycle counts, no random numbers, no history outside the state) and
// allocation-free in step().
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "controllers/gait/body_mass.h"
#include "controllers/gait/leg_kinematics.h"
#include "controllers/gait/zmp_preview.h"
#include "sim/model/robot_model.h"

namespace bunnysim {

/// A pose on the ground: position (m) and heading (rad) in W. Headings are not wrapped.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// a ⊕ b: the pose b, given in the frame of a, expressed in a's parent frame.
[[nodiscard]] Pose2 compose(const Pose2& a, const Pose2& b);
/// A point given in the frame of `pose`, in the pose's parent frame.
[[nodiscard]] Eigen::Vector2d transform_point(const Pose2& pose, const Eigen::Vector2d& p);

/// The walking command: velocities of the body in its own (torso heading) frame.
struct WalkCommand {
  double vx_mps = 0.0;    ///< forward
  double vy_mps = 0.0;    ///< to the left
  double wz_radps = 0.0;  ///< turning to the left (counter-clockwise seen from above)
  /// true: walk (stepping in place when the velocities are zero); false: slow down, bring the
  /// feet together and stand.
  bool walk = false;
};

/// Balance feedback from the body's angular rates (gyro, torso frame): joint offsets
/// gain × rate, the same on both legs (the URDF axes are not mirrored, docs/model.md), clamped
/// to ±max_offset_rad. Units: rad of joint angle per rad/s of body rate. All zero by default.
struct BalanceGains {
  double hip_pitch_per_pitch_rate_s = 0.0;
  double ankle_pitch_per_pitch_rate_s = 0.0;
  double hip_roll_per_roll_rate_s = 0.0;
  double ankle_roll_per_roll_rate_s = 0.0;
  double max_offset_rad = 0.1;
};

/// Parameters of the walk; the defaults suit the Bunny (0.60 m, 2.25 kg; docs/gait.md).
struct WalkParams {
  double control_period_s = 0.01;  ///< 100 Hz
  double step_period_s = 0.5;      ///< one footstep (double + single support)
  double double_support_ratio = 0.2;
  /// From a walk request while standing to the start of the first weight shift: the preview
  /// controller needs to see the shift coming (without it the ZMP first swings out past the
  /// other foot's edge).
  double start_delay_s = 0.4;
  double start_shift_s = 0.6;  ///< weight shift from both feet onto the first stance foot
  double stop_shift_s = 0.4;   ///< weight shift back to the middle after the last step
  /// Lateral distance between the two sole frames (ankle points) in W when standing and walking
  /// straight; 0.066 m is the hip yaw axes' spacing in models/bunny.urdf.
  double foot_separation_m = 0.066;
  double torso_height_m = 0.345;  ///< torso origin above the ground (0.3713 m with straight legs)
  double torso_pitch_rad = 0.0;   ///< forward lean of the torso (positive: nose down)
  /// Whole-body centre of mass in T at the walking stance, from models/bunny.urdf
  /// (walk_params_from_model); with com_iterations > 0 only the first guess of each cycle.
  Eigen::Vector3d p_TCom_m = Eigen::Vector3d(-0.0076, 0.0, -0.0636);
  /// Fixed-point iterations that move the torso so that the whole-body centre of mass (legs
  /// included) sits on the planned one; 0 keeps p_TCom_m fixed.
  int com_iterations = 3;
  double foot_lift_m = 0.025;  ///< swing foot apex height
  /// Turning, the leading foot lands this much further out per rad of its turn, so that its
  /// heel, swinging inward as it turns, stays clear of the other foot.
  double turn_spread_m_per_rad = 0.05;
  /// ZMP reference in single support: the foot centre, moved inward / forward by these.
  double zmp_inward_m = 0.005;
  double zmp_forward_m = 0.0;
  double preview_s = 1.6;         ///< preview horizon (Kajita 2003)
  double preview_q_error = 1.0;   ///< Q_e
  double preview_r_input = 1e-6;  ///< R
  double gravity_mps2 = 9.81;
  // Command limits (the target is clamped to them) and rate limits of the filter.
  /// Forward speed limit: at 0.1 m/s the swing knee already peaks near 5.7 rad/s, close to the
  /// AX-12+'s 6.18 rad/s no-load speed (docs/gait.md).
  double vx_max_mps = 0.10;
  double vx_min_mps = -0.10;
  double vy_max_mps = 0.05;   ///< |vy|
  double wz_max_radps = 0.4;  ///< |wz|
  double ax_max_mps2 = 0.3;
  double ay_max_mps2 = 0.3;
  double aw_max_radps2 = 1.5;
  /// Arm swing: shoulder pitch = ± gain × (x of left sole − x of right sole in T), opposite to
  /// the legs (the left arm swings back when the left foot is ahead); clamped to ±max.
  double arm_swing_rad_per_m = 1.5;
  double arm_swing_max_rad = 0.4;
  BalanceGains balance;

  /// Throws SimError (component "gait") naming the first bad value.
  void validate() const;
};

/// The robot as the gait needs it.
struct WalkModel {
  LegGeometry left;
  LegGeometry right;
  BodyMassModel body;
};

/// Legs and masses from a loaded model (leg_geometry_from_model, body_mass_from_model).
[[nodiscard]] WalkModel walk_model_from_model(const RobotModel& model);

/// The default parameters with p_TCom_m computed from the model: the whole-body centre of mass in
/// T with both soles flat at ±foot_separation/2 under the torso at torso_height_m, placed so that
/// the centre of mass is above the middle of the two foot centres.
[[nodiscard]] WalkParams walk_params_from_model(const WalkModel& model, WalkParams params = {});

/// Single support on one foot, or both feet on the ground.
enum class SupportPhase { kDouble, kLeft, kRight };

/// One step of the plan: a double support (ZMP from zmp_start to zmp_end), then, for a walking
/// step, a single support on `stance` while the other foot swings to `swing_target`. A standing
/// step has no single support and lasts until end_cycle (kNever while no walk is asked for).
struct PlannedStep {
  enum class Kind { kWalk, kStand };
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  Kind kind = Kind::kStand;
  std::int64_t start_cycle = 0;
  std::int64_t end_cycle = kNever;  ///< first cycle of the next step
  int ds_cycles = 1;
  Side stance = Side::kLeft;  ///< kWalk: the foot that carries the robot in single support
  bool closing = false;       ///< kWalk: the last step, bringing the feet side by side
  Pose2 left_start;           ///< feet at the start of the step
  Pose2 right_start;
  Pose2 swing_target;  ///< kWalk: where the swing foot lands
  /// The body centre frame on the ground the footholds are placed from, once the swing foot has
  /// landed; it moves by the command each step (the feet sit beside it).
  Pose2 centre;
  Eigen::Vector2d zmp_start_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_end_W = Eigen::Vector2d::Zero();
};

/// Joint names of WalkOutput::joint_angles(), in its order.
inline constexpr std::array<const char*, 14> kWalkJointNames = {
    "l_hip_yaw",     "l_hip_roll",   "l_hip_pitch",      "l_knee",          "l_ankle_pitch",
    "l_ankle_roll",  "r_hip_yaw",    "r_hip_roll",       "r_hip_pitch",     "r_knee",
    "r_ankle_pitch", "r_ankle_roll", "l_shoulder_pitch", "r_shoulder_pitch"};

/// What the generator produces for one control cycle.
struct WalkOutput {
  std::int64_t cycle = 0;       ///< control cycles since construction
  std::int64_t step_index = 0;  ///< steps started since construction (standing ones included)
  LegAngles left_q_rad = {};    ///< URDF angles, balance offsets added, within the limits
  LegAngles right_q_rad = {};
  double l_shoulder_pitch_rad = 0.0;
  double r_shoulder_pitch_rad = 0.0;
  bool reachable = true;      ///< both soles reached by the inverse kinematics
  bool within_limits = true;  ///< no joint had to be clamped to its limit (before balance offsets)
  // The plan behind the angles, in W.
  Eigen::Vector3d p_WCom_m = Eigen::Vector3d::Zero();  ///< planned centre of mass (LIPM)
  Eigen::Vector2d v_WCom_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_WZmp_m = Eigen::Vector2d::Zero();     ///< ZMP of the LIPM state
  Eigen::Vector2d p_WZmpRef_m = Eigen::Vector2d::Zero();  ///< ZMP reference
  /// Whole-body centre of mass of the commanded pose (body_mass.h), for checking the placement.
  Eigen::Vector3d p_WComBody_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();   ///< torso
  Eigen::Isometry3d X_WSl = Eigen::Isometry3d::Identity();  ///< left sole
  Eigen::Isometry3d X_WSr = Eigen::Isometry3d::Identity();  ///< right sole
  Pose2 left_foot;  ///< soles on the ground (the swing foot's projection)
  Pose2 right_foot;
  SupportPhase phase = SupportPhase::kDouble;
  bool walking = false;  ///< false while standing still
  WalkCommand command;   ///< the filtered command in use
  /// The 14 angles in kWalkJointNames order.
  [[nodiscard]] std::array<double, 14> joint_angles() const;
};

/// The pattern generator. Read-only model and parameters; all mutable state is in the object.
class WalkPatternGenerator {
 public:
  static constexpr int kMaxPlan = 12;  ///< steps held in the plan (current + future)

  /// Standing at `start_W` (the point between the feet, heading) with the weight in the middle.
  /// Validates the parameters (SimError) and computes the preview gains.
  WalkPatternGenerator(WalkModel model, WalkParams params, Pose2 start_W = {});

  /// The command to follow from the next step() on: each velocity clamped to its limit, then the
  /// three scaled together into the ellipsoid (vx/vx_lim)² + (vy/vy_max)² + (wz/wz_max)² ≤ 1.
  /// Non-finite velocities count as zero.
  void set_command(const WalkCommand& command);
  /// Body angular rates about the torso's x (roll) and y (pitch) axes, rad/s, for the balance
  /// feedback; held until the next call.
  void set_body_rates(double roll_rate_radps, double pitch_rate_radps);

  /// Advances one control period and returns the pose for the new cycle. Allocation-free.
  const WalkOutput& step();
  /// The output of the last step() (the standing pose before the first).
  [[nodiscard]] const WalkOutput& output() const { return output_; }
  /// The current step followed by the planned ones (the future ones follow the current command).
  [[nodiscard]] std::span<const PlannedStep> plan() const { return {plan_.data(), plan_size_}; }
  /// ZMP reference at a cycle from now on, as planned now (the last planned ZMP beyond the plan).
  [[nodiscard]] Eigen::Vector2d zmp_reference(std::int64_t cycle) const;

  [[nodiscard]] const WalkParams& params() const { return params_; }
  [[nodiscard]] const WalkModel& model() const { return model_; }
  [[nodiscard]] const ZmpPreviewController& preview() const { return preview_; }
  [[nodiscard]] int step_cycles() const { return step_cycles_; }
  [[nodiscard]] int double_support_cycles() const { return ds_cycles_; }
  /// Height of the linear inverted pendulum: torso_height + p_TCom.z.
  [[nodiscard]] double com_height_m() const { return com_height_m_; }
  /// The sole rectangle's centre and its ZMP reference point for a sole on the ground at `foot`.
  [[nodiscard]] Eigen::Vector2d foot_centre_W(const Pose2& foot, Side side) const;
  [[nodiscard]] Eigen::Vector2d foot_zmp_point_W(const Pose2& foot, Side side) const;

 private:
  void update_command();
  void regenerate_plan();
  bool make_next(const PlannedStep& prev, PlannedStep* next) const;
  void place_footstep(const Pose2& centre, Side swing, PlannedStep* step) const;
  static Eigen::Vector2d step_zmp(const PlannedStep& s, std::int64_t cycle);
  void compute_output();

  WalkModel model_;
  WalkParams params_;
  double com_height_m_;
  ZmpPreviewController preview_;
  int step_cycles_;
  int ds_cycles_;
  int start_delay_cycles_;
  int start_cycles_;
  int stop_cycles_;

  std::int64_t cycle_ = 0;
  std::int64_t step_index_ = 0;
  WalkCommand target_;
  WalkCommand filtered_;
  double roll_rate_radps_ = 0.0;
  double pitch_rate_radps_ = 0.0;
  std::array<PlannedStep, kMaxPlan> plan_;
  std::size_t plan_size_ = 0;
  ZmpPreviewController::AxisState com_x_;
  ZmpPreviewController::AxisState com_y_;
  std::vector<double> ref_x_;  // N + 1 ZMP reference samples, sized once
  std::vector<double> ref_y_;
  WalkOutput output_;
};

}  // namespace bunnysim
