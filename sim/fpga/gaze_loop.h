// The FPGA's servo side as a clocked component (docs/fpga.md, "Gaze stabiliser", "PWM
// generator"; docs/vor.md): every 8 ms the gaze stabiliser reads the skull accelerometer's DOUTY
// period and writes both eye-tilt pulses by eq. 3; at every 20 ms PWM frame start the eight
// channels' pulses go to the Titch44 servos. The processors write the other channels (eye pans,
// ears) and, with the VOR off, the tilts; they may set k, y_d and g_offset at run time.
//
// Inputs:  the accelerometer's last complete DOUTY period (Phase::kFpga, after kSense);
//          register writes from the processors (write_pwm_*, set_*), at their tick.
// Outputs: Titch44Servo::set_pulse_width at each PWM frame start (Phase::kFpga), for the
//          channels that carry a pulse; the stabiliser's outputs (last_output(), sinks).
//
// Start-up: every channel's register holds the pulse its servo starts with (the scene's joint
// angles), latched at frame 0. y_d defaults to the tilt servos' starting pulses; g_offset, unless
// given, is calibrated at `calibrate` as k times the mean α of the updates in the 96 ms before
// it (what the processors do at power-on, so that the robot's starting eye tilt is the
// fixation); until then the stabiliser's writes are held.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/actuators/titch44_servo.h"
#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/fpga/gaze_stabiliser.h"
#include "sim/fpga/pwm_generator.h"
#include "sim/sensors/skull_accelerometer.h"

namespace bunnysim {

/// The scene's `vor` section (docs/scenes.md).
struct VorConfig {
  bool enabled = true;               ///< the gaze stabiliser drives the eye tilts
  double gain_counts_per_deg = 3.0;  ///< k of eq. 3 (PWM counts of 1/540 ms per degree)
  std::optional<std::array<std::int32_t, 2>> y_d_counts;  ///< default: the starting tilt pulses
  std::optional<std::int32_t> g_offset_counts;            ///< default: calibrated (see above)
  Tick calibrate = 200 * kTicksPerMillisecond;            ///< when g_offset is calibrated
  /// Output hysteresis (not in the paper; 0 = eq. 3 as given): a tilt pulse is rewritten only
  /// when eq. 3 moves this many counts or more from the one on the line, so that sway and noise
  /// do not dither it across the servo's deadband (docs/vor.md).
  std::int32_t hysteresis_counts = 0;
};

class FpgaGazeLoop : public Component {
 public:
  using OutputSink = std::function<void(const GazeStabiliserOutput&)>;

  /// `servos[c]` is the Titch44 on PWM channel c (null when none). `accelerometer` may be null
  /// (no VOR possible: enabled VOR is then refused with a SimError).
  FpgaGazeLoop(Simulator& sim, std::string name, const SkullAccelerometer* accelerometer,
               std::array<Titch44Servo*, 8> servos, const VorConfig& config);

  /// Starts the 8 ms and 20 ms clocks at their first edges at or after now.
  void start();

  // The processors' side (their writes take effect at the next PWM frame start).
  void write_pwm_counts(int channel, std::int32_t counts);
  void write_pwm_us(int channel, double width_us);
  void set_gain(double counts_per_deg) { stabiliser_.set_gain(counts_per_deg); }
  void set_fixation_counts(Eye eye, std::int32_t counts) {
    stabiliser_.set_fixation_counts(eye, counts);
  }
  void set_g_offset_counts(std::int32_t counts) { stabiliser_.set_g_offset_counts(counts); }

  void add_output_sink(OutputSink sink) { sinks_.push_back(std::move(sink)); }
  [[nodiscard]] const VorConfig& config() const { return config_; }
  [[nodiscard]] const GazeStabiliser& stabiliser() const { return stabiliser_; }
  [[nodiscard]] const PwmGenerator& pwm() const { return pwm_; }
  [[nodiscard]] bool calibrated() const { return calibrated_; }

 private:
  void update(std::int64_t edge);
  void frame(std::int64_t edge);
  void write_tilts(const GazeStabiliserOutput& out);

  const SkullAccelerometer* accelerometer_;
  std::array<Titch44Servo*, 8> servos_;
  VorConfig config_;
  PwmGenerator pwm_;
  GazeStabiliser stabiliser_;
  bool calibrated_ = false;
  std::array<std::int32_t, 2> written_{0, 0};  // the tilt pulses last written (hysteresis)
  static constexpr Tick kCalibrationWindow = 96 * kTicksPerMillisecond;
  double calibration_sum_deg_ = 0.0;
  std::int64_t calibration_count_ = 0;
  std::vector<OutputSink> sinks_;
  PeriodicEvent update_clock_;
  PeriodicEvent frame_clock_;
};

}  // namespace bunnysim
