// Timing of a stage that serves a uniform burst of items (the words of a camera line, the pixels
// of a sub-sampled row, the bytes of a DMA message) behind an input FIFO: the arithmetic the
// clocked FPGA model uses per line instead of one event per item (docs/fpga.md, "Timing").
//
// Items arrive evenly at a_j (j = 0 .. count − 1; UniformBurst::at) into a FIFO of `depth` items in
// front of a stage on `clock`. Item j becomes visible to the stage `sync` cycles after it
// arrives (a clock-domain crossing's synchroniser; 0 within one domain) and the stage accepts one
// item every `interval` cycles (its initiation interval), no earlier than `ready` (when it
// finished the previous burst): item j starts at
//     s_j = max(a_j + sync·T, s_{j−1} + interval·T),   s_0 = max(edge(a_0 + sync·T), ready),
// with s_j on the clock's edges, and leaves the stage `latency` cycles later. This is exact for
// the first and last item; in between the edge rounding of each a_j (under one cycle) is left out
// (the model is cycle-approximate to one cycle per burst).
//
// Occupancy: item j holds a FIFO slot over [a_j, s_j). The largest number held at once is reached
// at an arrival, and because both a_j and the service ticks are arithmetic progressions it is the
// larger of its values at the last arrival before service starts and at the last arrival of the
// burst (both computed here). Items beyond `depth` are lost when the writer cannot be stopped
// (a camera): BurstService::overflowed counts them; a caller with backpressure stalls instead.
#pragma once

#include <cstdint>

#include "sim/core/clock_domain.h"
#include "sim/core/time.h"

namespace bunnysim {

/// `count` items arriving evenly from `first` to `last`: item j at
/// first + floor(j·(last − first)/(count − 1)) (exact at both ends, whatever the spacing).
struct UniformBurst {
  Tick first = 0;
  Tick last = 0;
  std::int64_t count = 0;
  /// count items `spacing` apart from `first`.
  static UniformBurst spaced(Tick first, Tick spacing, std::int64_t count) {
    return {first, first + (count - 1) * spacing, count};
  }
  /// Arrival of item j.
  [[nodiscard]] Tick at(std::int64_t j) const {
    return count > 1 ? first + j * (last - first) / (count - 1) : first;
  }
};

/// A stage's interface timing: what each stage of the model declares (STYLE: Cycles, not Ticks).
struct StageTiming {
  Cycles sync{0};      ///< synchroniser cycles before an arrival is visible
  Cycles interval{1};  ///< initiation interval: cycles between accepted items
  Cycles latency{0};   ///< cycles from acceptance to the item's result
};

/// What serving a burst gave.
struct BurstService {
  Tick first_start = 0;            ///< s_0
  Tick last_start = 0;             ///< s_{count−1}
  Tick first_out = 0;              ///< s_0 + latency
  Tick last_out = 0;               ///< s_{count−1} + latency
  Tick ready = 0;                  ///< when the stage can accept the next burst's first item
  std::int64_t max_occupancy = 0;  ///< most items held in the FIFO at once (before any loss)
  std::int64_t overflowed = 0;     ///< max(0, max_occupancy − depth)
};

/// Serves `in` on `clock` with `timing`, the stage free from `ready`, behind a FIFO of `depth`
/// items. Throws std::invalid_argument for a burst with count < 1 or last < first, or an
/// interval below 1 cycle.
BurstService serve_burst(const UniformBurst& in, const ClockDomain& clock,
                         const StageTiming& timing, Tick ready, std::int64_t depth);

/// Start of item j of a served burst: max(edge(a_j + sync), s_0 + j·interval), s_{count−1} for
/// the last (the same approximation as serve_burst).
Tick item_start(const UniformBurst& in, const ClockDomain& clock, const StageTiming& timing,
                const BurstService& service, std::int64_t j);

}  // namespace bunnysim
