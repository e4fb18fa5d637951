#include "sim/app/realtime_pacer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace bunnysim {
namespace {

// Wall-clock tests on a shared, noisy machine: every check is a lower bound (the pacer may be
// late, never early). No test asserts how fast anything is.

using Clock = RealtimePacer::Clock;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

TEST(RealtimePacerTest, NeverReturnsBeforeTheWallClockHasCaughtUp) {
  const Clock::time_point before_start = Clock::now();
  RealtimePacer pacer;
  // 0, 2, 4, … 20 ms of simulated time: each call returns no earlier than that much wall time
  // after the pacer started (so no earlier than that after a time taken before it started).
  for (int k = 0; k <= 10; ++k) {
    const Tick sim_t = Tick{2} * k * kTicksPerMillisecond;
    pacer.wait_until_sim_time(sim_t);
    const auto waited = Clock::now() - before_start;
    EXPECT_GE(waited, milliseconds(2 * k)) << "simulated " << 2 * k << " ms";
    EXPECT_GE(Clock::now(), pacer.due(sim_t));
  }
}

TEST(RealtimePacerTest, SubNanosecondTicksRoundUp) {
  RealtimePacer pacer;
  // 1 ps of simulated time is due 1 ns after the start, not at the start: never early.
  EXPECT_EQ(pacer.due(1) - pacer.due(0), nanoseconds(1));
  EXPECT_EQ(pacer.due(1000) - pacer.due(0), nanoseconds(1));
  EXPECT_EQ(pacer.due(1001) - pacer.due(0), nanoseconds(2));
  EXPECT_EQ(pacer.due(kTicksPerSecond) - pacer.due(0), std::chrono::seconds(1));
}

TEST(RealtimePacerTest, SimulatedTimeIsCountedFromTheStartTick) {
  const Tick start = 5 * kTicksPerSecond;  // e.g. a run resumed at t = 5 s
  const Clock::time_point before_start = Clock::now();
  RealtimePacer pacer(start);
  // Ticks at or before the start are due at once (no sleep of five seconds).
  EXPECT_EQ(pacer.due(0), pacer.due(start));
  pacer.wait_until_sim_time(start + 10 * kTicksPerMillisecond);
  EXPECT_GE(Clock::now() - before_start, milliseconds(10));
}

TEST(RealtimePacerTest, ReportsHowFarBehindARunIs) {
  RealtimePacer pacer;
  EXPECT_EQ(pacer.behind(), nanoseconds(0));
  // A slice that took 30 ms of wall time for 1 ms of simulated time: at least 29 ms behind.
  std::this_thread::sleep_for(milliseconds(30));
  pacer.wait_until_sim_time(kTicksPerMillisecond);
  EXPECT_GE(pacer.behind(), milliseconds(29));
  EXPECT_GE(pacer.max_behind(), pacer.behind());
  // A behind run is not slowed further: the call did not sleep.
  EXPECT_EQ(pacer.slept(), nanoseconds(0));
  // Ahead again (simulated time 50 ms past the wall clock's reading): the pacer waits for the
  // wall clock; a call that slept reports the run on time, and the worst lag is remembered.
  const nanoseconds worst = pacer.max_behind();
  const nanoseconds slept_before = pacer.slept();
  const Tick ahead = std::chrono::duration_cast<nanoseconds>(Clock::now() - pacer.due(0)).count() *
                         kTicksPerNanosecond +
                     50 * kTicksPerMillisecond;
  pacer.wait_until_sim_time(ahead);
  EXPECT_GE(Clock::now(), pacer.due(ahead));
  if (pacer.slept() > slept_before) {
    EXPECT_EQ(pacer.behind(), nanoseconds(0));
  }
  EXPECT_GE(pacer.max_behind(), worst);
}

// The simulated time a Dynamixel client would have seen as timeouts: slices that ended more than
// 34 ms behind the wall clock. Lower bounds only (the machine may be slower still).
TEST(RealtimePacerTest, CountsTheTimeSpentBeyondAClientsTimeout) {
  RealtimePacer pacer;
  // Keeping up: 5 slices of 1 ms, each waited for.
  for (int k = 1; k <= 5; ++k)
    pacer.wait_until_sim_time(k * kTicksPerMillisecond);
  EXPECT_EQ(pacer.time_beyond_client_timeout(), 0);
  // A stall of 60 ms, then 3 slices of 1 ms that end more than 34 ms behind (about 59, 58, 57
  // ms: each returns at once, so the stall is not made up by the next 3 ms).
  std::this_thread::sleep_for(milliseconds(60));
  for (int k = 6; k <= 8; ++k)
    pacer.wait_until_sim_time(k * kTicksPerMillisecond);
  EXPECT_EQ(pacer.time_beyond_client_timeout(), 3 * kTicksPerMillisecond);
  EXPECT_GE(pacer.max_behind(), milliseconds(54));
  EXPECT_LT(pacer.real_time_factor(8 * kTicksPerMillisecond), 0.2);  // 8 ms in at least 65 ms
}

}  // namespace
}  // namespace bunnysim
