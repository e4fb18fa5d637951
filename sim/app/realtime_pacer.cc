#include "sim/app/realtime_pacer.h"

#include <algorithm>
#include <thread>

namespace bunnysim {

RealtimePacer::RealtimePacer(Tick sim_start)
    : wall_start_(Clock::now()), sim_start_(sim_start), last_wait_(sim_start) {}

double RealtimePacer::real_time_factor(Tick now) const {
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  return wall_s > 0.0 ? seconds_from_ticks(std::max<Tick>(0, now - sim_start_)) / wall_s : 1.0;
}

RealtimePacer::Clock::time_point RealtimePacer::due(Tick t) const {
  const Tick elapsed = std::max<Tick>(0, t - sim_start_);
  // Picoseconds to nanoseconds, rounded up so that the pacer never lets a run get ahead.
  const std::chrono::nanoseconds wait((elapsed + kTicksPerNanosecond - 1) / kTicksPerNanosecond);
  return wall_start_ + std::chrono::duration_cast<Clock::duration>(wait);
}

void RealtimePacer::wait_until_sim_time(Tick now) {
  const Clock::time_point target = due(now);
  const Clock::time_point entered = Clock::now();
  const Tick slice = std::max<Tick>(0, now - last_wait_);
  last_wait_ = std::max(last_wait_, now);
  if (entered >= target) {
    behind_ = std::chrono::duration_cast<std::chrono::nanoseconds>(entered - target);
    max_behind_ = std::max(max_behind_, behind_);
    if (behind_ > kClientTimeout) beyond_timeout_ += slice;
    return;
  }
  behind_ = std::chrono::nanoseconds(0);
  // sleep_until may wake early on some systems (signals); check the clock again.
  Clock::time_point woke = entered;
  while (woke < target) {
    std::this_thread::sleep_until(target);
    woke = Clock::now();
  }
  slept_ += std::chrono::duration_cast<std::chrono::nanoseconds>(woke - entered);
}

}  // namespace bunnysim
