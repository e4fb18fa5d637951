#include "sim/fpga/pwm_generator.h"

#include <cmath>
#include <string>

#include "sim/core/error.h"

namespace bunnysim {
namespace {

[[noreturn]] void fail(const std::string& message, std::optional<Tick> tick = std::nullopt) {
  ErrorContext context;
  context.component = "pwm_generator";
  context.sim_time = tick;
  throw SimError(message, context);
}

}  // namespace

PwmGenerator::PwmGenerator(const PwmGeneratorParameters& params) : params_(params) {
  const PwmGeneratorParameters& p = params_;
  if (p.channel_count < 1 || p.channel_count > 64) {
    fail("PwmGeneratorParameters.channel_count must be in [1, 64] (got " +
         std::to_string(p.channel_count) + ")");
  }
  if (p.fpga_clock_period <= 0) fail("PwmGeneratorParameters.fpga_clock_period must be > 0");
  if (p.cycles_per_frame <= 0 || p.cycles_per_frame > (std::int64_t{1} << 32)) {
    fail("PwmGeneratorParameters.cycles_per_frame must be in [1, 2^32] (got " +
         std::to_string(p.cycles_per_frame) + ")");
  }
  if (p.counts_per_frame < 2 || p.counts_per_frame > p.cycles_per_frame) {
    fail("PwmGeneratorParameters.counts_per_frame must be in [2, cycles_per_frame] (got " +
         std::to_string(p.counts_per_frame) + ")");
  }
  frame_period_ = p.cycles_per_frame * p.fpga_clock_period;
  channels_.resize(static_cast<std::size_t>(p.channel_count));
}

double PwmGenerator::count_us() const {
  return static_cast<double>(frame_period_) / kTicksPerMicrosecond / params_.counts_per_frame;
}

Tick PwmGenerator::next_frame_start_after(Tick t) const {
  if (t < params_.frame_origin) return params_.frame_origin;
  return frame_start((t - params_.frame_origin) / frame_period_ + 1);
}

Tick PwmGenerator::width_of_counts(std::int32_t counts) const {
  // Count n is reached on cycle ceil(n · C / N) of the frame (phase-accumulator clock enable).
  const std::int64_t num = static_cast<std::int64_t>(counts) * params_.cycles_per_frame;
  const std::int64_t cycles = (num + params_.counts_per_frame - 1) / params_.counts_per_frame;
  return cycles * params_.fpga_clock_period;
}

std::int32_t PwmGenerator::counts_for_width_us(double width_us) const {
  return static_cast<std::int32_t>(std::llround(width_us / count_us()));
}

void PwmGenerator::check_channel(int channel, const char* what) const {
  if (channel < 0 || channel >= params_.channel_count) {
    fail(std::string("PwmGenerator::") + what + ": channel must be in [0, " +
         std::to_string(params_.channel_count) + ") (got " + std::to_string(channel) + ")");
  }
}

void PwmGenerator::set_owner(int channel, PwmSource source) {
  check_channel(channel, "set_owner");
  channels_[static_cast<std::size_t>(channel)].owner = source;
}

PwmSource PwmGenerator::owner(int channel) const {
  check_channel(channel, "owner");
  return channels_[static_cast<std::size_t>(channel)].owner;
}

const PwmPulse& PwmGenerator::pulse(int channel) const {
  check_channel(channel, "pulse");
  return channels_[static_cast<std::size_t>(channel)].active;
}

std::int32_t PwmGenerator::register_counts(int channel) const {
  check_channel(channel, "register_counts");
  const Channel& c = channels_[static_cast<std::size_t>(channel)];
  return c.pending ? c.pending_counts : c.active.counts;
}

void PwmGenerator::advance_to(Tick tick) {
  if (tick <= last_tick_) return;  // already there
  last_tick_ = tick;
  if (tick < params_.frame_origin) return;
  const std::int64_t k = (tick - params_.frame_origin) / frame_period_;
  if (k <= frame_) return;
  // Every pending write was made before frame frame_ + 1 started, so that frame latches it.
  const Tick latched_at = frame_start(frame_ + 1);
  for (Channel& c : channels_) {
    if (!c.pending) continue;
    c.active.counts = c.pending_counts;
    c.active.width = width_of_counts(c.pending_counts);
    c.active.effective = latched_at;
    c.pending = false;
  }
  frame_ = k;
}

std::optional<Tick> PwmGenerator::write_counts(int channel, std::int32_t counts, Tick tick,
                                               PwmSource source) {
  check_channel(channel, "write_counts");
  if (counts < 0 || counts >= params_.counts_per_frame) {
    fail("PwmGenerator::write_counts: channel " + std::to_string(channel) +
             ": counts must be in [0, " + std::to_string(params_.counts_per_frame) + ") (got " +
             std::to_string(counts) + ")",
         tick);
  }
  if (tick < last_tick_) {
    fail("PwmGenerator::write_counts: channel " + std::to_string(channel) + ": a write at " +
             format_seconds(tick) + " s comes after time " + format_seconds(last_tick_) +
             " s (writes must come in time order)",
         tick);
  }
  advance_to(tick);
  Channel& c = channels_[static_cast<std::size_t>(channel)];
  if (c.owner != source) {
    ++rejected_writes_;
    return std::nullopt;
  }
  c.pending = true;
  c.pending_counts = counts;
  return next_frame_start_after(tick);
}

std::optional<Tick> PwmGenerator::write_us(int channel, double width_us, Tick tick,
                                           PwmSource source) {
  const double counts = width_us / count_us();
  if (!(counts > -0.5 && counts < params_.counts_per_frame - 0.5)) {
    fail("PwmGenerator::write_us: channel " + std::to_string(channel) + ": width must be in [0, " +
             format_seconds(frame_period_) + " s) (got " + std::to_string(width_us) + " us)",
         tick);
  }
  return write_counts(channel, counts_for_width_us(width_us), tick, source);
}

}  // namespace bunnysim
