// A processor card of the card cage: it runs the tasks (controllers) the scene assigns to it,
// one job at a time. A job's compute time is its Work priced by the card's cost table
// (sim/cpu/cost_table.h); its result callback runs as the card's event, in Phase::kCpu, at
// start + compute time. Work that arrives while the card is busy waits in a bounded FIFO queue
// or is dropped, as the task's or the card's BusyPolicy says, and is counted either way.
//
// Inputs:  submit(task, work, on_done) from the controllers, at any phase.
// Outputs: on_done(CompletedJob) at the finishing tick, in Phase::kCpu; statistics.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/core/component.h"
#include "sim/core/error.h"
#include "sim/core/event.h"
#include "sim/cpu/cost_table.h"
#include "sim/cpu/processor_kind.h"
#include "sim/cpu/work.h"

namespace bunnysim {

/// What a card does with work that arrives while it is running a job.
enum class BusyPolicy : std::uint8_t {
  kQueue,  ///< wait in the FIFO queue; dropped only when the queue is full
  kDrop,   ///< dropped
};

/// The scene-file name: "queue" or "drop".
std::string_view busy_policy_name(BusyPolicy policy);
/// The policy called `name`; throws SimError with `context` naming the expected values.
BusyPolicy busy_policy_from_name(std::string_view name, const ErrorContext& context = {});

/// A card as the scene describes it.
struct ProcessorCardConfig {
  std::string name = "cpu";  ///< the card's component name
  ProcessorKind kind = ProcessorKind::kOmap3530;
  int queue_depth = 4;                          ///< jobs that may wait behind the running one
  BusyPolicy busy_policy = BusyPolicy::kQueue;  ///< for tasks that do not set their own
};

/// A task (controller) assigned to a card.
struct TaskConfig {
  std::string name;
  std::optional<BusyPolicy> busy_policy;  ///< overrides the card's when set
};

/// Index of a task on its card, from ProcessorCard::add_task().
using TaskId = int;

/// A finished job, handed to its result callback.
struct CompletedJob {
  TaskId task = 0;
  std::int64_t sequence = 0;  ///< submission number on the card, from 0
  Tick submitted_at = 0;
  Tick started_at = 0;
  Tick finished_at = 0;  ///< = started_at + compute time = now
};

/// What happened to a submission.
enum class SubmitOutcome : std::uint8_t { kStarted, kQueued, kDropped };

/// Counters of a card or of one task on it.
struct ProcessorStats {
  std::int64_t submitted = 0;
  std::int64_t started = 0;
  std::int64_t completed = 0;           ///< jobs run to the end (results published)
  std::int64_t queued = 0;              ///< submissions that had to wait in the queue
  std::int64_t dropped = 0;             ///< submissions dropped (busy and kDrop, or queue full)
  std::int64_t dropped_queue_full = 0;  ///< of `dropped`: kQueue with the queue full
  std::int64_t max_queue_depth = 0;     ///< most jobs waiting at once (of this task, for a task)
  Tick busy_ticks = 0;                  ///< compute time of completed jobs
  Tick wait_ticks = 0;                  ///< time jobs spent queued, summed over started jobs
};

class ProcessorCard : public Component {
 public:
  using ResultCallback = std::function<void(const CompletedJob&)>;

  /// A card of `config.kind` with that kind's cost table. The component is called `name`
  /// (config.name is replaced by it). Throws SimError when queue_depth < 0.
  ProcessorCard(Simulator& sim, std::string name, const ProcessorCardConfig& config);
  /// A card with its own cost table (what-if studies, tests).
  ProcessorCard(Simulator& sim, std::string name, ProcessorCardConfig config,
                const CostTable& table);

  /// Assigns a task to the card; throws SimError on an empty or duplicate name.
  TaskId add_task(TaskConfig task);
  /// The task called `name`; throws SimError naming the card's tasks when there is none.
  [[nodiscard]] TaskId find_task(std::string_view name) const;
  [[nodiscard]] int task_count() const { return static_cast<int>(tasks_.size()); }
  [[nodiscard]] const TaskConfig& task(TaskId id) const;

  /// Submits one run of `task` doing `work`. It starts now if the card is idle, else it is
  /// queued or dropped by the task's policy. `on_done` runs when it has finished.
  SubmitOutcome submit(TaskId task, const Work& work, ResultCallback on_done);

  /// The compute time of `work` on this card.
  [[nodiscard]] Tick compute_ticks(const Work& work) const;

  [[nodiscard]] const ProcessorCardConfig& config() const { return config_; }
  [[nodiscard]] const CostTable& table() const { return table_; }
  [[nodiscard]] bool busy() const { return running_.has_value(); }
  [[nodiscard]] int queue_size() const { return static_cast<int>(queue_count_); }

  /// Card counters; busy_ticks counts completed jobs only (see busy_ticks()).
  [[nodiscard]] const ProcessorStats& stats() const { return stats_; }
  [[nodiscard]] const ProcessorStats& task_stats(TaskId task) const;
  /// Busy time up to now, including the elapsed part of the running job.
  [[nodiscard]] Tick busy_ticks() const;
  /// busy_ticks() over the time since the card was built (0 before any time has passed).
  [[nodiscard]] double utilisation() const;

 private:
  struct Job {
    TaskId task = 0;
    std::int64_t sequence = 0;
    Tick submitted_at = 0;
    Tick started_at = 0;
    Tick compute = 0;
    ResultCallback on_done;
  };

  void check_task(TaskId task) const;
  void start(Job job);
  void finish();

  ProcessorCardConfig config_;
  CostTable table_;
  Tick built_at_;
  std::vector<TaskConfig> tasks_;
  std::vector<ProcessorStats> task_stats_;
  std::vector<std::int64_t> task_queued_now_;  // jobs of each task waiting now
  std::optional<Job> running_;
  // The FIFO queue: a ring of queue_depth slots, allocated once.
  std::vector<Job> queue_;
  std::size_t queue_head_ = 0;
  std::size_t queue_count_ = 0;
  std::int64_t next_sequence_ = 0;
  ProcessorStats stats_;
  Event done_;
};

}  // namespace bunnysim
