// The walking controller: the robot's software that walks the Bunny on its AX-12+ servos with the
// kinematic gait core (walk_pattern.h). Like the standing controller it talks only to the
// Dynamixel bus master and reads the robot description (sim/model, read-only); it never reads the
// physics.
//
// Inputs:  the robot model (legs, masses, each joint's <bunny:actuator>: bus ID, direction, zero
//          offset), a command schedule, the gait parameters; the servos' Present Position,
//          read once over the bus at start-up.
// Outputs: Dynamixel packets: compliance settings and torque enable (SYNC_WRITE, once), READs of
//          Present Position (once per servo), then goal positions of every AX-12+ (SYNC_WRITE at
//          the gait's control rate, 100 Hz).
//
// Sequence (docs/gait.md, "Walking on the servos"):
//  1. edge 0: SYNC_WRITE of the compliance margins, slopes and punch, then Torque Enable = 1.
//     No goal is written, so each servo holds the position it first reported (the firmware's
//     power-on goal): the robot stays as it was placed.
//  2. edge 1: one READ of Present Position per servo (each 0.66 ms on the bus at the default
//     return delay); a failed READ is retried twice, then that servo starts from the stance.
//  3. from the first edge after the last reply: the crouch, a quintic blend in joint space from
//     the read pose to the gait's standing (crouched) pose over crouch_s.
//  4. then the pattern generator is stepped once per edge with the command of the schedule in
//     force, and its 12 leg and 2 shoulder pitch angles are sent as goal positions; every other
//     AX-12+ (shoulder roll, elbows, neck) holds the angle it was read at.
// Fall detection needs the robot's own body sensors (a body IMU, not modelled yet); the
// controller has none and keeps walking whatever happens.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "controllers/gait/compliance_compensation.h"
#include "controllers/gait/walk_pattern.h"
#include "sim/bus/bus_master.h"
#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/model/robot_model.h"

namespace bunnysim {

/// One entry of the command schedule: from `start` (simulated time since the start of the run)
/// until the next entry, the generator is given `command`. Before the first entry, and before the
/// crouch has ended, the robot stands.
struct WalkScheduleEntry {
  Tick start = 0;
  WalkCommand command;
};

struct WalkingControllerConfig {
  /// Gait parameters. control_period_s sets the controller's rate; p_TCom_m is recomputed from
  /// the model for torso_height_m (walk_params_from_model).
  WalkParams params;
  /// Duration of the move from the starting pose into the gait's standing pose.
  double crouch_s = 1.0;
  /// The command schedule, in increasing `start` order (equal starts: the later entry wins).
  std::vector<WalkScheduleEntry> schedule;
  /// Written to every servo at start-up.
  Ax12GaitSettings servo;
  /// Add to each leg goal the error its servo needs to carry the planned static load
  /// (compliance_compensation.h), so that the joints hold the planned angles.
  bool compensate_compliance = true;
  /// Loads below this are left to the gear friction (no compensation).
  double compensation_deadband_Nm = 0.0;
  /// Back-EMF damping of an AX-12+ at its output, for the compensation of the error a moving
  /// joint needs: K·k_e/R from the e-manual's figures (K = 1.5 N·m / 1.5 A, k_e = 12 V / 59 rpm,
  /// R = 12 V / 1.5 A) = 0.243 N·m·s/rad; 0 leaves motion uncompensated.
  double back_emf_damping_Nm_s_per_rad = 0.243;
  /// Read the 12 leg servos' Present Position and Present Speed every cycle (12 READs, about
  /// 2.2 ms on the bus at return delay 0) and give the gait's balance feedback (params.balance)
  /// the torso's roll and pitch rates as the supporting leg(s) see them (proprioception.h).
  /// false: open loop, no READs while walking.
  bool sense_legs = true;
};

/// The controller's stage (see the header comment).
enum class WalkStage { kStartUp, kReading, kCrouch, kWalking };

class WalkingController : public Component {
 public:
  /// Builds the gait from `model` (WalkModel, walk_params_from_model) and lists every AX-12+ of
  /// the model on the bus. Throws SimError (component `name`) when the model's legs do not suit
  /// the gait, the parameters are invalid, the schedule is not in time order, or the crouch is
  /// not positive. `model` must outlive the controller.
  WalkingController(Simulator& sim, std::string name, BusMaster& master, const RobotModel& model,
                    WalkingControllerConfig config);

  [[nodiscard]] WalkStage stage() const { return stage_; }
  /// The pattern generator (its plan and output, in the walk's odometry frame W, which is where
  /// the robot stood when it started walking).
  [[nodiscard]] const WalkPatternGenerator& generator() const { return generator_; }
  [[nodiscard]] const WalkingControllerConfig& config() const { return config_; }
  /// Tick of the first generator step (valid once stage() is kWalking).
  [[nodiscard]] Tick walk_start() const { return walk_start_; }
  /// The joint angles read from the servos at start-up, by joint name (URDF radians).
  [[nodiscard]] double start_angle_rad(const std::string& joint) const;
  /// The joint angle last sent as a goal to the servo of `joint` (URDF radians, before rounding
  /// to the servo's 0.29° steps).
  [[nodiscard]] double goal_angle_rad(const std::string& joint) const;
  /// Packets sent so far (SYNC_WRITEs and READs).
  [[nodiscard]] std::int64_t packets_sent() const { return packets_sent_; }
  /// READs of Present Position that got no valid reply (retries included).
  [[nodiscard]] int read_failures() const { return read_failures_; }
  /// Leg READs while walking that got no valid reply (that servo's last reading is used).
  [[nodiscard]] int sense_failures() const { return sense_failures_; }
  /// The torso's roll and pitch rates (rad/s, about T's x and y) last estimated from the legs.
  [[nodiscard]] const Eigen::Vector2d& sensed_body_rates() const { return body_rates_; }
  /// Servos that started from the stance because no READ succeeded.
  [[nodiscard]] int unread_servos() const { return unread_servos_; }
  /// The AX-12+ full torque the compliance compensation assumes: the e-manual's 1.5 N·m at 12 V,
  /// scaled to the mean Present Voltage read at start-up (valid from the crouch on).
  [[nodiscard]] double stall_torque_Nm() const { return stall_torque_Nm_; }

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
    double voltage_V = 0.0;  ///< Present Voltage at start-up (0 when not read)
    double sensed_rad = 0.0;    ///< Present Position of the last cycle (joint radians)
    double sensed_rad_s = 0.0;  ///< Present Speed of the last cycle (joint rad/s)
    bool read = false;
    int attempts = 0;
  };

  void tick(std::int64_t edge);
  void start_up();
  void read_position(std::size_t index);
  void on_position(std::size_t index, const DxlResult& result);
  void send_goals();
  void sense_legs();
  /// The left leg's share of the support in `o` (1 in left single support, 0 in right).
  [[nodiscard]] double support_share_left(const WalkOutput& o) const;
  void on_leg_state(std::size_t index, const DxlResult& result);
  void estimate_body_rates();
  /// Adds the compliance compensation of the generator's output `o` to the 14 angles of `q`:
  /// the static load of the 12 leg joints and the back-EMF of all 14 moving at `q_rate`.
  void compensate(const WalkOutput& o, const std::array<double, 14>& q_rate,
                  std::array<double, 14>& q) const;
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
  std::size_t replies_pending_ = 0;
  std::size_t sense_pending_ = 0;  // leg READs of this cycle still out
  int sense_failures_ = 0;
  Eigen::Vector2d body_rates_ = Eigen::Vector2d::Zero();
  double sensed_w_left_ = 0.5;  // the left leg's share of the support when the READs went out
  std::int64_t crouch_edges_ = 1;
  std::int64_t crouch_first_edge_ = 0;
  double stall_torque_Nm_ = 0.0;  // full torque at the supply voltage read at start-up
  std::array<double, 14> last_plan_q_{};  // the generator's angles of the last cycle
  std::size_t next_entry_ = 0;  // first schedule entry not yet in force
  WalkCommand command_;         // the command in force (stand until the first entry)
  Tick walk_start_ = 0;
  std::int64_t packets_sent_ = 0;
  int read_failures_ = 0;
  int unread_servos_ = 0;
  PeriodicEvent tick_;
};

}  // namespace bunnysim
