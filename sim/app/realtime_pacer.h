// Real-time pacing for `bunnysim run --realtime` (and --dxl-pty, which implies it): the run loop
// calls wait_until_sim_time() between slices, and the pacer sleeps until as much wall-clock time
// has passed since it was started as simulated time has since then. The check happens only
// between slices: within one, the simulation runs as fast as it can, so simulated time can be
// up to one slice (1 ms in the run loop) ahead of the wall clock until the wait at the slice's
// end; it is never ahead when wait_until_sim_time() returns. When the machine cannot keep up the
// run falls behind, and the pacer says by how much (behind()), for a warning.
//
// This is the only place wall-clock time touches a run, and it only ever delays: it never
// changes an event, a value or an order, so a paced run without a pty gives the same results as
// an unpaced one. The clock is std::chrono::steady_clock (monotonic; NTP or the user setting the
// date cannot make it jump).
//
// The alignment is absolute, from the start: after a stall (the machine busy elsewhere) the run
// catches up at full speed until simulated time meets the wall clock again, instead of drifting
// later for good.
#pragma once

#include <chrono>

#include "sim/core/time.h"

namespace bunnysim {

class RealtimePacer {
 public:
  using Clock = std::chrono::steady_clock;

  /// How far behind a run must be for a Dynamixel client to notice: 34 ms, the timeout ROBOTIS'
  /// DynamixelSDK (protocol 1.0) allows a short status packet at 1 Mbps with its 16 ms latency
  /// timer (2 × 16 ms + 2 ms). A client that waited that long gives up, and then reads the late
  /// reply as the answer to its next request (docs/dynamixel.md, "Real time").
  static constexpr std::chrono::milliseconds kClientTimeout{34};

  /// Starts pacing now: simulated time `sim_start` (usually the simulator's now()) is matched to
  /// this wall-clock instant.
  explicit RealtimePacer(Tick sim_start = 0);

  /// Returns once the wall clock has reached start + (now − sim_start), sleeping if it is not
  /// there yet; returns at once when the run is behind (or when now is before sim_start).
  /// Never returns early: the wait is rounded up to the next nanosecond.
  void wait_until_sim_time(Tick now);

  /// How far the run was behind the wall clock at the last wait_until_sim_time() call: wall
  /// time elapsed minus simulated time elapsed, 0 when the call had to sleep (or was on time).
  [[nodiscard]] std::chrono::nanoseconds behind() const { return behind_; }
  /// The largest behind() so far.
  [[nodiscard]] std::chrono::nanoseconds max_behind() const { return max_behind_; }
  /// Wall time spent sleeping in wait_until_sim_time(), in total (how much headroom the machine
  /// had).
  [[nodiscard]] std::chrono::nanoseconds slept() const { return slept_; }

  /// Simulated time spent more than kClientTimeout behind the wall clock: each slice (the
  /// simulated time between two wait_until_sim_time() calls) counts when the run was that far
  /// behind at its end.
  [[nodiscard]] Tick time_beyond_client_timeout() const { return beyond_timeout_; }
  /// Real-time factor so far: simulated time over wall time since the start (1 while paced and
  /// keeping up, below 1 when behind).
  [[nodiscard]] double real_time_factor(Tick now) const;

  /// The wall-clock instant simulated time `t` is due at.
  [[nodiscard]] Clock::time_point due(Tick t) const;

 private:
  Clock::time_point wall_start_;
  Tick sim_start_;
  std::chrono::nanoseconds behind_{0};
  std::chrono::nanoseconds max_behind_{0};
  std::chrono::nanoseconds slept_{0};
  Tick last_wait_;           // simulated time of the last wait_until_sim_time() call
  Tick beyond_timeout_ = 0;  // see time_beyond_client_timeout()
};

}  // namespace bunnysim
