// The skull FPGA's PWM generator for the eight Titch44 micro servos (docs/fpga.md, "PWM
// generator"): one 20 ms frame for all channels, each channel high from the frame start for its
// pulse width, widths in counts of a fractional clock enable on the 200 MHz clock.
//
// Inputs:  pulse-width register writes, per channel, with the tick of the write: from the gaze
//          stabiliser (the eye-tilt channels) and from the processors (the others).
// Outputs: per channel, the pulse on the line in the current frame: its width in counts and in
//          ticks (what Titch44Servo::set_pulse_width takes) and the frame start at which that
//          width took effect.
//
// Timing:  frame k starts at frame_origin + k · 20 ms (4'000'000 FPGA cycles, exact). Registers
//          are double-buffered: a write at tick t takes effect at the first frame start strictly
//          after t and holds for whole frames until the next write is latched; a write at a
//          frame start tick is therefore latched one frame later (the latch is the first thing
//          that happens at that tick). Several writes inside one frame: the last one wins.
// Counts:  one count = 1/540 ms = 1.852 µs = 1/3° of Titch44 travel (1.5–2.5 ms for ±90°), so
//          1.5 / 2.0 / 2.5 ms are 810 / 1080 / 1350 counts and a frame is 10'800 counts. The count
//          enable fires on FPGA cycle ceil(n · 4'000'000 / 10'800) of the frame for count n (a
//          27/10'000 phase accumulator), so a pulse of n counts is ceil(n · 10'000 / 27) cycles
//          of 5 ns long: exact whenever n is a multiple of 27, otherwise at most 5 ns longer.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "sim/core/time.h"

namespace bunnysim {

/// Which side of the FPGA drives a channel's pulse-width register.
enum class PwmSource : std::uint8_t {
  kProcessor = 0,   ///< written by the ARM processors (eye pans, ears; tilts when no VOR)
  kGazeStabiliser,  ///< written by the FPGA's gaze stabiliser (the eye tilts)
};

/// Channel numbers of models/bunny.urdf (`pwm_channel` of each Titch44).
namespace pwm_channel {
inline constexpr int kLeftEyePan = 0;
inline constexpr int kLeftEyeTilt = 1;
inline constexpr int kRightEyePan = 2;
inline constexpr int kRightEyeTilt = 3;
inline constexpr int kLeftEarYaw = 4;
inline constexpr int kLeftEarPitch = 5;
inline constexpr int kRightEarYaw = 6;
inline constexpr int kRightEarPitch = 7;
}  // namespace pwm_channel

/// Every constant of the generator; the defaults are the design in docs/fpga.md.
struct PwmGeneratorParameters {
  int channel_count = 8;
  Tick fpga_clock_period = 5 * kTicksPerNanosecond;  ///< 200 MHz
  std::int64_t cycles_per_frame = 4'000'000;         ///< 20 ms frame
  std::int32_t counts_per_frame = 10'800;            ///< one count = 1/540 ms
  Tick frame_origin = 0;                             ///< start of frame 0
};

/// The pulse a channel outputs in the current frame.
struct PwmPulse {
  std::int32_t counts = 0;  ///< register value; 0 = no pulse (the line stays low)
  Tick width = 0;           ///< high time on the line, on the 200 MHz grid
  Tick effective = 0;       ///< frame start at which this width took effect
};

class PwmGenerator {
 public:
  /// Throws SimError when a parameter is out of range.
  explicit PwmGenerator(const PwmGeneratorParameters& params = {});

  [[nodiscard]] const PwmGeneratorParameters& parameters() const { return params_; }
  [[nodiscard]] int channel_count() const { return params_.channel_count; }
  /// Frame period (20 ms).
  [[nodiscard]] Tick frame_period() const { return frame_period_; }
  /// Nominal length of one count (1/540 ms), µs.
  [[nodiscard]] double count_us() const;
  /// Start of frame k.
  [[nodiscard]] Tick frame_start(std::int64_t k) const {
    return params_.frame_origin + k * frame_period_;
  }
  /// The first frame start strictly after `t`: when a write at `t` takes effect.
  [[nodiscard]] Tick next_frame_start_after(Tick t) const;
  /// Width on the line of a pulse of `counts` (ceil(counts · cycles/counts_per_frame) cycles).
  [[nodiscard]] Tick width_of_counts(std::int32_t counts) const;
  /// The count nearest to `width_us` (what a processor writes for a width in µs).
  [[nodiscard]] std::int32_t counts_for_width_us(double width_us) const;

  /// Who may write `channel` (default: the processors for every channel). Throws SimError for a
  /// channel out of range.
  void set_owner(int channel, PwmSource source);
  [[nodiscard]] PwmSource owner(int channel) const;

  /// Writes `counts` into `channel`'s register at `tick`. Returns the frame start at which it
  /// takes effect, or nullopt when `source` does not own the channel (the write is dropped and
  /// counted in rejected_writes()). Throws SimError for a channel out of range, counts outside
  /// [0, counts_per_frame) or a tick before the last one seen (writes come in time order).
  std::optional<Tick> write_counts(int channel, std::int32_t counts, Tick tick,
                                   PwmSource source = PwmSource::kProcessor);
  /// write_counts() with the count nearest to `width_us`.
  std::optional<Tick> write_us(int channel, double width_us, Tick tick,
                               PwmSource source = PwmSource::kProcessor);

  /// Runs every frame start at or before `tick`, latching the registers written before it.
  /// A tick at or before the last one seen (by advance_to or a write) does nothing.
  void advance_to(Tick tick);
  /// Index of the current frame (the last frame start advanced to), −1 before frame 0.
  [[nodiscard]] std::int64_t current_frame() const { return frame_; }
  /// The pulse `channel` outputs in the current frame.
  [[nodiscard]] const PwmPulse& pulse(int channel) const;
  /// The register's value as a processor reads it back: the last write (latched or not), else
  /// the pulse on the line.
  [[nodiscard]] std::int32_t register_counts(int channel) const;
  /// Writes dropped because the source did not own the channel.
  [[nodiscard]] std::int64_t rejected_writes() const { return rejected_writes_; }

  // Resource estimate for the FPGA report (docs/fpga.md): no RAM, no multiplier; a shared
  // 14-bit count and phase accumulator, a 14-bit shadow and active register and a comparator
  // per channel.
  static constexpr int kRamBits = 0;
  static constexpr int kM9kBlocks = 0;
  static constexpr int kMultipliers18x18 = 0;
  static constexpr int kRegistersEstimate = 2 * 14 + 8 * (2 * 14 + 1);
  static constexpr int kLogicElementsEstimate = 400;

 private:
  struct Channel {
    PwmSource owner = PwmSource::kProcessor;
    PwmPulse active;
    bool pending = false;
    std::int32_t pending_counts = 0;
  };
  void check_channel(int channel, const char* what) const;

  PwmGeneratorParameters params_;
  Tick frame_period_ = 0;
  std::vector<Channel> channels_;
  std::int64_t frame_ = -1;
  Tick last_tick_ = std::numeric_limits<Tick>::min();
  std::int64_t rejected_writes_ = 0;
};

}  // namespace bunnysim
