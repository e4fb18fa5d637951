// The processor card: publication tick, phase, queueing and dropping, statistics, determinism.
#include "sim/cpu/processor_card.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/core/simulator.h"
#include "sim/cpu/cost_tables.h"
#include "sim/cpu/slam_work.h"

namespace bunnysim {
namespace {

// A component whose events record their names, to see the order of phases at one tick.
class Probe : public Component {
 public:
  Probe(Simulator& sim, std::string name, std::vector<std::string>& log)
      : Component(sim, std::move(name)),
        fpga_(*this, "fpga", Phase::kFpga, [&log] { log.push_back("fpga"); }),
        control_(*this, "control", Phase::kControl, [&log] { log.push_back("control"); }) {}
  void at(Tick t) {
    fpga_.schedule(t);
    control_.schedule(t);
  }

 private:
  Event fpga_;
  Event control_;
};

// A cost table where one call is exactly 1 µs, for readable queue tests.
constexpr CostTable kMicrosecondCalls{"test", {0, 0, 0, 0, 1'000'000'000}};

Work calls(std::int64_t n) {
  Work w;
  w.add(WorkKind::kCall, n);
  return w;
}

// Required by the issue: a task of known cost on an OMAP3530 card publishes at exactly the tick
// computed by hand from the OMAP3530 table (sim/cpu/cost_tables.cc):
//   1000 pixel ops × 9'260'299 fs   =  9'260'299'000 fs
//     10 calls     × 4'802'600'000 fs = 48'026'000'000 fs
//      3 flops     × 15'634'700 fs  =     46'904'100 fs
//   total 57'333'203'100 fs = 57'333'203.1 ps, rounded up: 57'333'204 ps.
TEST(ProcessorCard, KnownCostOnOmap3530PublishesAtTheComputedTick) {
  Simulator sim(1);
  std::vector<std::string> log;
  auto& card = sim.add<ProcessorCard>("beagle", ProcessorCardConfig{});
  auto& probe = sim.add<Probe>("probe", log);
  const TaskId slam = card.add_task({"slam", {}});
  ASSERT_EQ(card.config().kind, ProcessorKind::kOmap3530);

  Work work;
  work.add(WorkKind::kPixelOp, 1000).add(WorkKind::kCall, 10).add(WorkKind::kMatrixFlop, 3);
  constexpr Tick kSubmitAt = kTicksPerMillisecond;
  constexpr Tick kExpected = kSubmitAt + 57'333'204;
  EXPECT_EQ(card.compute_ticks(work), 57'333'204);

  sim.run_until(kSubmitAt);
  Tick published_at = -1;
  CompletedJob job;
  EXPECT_EQ(card.submit(slam, work,
                        [&](const CompletedJob& done) {
                          published_at = sim.now();
                          job = done;
                          log.push_back("cpu");
                        }),
            SubmitOutcome::kStarted);
  probe.at(kExpected);

  sim.run_until(kExpected - 1);
  EXPECT_EQ(published_at, -1) << "published early";
  sim.run_until(kExpected);
  EXPECT_EQ(published_at, kExpected);
  EXPECT_EQ(job.submitted_at, kSubmitAt);
  EXPECT_EQ(job.started_at, kSubmitAt);
  EXPECT_EQ(job.finished_at, kExpected);
  // Phase order at the tick: fpga, then the card's completion (cpu), then control.
  EXPECT_EQ(log, (std::vector<std::string>{"fpga", "cpu", "control"}));
  EXPECT_EQ(card.stats().completed, 1);
  EXPECT_EQ(card.stats().busy_ticks, 57'333'204);
}

TEST(ProcessorCard, QueuesFifoUpToTheDepthThenDrops) {
  Simulator sim(1);
  ProcessorCardConfig config;
  config.queue_depth = 2;
  config.busy_policy = BusyPolicy::kQueue;
  auto& card = sim.add<ProcessorCard>("card", config, kMicrosecondCalls);
  const TaskId task = card.add_task({"t", {}});
  std::vector<std::pair<std::int64_t, Tick>> done;  // (sequence, finish tick)
  const auto record = [&](const CompletedJob& j) { done.emplace_back(j.sequence, sim.now()); };

  EXPECT_EQ(card.submit(task, calls(10), record), SubmitOutcome::kStarted);
  EXPECT_EQ(card.submit(task, calls(20), record), SubmitOutcome::kQueued);
  EXPECT_EQ(card.submit(task, calls(30), record), SubmitOutcome::kQueued);
  EXPECT_EQ(card.submit(task, calls(40), record), SubmitOutcome::kDropped);
  EXPECT_EQ(card.queue_size(), 2);
  sim.run_until(100 * kTicksPerMicrosecond);

  const Tick us = kTicksPerMicrosecond;
  const std::vector<std::pair<std::int64_t, Tick>> expected = {
      {0, 10 * us}, {1, 30 * us}, {2, 60 * us}};
  EXPECT_EQ(done, expected);
  const ProcessorStats& s = card.stats();
  EXPECT_EQ(s.submitted, 4);
  EXPECT_EQ(s.started, 3);
  EXPECT_EQ(s.completed, 3);
  EXPECT_EQ(s.queued, 2);
  EXPECT_EQ(s.dropped, 1);
  EXPECT_EQ(s.dropped_queue_full, 1);
  EXPECT_EQ(s.max_queue_depth, 2);
  EXPECT_EQ(s.busy_ticks, 60 * us);
  EXPECT_EQ(s.wait_ticks, 10 * us + 30 * us);  // job 1 waited 10 µs, job 2 30 µs
  EXPECT_EQ(card.task_stats(task).completed, 3);
  EXPECT_DOUBLE_EQ(card.utilisation(), 0.6);  // 60 µs busy of 100 µs
}

TEST(ProcessorCard, DropPolicyDropsWhileBusy) {
  Simulator sim(1);
  ProcessorCardConfig config;
  config.busy_policy = BusyPolicy::kDrop;
  auto& card = sim.add<ProcessorCard>("card", config, kMicrosecondCalls);
  const TaskId task = card.add_task({"t", {}});
  int published = 0;
  const auto count = [&](const CompletedJob&) { ++published; };
  EXPECT_EQ(card.submit(task, calls(10), count), SubmitOutcome::kStarted);
  EXPECT_EQ(card.submit(task, calls(10), count), SubmitOutcome::kDropped);
  EXPECT_EQ(card.submit(task, calls(10), count), SubmitOutcome::kDropped);
  sim.run_until(10 * kTicksPerMicrosecond);
  EXPECT_EQ(published, 1);
  EXPECT_FALSE(card.busy());
  EXPECT_EQ(card.submit(task, calls(10), count), SubmitOutcome::kStarted);  // idle again
  EXPECT_EQ(card.stats().dropped, 2);
  EXPECT_EQ(card.stats().dropped_queue_full, 0);
  EXPECT_EQ(card.stats().queued, 0);
}

TEST(ProcessorCard, TaskPolicyOverridesTheCard) {
  Simulator sim(1);
  auto& card = sim.add<ProcessorCard>("card", ProcessorCardConfig{}, kMicrosecondCalls);
  const TaskId gait = card.add_task({"gait", {}});                 // card policy: queue
  const TaskId slam = card.add_task({"slam", BusyPolicy::kDrop});  // its own: drop
  EXPECT_EQ(card.find_task("slam"), slam);
  EXPECT_EQ(card.submit(gait, calls(5), {}), SubmitOutcome::kStarted);
  EXPECT_EQ(card.submit(slam, calls(5), {}), SubmitOutcome::kDropped);
  EXPECT_EQ(card.submit(gait, calls(5), {}), SubmitOutcome::kQueued);
  EXPECT_EQ(card.task_stats(slam).dropped, 1);
  EXPECT_EQ(card.task_stats(gait).queued, 1);
  EXPECT_EQ(card.task_stats(gait).max_queue_depth, 1);
}

TEST(ProcessorCard, WorkSubmittedByACallbackQueuesBehindWaitingWork) {
  Simulator sim(1);
  auto& card = sim.add<ProcessorCard>("card", ProcessorCardConfig{}, kMicrosecondCalls);
  const TaskId task = card.add_task({"t", {}});
  std::vector<std::string> order;
  card.submit(task, calls(1), [&](const CompletedJob&) {
    order.push_back("first");
    card.submit(task, calls(1), [&](const CompletedJob&) { order.push_back("from callback"); });
  });
  card.submit(task, calls(1), [&](const CompletedJob&) { order.push_back("queued"); });
  sim.run_until(kTicksPerMillisecond);
  EXPECT_EQ(order, (std::vector<std::string>{"first", "queued", "from callback"}));
  EXPECT_EQ(card.stats().busy_ticks, 3 * kTicksPerMicrosecond);
}

TEST(ProcessorCard, BusyTicksIncludeTheRunningJob) {
  Simulator sim(1);
  auto& card = sim.add<ProcessorCard>("card", ProcessorCardConfig{}, kMicrosecondCalls);
  const TaskId task = card.add_task({"t", {}});
  card.submit(task, calls(100), {});
  sim.run_until(40 * kTicksPerMicrosecond);
  EXPECT_EQ(card.busy_ticks(), 40 * kTicksPerMicrosecond);
  EXPECT_EQ(card.stats().busy_ticks, 0);
  EXPECT_DOUBLE_EQ(card.utilisation(), 1.0);
}

TEST(ProcessorCard, RejectsBadConfigurationAndUnknownTasks) {
  Simulator sim(1);
  ProcessorCardConfig bad;
  bad.queue_depth = -1;
  EXPECT_THROW(sim.add<ProcessorCard>("bad", bad), SimError);
  auto& card = sim.add<ProcessorCard>("card", ProcessorCardConfig{});
  card.add_task({"slam", {}});
  EXPECT_THROW(card.add_task({"slam", {}}), SimError);
  EXPECT_THROW(card.add_task({"", {}}), SimError);
  EXPECT_THROW((void)card.find_task("gait"), SimError);
  EXPECT_THROW(card.submit(7, calls(1), {}), SimError);
  EXPECT_EQ(busy_policy_from_name("drop"), BusyPolicy::kDrop);
  try {
    busy_policy_from_name("fifo");
    FAIL() << "no exception";
  } catch (const SimError& e) {
    EXPECT_NE(e.message().find("expected one of: queue, drop"), std::string::npos);
  }
}

// The same submissions give the same ticks in two simulators.
std::vector<Tick> run_scenario() {
  Simulator sim(42);
  ProcessorCardConfig config;
  config.kind = ProcessorKind::kLaptop;  // ≈ 130 ms a frame: some queue, some drop
  config.queue_depth = 1;
  auto& card = sim.add<ProcessorCard>("card", config);
  const TaskId slam = card.add_task({"slam", {}});
  const TaskId gait = card.add_task({"gait", BusyPolicy::kDrop});
  std::vector<Tick> ticks;
  const auto record = [&](const CompletedJob& j) {
    ticks.push_back(j.finished_at);
    ticks.push_back(j.task);
  };
  for (int frame = 0; frame < 20; ++frame) {
    sim.run_until(frame * (60 * kTicksPerMillisecond));
    card.submit(slam,
                slam_frame_work({640, 480, 10 + frame % 11, std::int64_t{63} * 63, frame % 2}),
                record);
    card.submit(gait, calls(frame), record);
  }
  sim.run_until(60 * kTicksPerSecond);
  EXPECT_GT(card.stats().dropped, 0);
  EXPECT_GT(card.stats().queued, 0);
  ticks.push_back(card.stats().dropped);
  ticks.push_back(card.stats().queued);
  return ticks;
}

TEST(ProcessorCard, IsDeterministic) {
  const std::vector<Tick> a = run_scenario();
  const std::vector<Tick> b = run_scenario();
  EXPECT_GE(a.size(), 30U);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace bunnysim
