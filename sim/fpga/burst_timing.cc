#include "sim/fpga/burst_timing.h"

#include <algorithm>
#include <stdexcept>

namespace bunnysim {

BurstService serve_burst(const UniformBurst& in, const ClockDomain& clock,
                         const StageTiming& timing, Tick ready, std::int64_t depth) {
  if (in.count < 1) throw std::invalid_argument("serve_burst: a burst needs at least one item");
  if (in.last < in.first) throw std::invalid_argument("serve_burst: last arrival before the first");
  if (timing.interval.count() < 1) throw std::invalid_argument("serve_burst: interval < 1 cycle");
  const Tick sync = clock.cycles_to_ticks(timing.sync);
  const Tick step = clock.cycles_to_ticks(timing.interval);
  const std::int64_t n = in.count;

  BurstService out;
  out.first_start =
      std::max(clock.first_edge_at_or_after(in.first + sync), clock.first_edge_at_or_after(ready));
  // s_last: the later of the last item's own visibility and the stage working back to back from
  // s_0 (the maximum over k of a_k + sync + (n−1−k)·step is at an end, as it is linear in k).
  out.last_start =
      std::max(clock.first_edge_at_or_after(in.last + sync), out.first_start + (n - 1) * step);
  out.first_out = out.first_start + clock.cycles_to_ticks(timing.latency);
  out.last_out = out.last_start + clock.cycles_to_ticks(timing.latency);
  out.ready = out.last_start + step;

  // Occupancy at arrival m: (m + 1) minus the items already started, min(P1, P2), where P1 counts
  // items visible by a_m and P2 the stage's back-to-back starts by a_m.
  // Occupancy at arrival m: (m + 1) minus the items already started, min(P1, P2), where P1 counts
  // items visible by a_m and P2 the stage's back-to-back starts by a_m.
  const Tick span = in.last - in.first;
  // Items j with a_j ≤ x: floor(j·span/(n−1)) ≤ x − first  ⟺  j·span < (x − first + 1)·(n − 1).
  const auto arrived_by = [&](Tick x) -> std::int64_t {
    if (x < in.first) return 0;
    if (n == 1 || span == 0) return n;
    // (bursts span at most a frame, 3.3e10 ps, of at most a few thousand items: no overflow)
    const std::int64_t bound = (x - in.first + 1) * (n - 1) - 1;
    return std::min<std::int64_t>(static_cast<std::int64_t>(bound / span) + 1, n);
  };
  const auto occupancy_at = [&](std::int64_t m) {
    const Tick t = in.at(m);
    const std::int64_t visible = std::min(arrived_by(t - sync), m + 1);
    const std::int64_t started =
        t < out.first_start ? 0 : std::min<std::int64_t>((t - out.first_start) / step + 1, m + 1);
    return m + 1 - std::min(visible, started);
  };
  // The last arrival strictly before s_0 (−1 when none).
  const std::int64_t m0 = arrived_by(out.first_start - 1) - 1;
  out.max_occupancy = occupancy_at(n - 1);
  if (m0 >= 0) out.max_occupancy = std::max(out.max_occupancy, occupancy_at(m0));
  out.overflowed = std::max<std::int64_t>(0, out.max_occupancy - depth);
  return out;
}

Tick item_start(const UniformBurst& in, const ClockDomain& clock, const StageTiming& timing,
                const BurstService& service, std::int64_t j) {
  if (j <= 0) return service.first_start;
  if (j >= in.count - 1) return service.last_start;
  return std::max(clock.first_edge_at_or_after(in.at(j) + clock.cycles_to_ticks(timing.sync)),
                  service.first_start + j * clock.cycles_to_ticks(timing.interval));
}

}  // namespace bunnysim
