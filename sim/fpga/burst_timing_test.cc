// serve_burst() against an item-by-item simulation of the same queue (the recurrence in
// burst_timing.h, every arrival rounded to its clock edge): the closed form must give the same
// last start to within one cycle and the same largest occupancy.
#include "sim/fpga/burst_timing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace bunnysim {
namespace {

struct Brute {
  Tick first_start = 0;
  Tick last_start = 0;
  std::int64_t max_occupancy = 0;
};

Brute simulate(const UniformBurst& in, const ClockDomain& clock, const StageTiming& timing,
               Tick ready) {
  const Tick sync = clock.cycles_to_ticks(timing.sync);
  const Tick step = clock.cycles_to_ticks(timing.interval);
  std::vector<Tick> start(static_cast<std::size_t>(in.count));
  for (std::int64_t j = 0; j < in.count; ++j) {
    const Tick visible = clock.first_edge_at_or_after(in.at(j) + sync);
    const Tick earliest = j == 0 ? clock.first_edge_at_or_after(ready)
                                 : start[static_cast<std::size_t>(j - 1)] + step;
    start[static_cast<std::size_t>(j)] = std::max(visible, earliest);
  }
  Brute b;
  b.first_start = start.front();
  b.last_start = start.back();
  for (std::int64_t m = 0; m < in.count; ++m) {
    const Tick t = in.at(m);
    std::int64_t held = 0;
    for (std::int64_t j = 0; j <= m; ++j)
      held += start[static_cast<std::size_t>(j)] > t ? 1 : 0;
    b.max_occupancy = std::max(b.max_occupancy, held);
  }
  return b;
}

TEST(BurstTiming, CameraLineIntoA200MHzCoreHoldsOneWordAtATime) {
  // 640 16-bit words of an OV7670 line, one every 2 PCLK (83'333 ps at 24 MHz), into a 200 MHz
  // core behind a 2-flop synchroniser, read one a cycle: the reader waits on the writer.
  const ClockDomain core("core", 5'000);
  const auto line = UniformBurst::spaced(1'000'000, 83'333, 640);
  const BurstService s = serve_burst(line, core, {Cycles(2), Cycles(1), Cycles(3)}, 0, 16);
  EXPECT_EQ(s.max_occupancy, 1);
  EXPECT_EQ(s.overflowed, 0);
  EXPECT_EQ(s.last_start, core.first_edge_at_or_after(line.last + 10'000));
  EXPECT_EQ(s.last_out, s.last_start + 15'000);
}

TEST(BurstTiming, SlowReaderFillsTheFifoAndOverflowIsCounted) {
  // A reader at 10 MHz one word a cycle (100 ns) behind a writer at 83.3 ns: the backlog grows
  // by 1 − 83.333/100 words per word, 106 words over 640.
  const ClockDomain slow("slow", 100'000);
  const auto line = UniformBurst::spaced(0, 83'333, 640);
  const BurstService s = serve_burst(line, slow, {Cycles(2), Cycles(1), Cycles(0)}, 0, 16);
  const Brute b = simulate(line, slow, {Cycles(2), Cycles(1), Cycles(0)}, 0);
  EXPECT_EQ(s.max_occupancy, b.max_occupancy);
  EXPECT_NEAR(static_cast<double>(s.max_occupancy), 640 * (1 - 83.333 / 100.0), 3.0);
  EXPECT_EQ(s.overflowed, s.max_occupancy - 16);
}

TEST(BurstTiming, ClosedFormMatchesItemByItemSimulation) {
  std::mt19937_64 rng(20261212);
  std::uniform_int_distribution<Tick> period(1'000, 20'000);
  std::uniform_int_distribution<Tick> spacing(0, 60'000);
  std::uniform_int_distribution<std::int64_t> count(1, 300);
  std::uniform_int_distribution<int> cycles(0, 4);
  std::uniform_int_distribution<Tick> ready_offset(-200'000, 2'000'000);
  for (int trial = 0; trial < 2'000; ++trial) {
    const ClockDomain clock("c", period(rng), period(rng) / 3);
    const std::int64_t n = count(rng);
    const Tick first = 1'000'000 + period(rng);
    const UniformBurst in{first, first + spacing(rng) * (n - 1) + spacing(rng) % 997, n};
    const StageTiming timing{Cycles(cycles(rng)), Cycles(1 + cycles(rng)), Cycles(cycles(rng))};
    const Tick ready = in.first + ready_offset(rng);
    const BurstService s = serve_burst(in, clock, timing, ready, 1'000'000);
    const Brute b = simulate(in, clock, timing, ready);
    ASSERT_EQ(s.first_start, b.first_start) << "trial " << trial;
    ASSERT_LE(b.last_start - s.last_start, clock.period()) << "trial " << trial;
    ASSERT_GE(b.last_start, s.last_start) << "trial " << trial;
    ASSERT_LE(std::abs(s.max_occupancy - b.max_occupancy), 1) << "trial " << trial;
    ASSERT_EQ(s.ready, s.last_start + clock.cycles_to_ticks(timing.interval));
  }
}

TEST(BurstTiming, RejectsEmptyBurstsAndZeroIntervals) {
  const ClockDomain core("core", 5'000);
  EXPECT_THROW(serve_burst({0, 1, 0}, core, {}, 0, 1), std::invalid_argument);
  EXPECT_THROW(serve_burst({5, 1, 3}, core, {}, 0, 1), std::invalid_argument);
  EXPECT_THROW(serve_burst({0, 100, 5}, core, {Cycles(0), Cycles(0), Cycles(0)}, 0, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace bunnysim
