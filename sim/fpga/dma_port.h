// One of the FPGA's two DMA ports to a processor's camera interface (docs/fpga.md, "DMA"):
// bytes leave its output FIFO at the port's byte rate, in the order they were queued; a message
// is delivered (Phase::kFpga) at the tick its last byte has crossed.
//
// Timing: the port has its own clock, one byte a cycle (bandwidth_bytes_per_s, rounded once to
// a whole number of ps a byte); bytes queued as a burst (a Y row as the sub-sampler produces
// it, a result message at once) cross a two-flop synchroniser into the port's domain, wait in
// the FIFO, and leave one a cycle (sim/fpga/burst_timing.h). The FIFO's largest occupancy is
// recorded; bytes beyond its depth are lost (the video stages cannot be stopped) and the message
// they belong to is marked bad.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "sim/core/clock_domain.h"
#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/fpga/burst_timing.h"
#include "sim/fpga/dma_messages.h"
#include "sim/fpga/fpga_config.h"

namespace bunnysim {

class DmaPort {
 public:
  using YFrameSink = std::function<void(const YFrameMessage&)>;
  using BlobSink = std::function<void(const BlobMessage&)>;
  using VergenceSink = std::function<void(const VergenceMessage&)>;

  /// Port `index` of `owner`. Throws SimError for a bandwidth ≤ 0 or a FIFO depth < 1.
  DmaPort(Component& owner, int index, const DmaPortConfig& config);

  [[nodiscard]] int index() const { return index_; }
  [[nodiscard]] const ClockDomain& clock() const { return clock_; }

  void add_y_frame_sink(YFrameSink sink) { y_sinks_.push_back(std::move(sink)); }
  void add_blob_sink(BlobSink sink) { blob_sinks_.push_back(std::move(sink)); }
  void add_vergence_sink(VergenceSink sink) { vergence_sinks_.push_back(std::move(sink)); }
  [[nodiscard]] bool has_sinks() const {
    return !y_sinks_.empty() || !blob_sinks_.empty() || !vergence_sinks_.empty();
  }

  /// Queues `bytes` (a burst of byte arrivals) and returns the tick its last byte has crossed.
  /// Bursts come in the order of their first arrival.
  Tick transfer(const UniformBurst& bytes);

  /// Delivers `message` at message.header.available_tick (≥ now). The Y frame's pixels are
  /// copied into the port's buffer, so the caller may reuse its image.
  void deliver(const YFrameMessage& message);
  void deliver(const BlobMessage& message);
  void deliver(const VergenceMessage& message);

  /// Largest FIFO occupancy (bytes) since the last reset_high_water().
  [[nodiscard]] std::int64_t high_water_bytes() const { return high_water_; }
  void reset_high_water() { high_water_ = 0; }
  /// Bytes lost to a full FIFO, in all.
  [[nodiscard]] std::int64_t overflowed_bytes() const { return overflowed_; }
  /// Bytes lost since the last call (what marks the next message bad).
  std::int64_t take_new_overflow();
  [[nodiscard]] std::int64_t messages_delivered() const { return delivered_; }

 private:
  struct Pending {
    Tick when = 0;
    int kind = 0;  // 0 Y, 1 blob, 2 vergence
    std::size_t slot = 0;
  };
  void schedule();
  void fire();

  Component& owner_;
  int index_;
  DmaPortConfig config_;
  ClockDomain clock_;
  Tick ready_ = 0;
  std::int64_t high_water_ = 0;
  std::int64_t overflowed_ = 0;
  std::int64_t overflow_reported_ = 0;
  std::int64_t delivered_ = 0;
  // Pending messages in delivery order (ticks never decrease within a kind: a port is a FIFO).
  std::deque<Pending> pending_;
  std::vector<YFrameMessage> y_slots_;
  std::vector<std::vector<std::uint8_t>> y_pixels_;
  std::vector<BlobMessage> blob_slots_;
  std::vector<VergenceMessage> vergence_slots_;
  std::size_t next_y_ = 0, next_blob_ = 0, next_vergence_ = 0;
  std::vector<YFrameSink> y_sinks_;
  std::vector<BlobSink> blob_sinks_;
  std::vector<VergenceSink> vergence_sinks_;
  Event event_;
};

}  // namespace bunnysim
