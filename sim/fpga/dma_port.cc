#include "sim/fpga/dma_port.h"

#include <algorithm>
#include <cmath>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

constexpr std::size_t kSlots = 4;  // messages of one kind in flight at once

ClockDomain port_clock(int index, const DmaPortConfig& config) {
  if (!(config.bandwidth_bytes_per_s > 0.0) || !std::isfinite(config.bandwidth_bytes_per_s)) {
    throw SimError("fpga.dma: port " + std::to_string(index) +
                   " bandwidth must be a positive number of bytes a second");
  }
  return ClockDomain::from_frequency("dma_port_" + std::to_string(index),
                                     config.bandwidth_bytes_per_s);
}

}  // namespace

DmaPort::DmaPort(Component& owner, int index, const DmaPortConfig& config)
    : owner_(owner),
      index_(index),
      config_(config),
      clock_(port_clock(index, config)),
      y_slots_(kSlots),
      y_pixels_(kSlots),
      blob_slots_(kSlots),
      vergence_slots_(kSlots),
      event_(owner, "dma_port_" + std::to_string(index), Phase::kFpga, [this] { fire(); }) {
  if (config.fifo_bytes < 1) {
    throw SimError("fpga.dma: port " + std::to_string(index) + " FIFO must hold at least 1 byte");
  }
}

Tick DmaPort::transfer(const UniformBurst& bytes) {
  // Two synchroniser flops into the port's clock, one byte a cycle out.
  const BurstService s =
      serve_burst(bytes, clock_, {Cycles(2), Cycles(1), Cycles(1)}, ready_, config_.fifo_bytes);
  ready_ = s.ready;
  high_water_ = std::max(high_water_, s.max_occupancy);
  overflowed_ += s.overflowed;
  return s.last_out;
}

std::int64_t DmaPort::take_new_overflow() {
  const std::int64_t n = overflowed_ - overflow_reported_;
  overflow_reported_ = overflowed_;
  return n;
}

void DmaPort::deliver(const YFrameMessage& message) {
  const std::size_t slot = next_y_++ % kSlots;
  std::vector<std::uint8_t>& pixels = y_pixels_[slot];
  pixels.assign(message.y.begin(), message.y.end());
  y_slots_[slot] = message;
  y_slots_[slot].y = pixels;
  pending_.push_back({message.header.available_tick, 0, slot});
  schedule();
}

void DmaPort::deliver(const BlobMessage& message) {
  const std::size_t slot = next_blob_++ % kSlots;
  blob_slots_[slot] = message;
  pending_.push_back({message.header.available_tick, 1, slot});
  schedule();
}

void DmaPort::deliver(const VergenceMessage& message) {
  const std::size_t slot = next_vergence_++ % kSlots;
  vergence_slots_[slot] = message;
  pending_.push_back({message.header.available_tick, 2, slot});
  schedule();
}

void DmaPort::schedule() {
  const int kind = pending_.back().kind;
  // Keep delivery order by tick, first queued first among equal ticks.
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const Pending& a, const Pending& b) { return a.when < b.when; });
  const auto in_flight = std::count_if(pending_.begin(), pending_.end(),
                                       [&](const Pending& p) { return p.kind == kind; });
  if (static_cast<std::size_t>(in_flight) > kSlots) {
    owner_.fail("DMA port " + std::to_string(index_) +
                " has more messages in flight than its buffers hold (is its bandwidth far too "
                "low for the video?)");
  }
  const Tick when = std::max(pending_.front().when, owner_.now());
  if (!event_.scheduled() || event_.when() != when) {
    if (event_.scheduled()) event_.deschedule();
    event_.schedule(when);
  }
}

void DmaPort::fire() {
  const Tick now = owner_.now();
  while (!pending_.empty() && pending_.front().when <= now) {
    const Pending p = pending_.front();
    pending_.pop_front();
    ++delivered_;
    if (p.kind == 0) {
      for (const auto& sink : y_sinks_)
        sink(y_slots_[p.slot]);
    } else if (p.kind == 1) {
      for (const auto& sink : blob_sinks_)
        sink(blob_slots_[p.slot]);
    } else {
      for (const auto& sink : vergence_sinks_)
        sink(vergence_slots_[p.slot]);
    }
  }
  if (!pending_.empty()) event_.schedule(std::max(pending_.front().when, now));
}

}  // namespace bunnysim
