#include "sim/fpga/gaze_loop.h"

#include <cmath>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

GazeStabiliserParameters stabiliser_parameters(const VorConfig& config,
                                               const std::array<Titch44Servo*, 8>& servos,
                                               const PwmGenerator& pwm) {
  GazeStabiliserParameters p;
  p.gain_counts_per_deg = config.gain_counts_per_deg;
  for (int eye = 0; eye < 2; ++eye) {
    const auto e = static_cast<std::size_t>(eye);
    const Titch44Servo* servo = servos[static_cast<std::size_t>(p.tilt_channel[e])];
    if (config.y_d_counts) {
      p.fixation_counts[e] = (*config.y_d_counts)[e];
    } else if (servo != nullptr) {
      p.fixation_counts[e] =
          pwm.counts_for_width_us(seconds_from_ticks(servo->pulse_width()) * 1e6);
    }
  }
  if (config.g_offset_counts) p.g_offset_counts = *config.g_offset_counts;
  return p;
}

}  // namespace

FpgaGazeLoop::FpgaGazeLoop(Simulator& sim, std::string name,
                           const SkullAccelerometer* accelerometer,
                           std::array<Titch44Servo*, 8> servos, const VorConfig& config)
    : Component(sim, std::move(name)),
      accelerometer_(accelerometer),
      servos_(servos),
      config_(config),
      stabiliser_(stabiliser_parameters(config, servos, pwm_)),
      calibrated_(config.g_offset_counts.has_value()),
      update_clock_(*this, "gaze_update", Phase::kFpga, stabiliser_.update_clock(),
                    [this](std::int64_t edge) { update(edge); }),
      frame_clock_(*this, "pwm_frame", Phase::kFpga,
                   ClockDomain("pwm_frame", pwm_.frame_period(), pwm_.parameters().frame_origin),
                   [this](std::int64_t edge) { frame(edge); }) {
  if (config_.enabled && accelerometer_ == nullptr) {
    throw SimError(
        "vor.enabled: the robot model has no skull accelerometer for the gaze "
        "stabiliser; set vor.enabled: false");
  }
  // Every channel starts with its servo's pulse, latched at the first frame start.
  for (int c = 0; c < pwm_.channel_count(); ++c) {
    const Titch44Servo* servo = servos_[static_cast<std::size_t>(c)];
    if (servo == nullptr) continue;
    pwm_.write_counts(c, pwm_.counts_for_width_us(seconds_from_ticks(servo->pulse_width()) * 1e6),
                      now() - 1);
  }
  if (config_.enabled) {
    for (const int c : GazeStabiliserParameters{}.tilt_channel) {
      pwm_.set_owner(c, PwmSource::kGazeStabiliser);
    }
  }
}

void FpgaGazeLoop::start() {
  frame_clock_.start();
  if (config_.enabled) update_clock_.start();
}

void FpgaGazeLoop::write_pwm_counts(int channel, std::int32_t counts) {
  pwm_.write_counts(channel, counts, now(), PwmSource::kProcessor);
}

void FpgaGazeLoop::write_pwm_us(int channel, double width_us) {
  pwm_.write_us(channel, width_us, now(), PwmSource::kProcessor);
}

void FpgaGazeLoop::update(std::int64_t) {
  const GazeStabiliserOutput out =
      stabiliser_.update(now(), accelerometer_->sensor().last_complete_period(Mxd2020eAxis::kY));
  if (!calibrated_) {
    // Power-on calibration: the mean inclination over the window before `calibrate` is the
    // board's, so the starting tilt holds (one reading would carry the sensor noise and the
    // body's sway into g_offset).
    if (out.valid && now() + kCalibrationWindow >= config_.calibrate) {
      calibration_sum_deg_ += out.alpha_deg();
      ++calibration_count_;
    }
    if (now() >= config_.calibrate && calibration_count_ > 0) {
      const double mean_deg = calibration_sum_deg_ / static_cast<double>(calibration_count_);
      stabiliser_.set_g_offset_counts(
          static_cast<std::int32_t>(std::lround(stabiliser_.gain() * mean_deg)));
      calibrated_ = true;
    }
    for (const auto& sink : sinks_)
      sink(out);
    return;  // the next update uses it
  }
  if (calibrated_) write_tilts(out);
  for (const auto& sink : sinks_)
    sink(out);
}

void FpgaGazeLoop::write_tilts(const GazeStabiliserOutput& out) {
  const GazeStabiliserParameters defaults;
  for (std::size_t e = 0; e < 2; ++e) {
    const std::int32_t counts = out.tilt_counts[e];
    if (config_.hysteresis_counts > 0 && written_[e] != 0 &&
        std::abs(counts - written_[e]) < config_.hysteresis_counts) {
      continue;
    }
    pwm_.write_counts(defaults.tilt_channel[e], counts, out.available_tick,
                      PwmSource::kGazeStabiliser);
    written_[e] = counts;
  }
}

void FpgaGazeLoop::frame(std::int64_t) {
  pwm_.advance_to(now());
  for (int c = 0; c < pwm_.channel_count(); ++c) {
    Titch44Servo* servo = servos_[static_cast<std::size_t>(c)];
    const PwmPulse& pulse = pwm_.pulse(c);
    if (servo != nullptr && pulse.counts > 0) servo->set_pulse_width(pulse.width);
  }
}

}  // namespace bunnysim
