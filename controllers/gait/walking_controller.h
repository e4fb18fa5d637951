// The walking controller: the robot's software that walks the Bunny on its AX-12+ servos with the
// kinematic gait core (walk_pattern.h). Like the standing controller it talks only to the
// Dynamixel bus master and reads the robot description (sim/model, read-only); it never reads the
// physics.
//
// Inputs:  the robot model (legs, masses, each joint's <bunny:actuator>: bus ID, direction, zero
//          offset), a command schedule, the gait parameters; over the bus, every servo's Present
//          Position and Present Voltage once at start-up, and while walking the 12 leg servos'
//          Present Position and Present Speed once per cycle.
// Outputs: Dynamixel packets: start-up settings and torque enable (SYNC_WRITE, once), READs, and
//          the goal positions of every AX-12+ (one SYNC_WRITE per cycle, 100 Hz).
//
// Sequence (docs/gait.md, "Walking on the servos"):
//  1. edge 0: SYNC_WRITEs of Return Delay Time 0 (with sense_legs), the compliance margins,
//     slopes and punch, then Torque Enable = 1. No goal is written, so each servo holds the
//     position it first reported (the firmware's power-on goal): the robot stays as placed.
//  2. edge 1 (every servo has reported by then): one READ of Present Position … Present Voltage
//     per servo; a failed READ is retried twice, then that servo starts from the stance.
//  3. from the first edge after the last reply: the crouch, a quintic blend in joint space from
//     the read pose to the gait's standing (crouched) pose over crouch_s.
//  4. then, every edge: the command of the schedule in force, one generator step, the compliance
//     compensation (compliance_compensation.h) and the ankle stabilizer on the sensed torso
//     pitch rate (proprioception.h; with config imu.enabled and an IMU source, also on the body
//     IMU's roll and pitch rates), one SYNC_WRITE of the 12 leg and 2 shoulder pitch goals
//     (every other AX-12+, shoulder roll, elbows, neck, holds the angle it was read at), then the
//     12 leg READs for the next cycle's feedback. A kick asked for (request_kick, a schedule
//     entry with a kick) replaces the generator step with the kick motion's (kick_motion.h)
//     once the gait stands still, and the command in force is followed again after it.
//  5. fall detection (fall_detector.h), from the crouch on: every edge, a new pair of the skull
//     accelerometer's duty-cycle periods (from the source the builder sets) is fed to the
//     detector with the neck's commanded angles; once the torso's tilt has stayed beyond the
//     threshold for the hold, the controller stops the gait (stage kFallen: no more goals or
//     READs) and turns every servo's torque off with one SYNC_WRITE, so that no servo strains
//     against the floor (config stop_on_fall; false: it only records the fall).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "controllers/common/servo_goal_owner.h"
#include "controllers/gait/compliance_compensation.h"
#include "controllers/gait/fall_detector.h"
#include "controllers/gait/kick_motion.h"
#include "controllers/gait/walk_calibration.h"
#include "controllers/gait/walk_pattern.h"
#include "sim/bus/bus_master.h"
#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/model/robot_model.h"
#include "sim/sensors/body_imu.h"

namespace bunnysim {

/// One entry of the command schedule: from `start` (simulated time since the start of the run)
/// until the next entry, the generator is given `command`. Before the first entry, and until the
/// crouch has ended, the robot stands.
struct WalkScheduleEntry {
  Tick start = 0;
  WalkCommand command;
  /// Set: the entry asks for a kick with this foot (request_kick) and leaves the command in
  /// force as it is (`command` is unused).
  std::optional<KickSide> kick;
};

/// Ankle strategy on the sensed torso tilt: each supporting ankle's pitch and roll goals move by
/// gain × (sensed − planned torso tilt) + rate gain × sensed torso rate, weighted by the leg's
/// share of the support and clamped to ±max_offset_rad. Tilt and rates are what the supporting
/// leg's servos give with its sole flat (proprioception.h). Positive gains press the sole's
/// lower edge down: a torso falling forward gets its toes pressed down.
struct AnkleStabilizer {
  double pitch_gain = 0.0;          ///< rad of ankle pitch per rad of torso pitch error
  double pitch_rate_gain_s = 0.03;  ///< rad of ankle pitch per rad/s of torso pitch rate
  double roll_gain = 0.0;           ///< rad of ankle roll per rad of torso roll error
  double roll_rate_gain_s = 0.0;    ///< rad of ankle roll per rad/s of torso roll rate
  double max_offset_rad = 0.1;
  /// Time constant of the first-order low pass on the sensed rates (Present Speed is the
  /// potentiometer's change over 1 ms, so it carries the joints' jitter); 0: none.
  double rate_filter_s = 0.03;
};

/// Balance feedback from the body IMU's gyro (docs/sensors.md, "Body IMU"): the torso's roll and
/// pitch rates from the IDG-500's ADC counts, by the datasheet's sensitivity, less a zero-rate
/// offset the controller estimates itself (the mean over the crouch, then tracked slowly while
/// walking, since over seconds the torso's roll and pitch rates average zero). Supporting ankle
/// pitch and roll (and hip roll) move by gain × rate, weighted by the leg's support share, within
/// the AnkleStabilizer's max_offset_rad. On by default (used once set_imu_source() is called):
/// without it 2 of 6 seeds fell within 5 minutes at 0.1 m/s (docs/gait.md).
struct ImuBalance {
  bool enabled = true;
  double pitch_rate_gain_s = 0.03;    ///< rad of ankle pitch per rad/s of IMU pitch rate
  double roll_rate_gain_s = 0.03;     ///< rad of ankle roll per rad/s of IMU roll rate
  double hip_roll_rate_gain_s = 0.0;  ///< rad of hip roll per rad/s of IMU roll rate
  /// true: the AnkleStabilizer's rate terms (the legs' estimate) are dropped while the IMU's
  /// estimate is valid; false: both are applied.
  bool replace_leg_rates = true;
  /// First-order low pass on the IMU rates (per ADC sample); 0: none.
  double rate_filter_s = 0.01;
  /// Time constant of the zero-rate offset's tracking while walking; 0: the crouch's mean only.
  double offset_tracking_s = 30.0;
  // The software's view of the sensor (IDG-500 X-/Y-OUT datasheet, the motion card's ADC).
  double gyro_sensitivity_V_per_deg_s = 2.0e-3;
  double gyro_zero_rate_V = 1.35;  ///< nominal; only used until the crouch's estimate exists
  double adc_reference_V = 3.3;
  int adc_bits = 10;
};

/// The gait parameters tuned for the AX-12+ models (docs/gait.md, "Walking on the servos"): the
/// generator's defaults with short, low, quick steps, a small sway and a slight forward lean.
[[nodiscard]] WalkParams servo_walk_params();

struct WalkingControllerConfig {
  /// Gait parameters. control_period_s sets the controller's rate; p_TCom_m is recomputed from
  /// the model for torso_height_m (walk_params_from_model).
  WalkParams params = servo_walk_params();
  /// Duration of the move from the starting pose into the gait's standing pose.
  double crouch_s = 1.0;
  /// The command schedule, in increasing `start` order (equal starts: the later entry wins).
  std::vector<WalkScheduleEntry> schedule;
  /// Stride calibration: the factors (vx, vy, wz) the command in force is multiplied by before
  /// it is handed to the generator, so that the walk's achieved speed matches the command (on
  /// the servos the robot walks faster than the generator plans, docs/gait.md). Each must be
  /// finite and > 0; 1, 1, 1: the command as it is. The default is kImuWalkCommandScale.
  Eigen::Vector3d command_scale = kImuWalkCommandScale;
  /// Written to every servo at start-up. Slope 8 (2.3° from no torque to full torque): the
  /// stiffest that stands still; at 4 and 2 the joints buzz in limit cycles.
  Ax12GaitSettings servo = {1, 8, 32};
  /// Add to each goal the error its servo needs for the planned static load and the back-EMF of
  /// the planned speed (compliance_compensation.h), so that the joints hold the planned angles.
  bool compensate_compliance = true;
  /// Back-EMF damping of an AX-12+ at its output for that compensation: K·k_e/R from the
  /// e-manual's figures (K = 1.5 N·m / 1.5 A, k_e = 12 V / 59 rpm, R = 12 V / 1.5 A)
  /// = 0.243 N·m·s/rad; 0 leaves motion uncompensated.
  double back_emf_damping_Nm_s_per_rad = 0.243;
  /// Read the 12 leg servos' Present Position and Present Speed every cycle (12 READs, about
  /// 2.2 ms on the bus at return delay 0) for the stabilizer. false: open loop, no READs while
  /// walking, and the default Return Delay Time (500 µs) is left alone.
  bool sense_legs = true;
  AnkleStabilizer stabilizer;
  /// Balance feedback from the body IMU (used once set_imu_source() is called and enabled).
  ImuBalance imu;
  /// The fall detector on the skull accelerometer (used once set_accelerometer_source() is
  /// called).
  FallDetectorConfig fall;
  /// On a detected fall, stop the gait and turn the torque off; false: only record the fall.
  bool stop_on_fall = true;
  /// The kick motion's timing and geometry (kick_motion.h, docs/gait.md "Kicks").
  KickParams kick;
};

/// The controller's stage (see the header comment).
enum class WalkStage { kStartUp, kReading, kCrouch, kWalking, kFallen };

class WalkingController : public Component, public ServoGoalOwner {
 public:
  /// Builds the gait from `model` (WalkModel, walk_params_from_model) and lists every AX-12+ of
  /// the model on the bus. Throws SimError (component `name`) when the model's legs do not suit
  /// the gait, the parameters are invalid, the schedule is not in time order, or the crouch is
  /// not positive. `model` must outlive the controller.
  WalkingController(Simulator& sim, std::string name, BusMaster& master, const RobotModel& model,
                    WalkingControllerConfig config);

  [[nodiscard]] WalkStage stage() const { return stage_; }
  /// Replaces the command of the schedule from the next cycle on (until the schedule's next
  /// entry, if any): how the robot's own software (the football behaviour) steers the walk.
  void set_command(const WalkCommand& command) { command_ = command; }
  /// Asks for a kick with foot `side` (docs/gait.md, "Kicks"). It starts at the first control
  /// cycle at which the gait stands still on both feet with nothing planned; until then the
  /// gait is told to stop (walk = false), so a walking robot first closes its feet and stands.
  /// While the kick plays the pattern generator is not stepped; afterwards the command in force
  /// (set_command, the schedule) is followed again. A request made during a kick, or before the
  /// last one started, replaces the pending one.
  void request_kick(KickSide side) { kick_request_ = side; }
  /// The kick asked for and not started yet.
  [[nodiscard]] const std::optional<KickSide>& pending_kick() const { return kick_request_; }
  /// True while a kick plays (stage() stays kWalking).
  [[nodiscard]] bool kicking() const { return kicking_; }
  /// True while walking (not kicking) with the generator standing on both feet, nothing
  /// planned and its centre of mass at rest (under 2 mm/s): where a kick asked for starts.
  [[nodiscard]] bool standing_still() const;
  /// Kicks played to their end so far.
  [[nodiscard]] int kicks_done() const { return kicks_done_; }
  /// Control edge (its time) of the first cycle of the last kick started; nullopt before.
  [[nodiscard]] const std::optional<Tick>& kick_started_at() const { return kick_started_at_; }
  /// The kick motion (its parameters, phase and last output).
  [[nodiscard]] const KickMotion& kick_motion() const { return kick_; }
  /// The command in force.
  [[nodiscard]] const WalkCommand& command() const { return command_; }
  /// A joint the gait does not move (the neck, the shoulder rolls, the elbows) is held at its
  /// start angle until this replaces its goal (from the crouch on: the start angles must have
  /// been read). Throws SimError for a leg or shoulder-pitch servo, an unknown ID, or too early.
  /// Ignored after a fall (stage kFallen: every torque is off).
  void set_goal(std::uint8_t id, std::uint16_t position) override;
  /// The goal of servo `id` (AX-12 units); nullopt before the start-up READs have returned and
  /// after a fall.
  [[nodiscard]] std::optional<std::uint16_t> goal(std::uint8_t id) const override;
  /// The pattern generator (its plan and output, in the walk's odometry frame W: where the robot
  /// stood when it started walking).
  [[nodiscard]] const WalkPatternGenerator& generator() const { return generator_; }
  [[nodiscard]] const WalkingControllerConfig& config() const { return config_; }
  /// Tick of the first generator step (valid once stage() is kWalking).
  [[nodiscard]] Tick walk_start() const { return walk_start_; }
  /// The joint angle read from the servo of `joint` at start-up (URDF radians). Throws SimError
  /// when no AX-12+ drives `joint`.
  [[nodiscard]] double start_angle_rad(const std::string& joint) const;
  /// The joint angle last sent as a goal to the servo of `joint` (URDF radians, compensation and
  /// stabilizer included, before rounding to the servo's 0.29° steps). Throws as above.
  [[nodiscard]] double goal_angle_rad(const std::string& joint) const;
  /// Packets sent so far (SYNC_WRITEs and READs).
  [[nodiscard]] std::int64_t packets_sent() const { return packets_sent_; }
  /// Start-up READs that got no valid reply (retries included).
  [[nodiscard]] int read_failures() const { return read_failures_; }
  /// Servos that started from the stance because no start-up READ succeeded.
  [[nodiscard]] int unread_servos() const { return unread_servos_; }
  /// Leg READs while walking that got no valid reply (that servo's last reading is used).
  [[nodiscard]] int sense_failures() const { return sense_failures_; }
  /// The torso's roll and pitch rates (rad/s, about T's x and y, low-passed) last sensed.
  [[nodiscard]] const Eigen::Vector2d& sensed_body_rates() const { return body_rates_; }
  /// The torso's roll and pitch (rad) less the planned ones, last sensed.
  [[nodiscard]] const Eigen::Vector2d& sensed_tilt_error() const { return tilt_error_; }
  /// The AX-12+ full torque the compensation assumes: the e-manual's 1.5 N·m at 12 V, scaled to
  /// the mean Present Voltage read at start-up (valid from the crouch on).
  [[nodiscard]] double stall_torque_Nm() const { return stall_torque_Nm_; }

  /// The skull accelerometer's latest complete DOUTX and DOUTY periods (in that order), or
  /// nullopt while there are none: what the FPGA's duty counters hold.
  using AccelerometerSource = std::function<std::optional<std::array<DutyCyclePeriod, 2>>()>;
  /// Sets where the fall detector's measurements come from (polled every control cycle from the
  /// crouch on, after a fall too; each new pair is fed once). Without a source no fall is ever
  /// detected.
  void set_accelerometer_source(AccelerometerSource source) { accelerometer_ = std::move(source); }
  /// The body IMU's latest ADC conversion, or nullopt while there is none: what the motion
  /// card's software reads.
  using ImuSource = std::function<std::optional<BodyImuSample>()>;
  /// Sets where the IMU balance feedback's samples come from (polled every control cycle from
  /// the crouch on; each new sample is used once).
  void set_imu_source(ImuSource source) { imu_source_ = std::move(source); }
  /// Replaces config().imu (e.g. to turn the feedback on); before the walk starts, or its
  /// zero-rate offset is only tracked, not measured over the crouch.
  void set_imu_balance(const ImuBalance& imu) { config_.imu = imu; }
  /// The torso's roll and pitch rates from the IMU (rad/s, low-passed, offset removed).
  [[nodiscard]] const Eigen::Vector2d& imu_body_rates() const { return imu_rates_; }
  /// The estimated zero-rate offsets of gyro X and Y (rad/s).
  [[nodiscard]] const Eigen::Vector2d& imu_rate_offset() const { return imu_offset_; }
  /// True once the offset has been measured over the crouch (the IMU feedback is applied then).
  [[nodiscard]] bool imu_ready() const { return imu_ready_; }
  /// True once a fall has been detected.
  [[nodiscard]] bool fell() const { return fall_detected_at_.has_value(); }
  /// The control edge at which the fall was detected (the detector's own fall_tick() is the end
  /// of the accelerometer period that completed the hold, at or before it); nullopt before.
  [[nodiscard]] const std::optional<Tick>& fall_detected_at() const { return fall_detected_at_; }
  /// The fall detector (its last tilt estimate, largest tilt, and so on).
  [[nodiscard]] const FallDetector& fall_detector() const { return fall_detector_; }

 private:
  /// One AX-12+ the controller drives.
  struct Servo {
    std::string joint;
    std::uint8_t id = 0;
    int direction = 1;
    double zero_offset_rad = 0.0;
    int walk_index = -1;  ///< index in kWalkJointNames, or -1: held at its start angle
    double start_rad = 0.0;
    double stance_rad = 0.0;
    double goal_rad = 0.0;
    double voltage_V = 0.0;     ///< Present Voltage at start-up (0 when not read)
    double sensed_rad = 0.0;    ///< Present Position of the last cycle (joint radians)
    double sensed_rad_s = 0.0;  ///< Present Speed of the last cycle (joint rad/s)
    int attempts = 0;
  };

  void tick(std::int64_t edge);
  void start_up();
  void read_start(std::size_t index);
  void on_start(std::size_t index, const DxlResult& result);
  void begin_crouch(std::int64_t edge);
  void walk_cycle();
  void send_goals();
  void read_legs();
  void on_leg_state(std::size_t index, const DxlResult& result);
  void estimate_torso();
  /// Takes a new IMU sample, if any: the offset's estimate and the filtered rates.
  void poll_imu();
  /// Feeds a new accelerometer period pair to the fall detector; true when the gait stopped.
  bool poll_accelerometer();
  /// The left leg's share of the support in `o` (1 in left single support, 0 in right, the
  /// LIPM's ZMP between the feet in double support).
  [[nodiscard]] double support_share_left(const WalkOutput& o) const;
  /// Adds the compliance compensation of the generator's output `o` to the 14 angles of `q`: the
  /// static load of the 12 leg joints and the back-EMF of all 14 moving at `q_rate`.
  void compensate(const WalkOutput& o, const std::array<double, 14>& q_rate,
                  std::array<double, 14>& q) const;
  /// Adds the ankle stabilizer's offsets to the supporting ankles of `q`.
  void stabilize(const WalkOutput& o, std::array<double, 14>& q) const;
  [[nodiscard]] const Servo& servo_of(const std::string& joint) const;

  BusMaster& master_;
  WalkingControllerConfig config_;
  WalkPatternGenerator generator_;
  std::vector<Servo> servos_;
  std::vector<DxlIdValue> goals_;             // sized once, one per servo
  std::vector<std::uint8_t> settings_bytes_;  // margin, margin, slope, slope per servo
  std::vector<std::uint8_t> punch_bytes_;     // punch (low, high) per servo
  std::vector<std::uint8_t> torque_on_;       // one byte (1) per servo
  std::vector<DxlSyncWriteEntry> entries_;    // scratch for the start-up SYNC_WRITEs
  WalkStage stage_ = WalkStage::kStartUp;
  std::size_t replies_pending_ = 0;  // start-up READs still out
  std::int64_t crouch_edges_ = 1;
  std::int64_t crouch_first_edge_ = 0;
  double stall_torque_Nm_ = 0.0;
  std::array<double, 14> last_plan_q_{};  // the generator's angles of the last cycle
  std::size_t next_entry_ = 0;            // first schedule entry not yet in force
  WalkCommand command_;                   // the command in force (stand until the first entry)
  Tick walk_start_ = 0;
  // Leg sensing.
  std::size_t sense_pending_ = 0;  // leg READs of this cycle still out
  double sensed_w_left_ = 0.5;     // the left leg's support share when the READs went out
  LegAngles sensed_plan_l_{};      // the planned leg angles when the READs went out
  LegAngles sensed_plan_r_{};
  Eigen::Vector2d body_rates_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d tilt_error_ = Eigen::Vector2d::Zero();
  std::int64_t packets_sent_ = 0;
  int read_failures_ = 0;
  int unread_servos_ = 0;
  int sense_failures_ = 0;
  // Fall detection.
  FallDetector fall_detector_;
  AccelerometerSource accelerometer_;
  std::optional<Tick> last_accelerometer_start_;  // rising edge of the last pair fed
  int neck_pitch_servo_ = -1;                     // index in servos_, or -1: taken as 0 rad
  int neck_yaw_servo_ = -1;
  std::optional<Tick> fall_detected_at_;
  // Body IMU.
  ImuSource imu_source_;
  std::optional<Tick> last_imu_time_;
  Eigen::Vector2d imu_rates_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d imu_offset_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d imu_crouch_sum_ = Eigen::Vector2d::Zero();
  std::int64_t imu_crouch_samples_ = 0;
  bool imu_ready_ = false;
  // Kicks.
  KickMotion kick_;
  std::optional<KickSide> kick_request_;
  bool kicking_ = false;
  int kicks_done_ = 0;
  std::optional<Tick> kick_started_at_;
  PeriodicEvent tick_;
};

}  // namespace bunnysim
