#include "sim/cpu/processor_card.h"

#include <algorithm>
#include <utility>

#include "sim/core/simulator.h"

namespace bunnysim {

std::string_view busy_policy_name(BusyPolicy policy) {
  switch (policy) {
    case BusyPolicy::kQueue:
      return "queue";
    case BusyPolicy::kDrop:
      return "drop";
  }
  return "unknown";
}

BusyPolicy busy_policy_from_name(std::string_view name, const ErrorContext& context) {
  if (name == "queue") return BusyPolicy::kQueue;
  if (name == "drop") return BusyPolicy::kDrop;
  throw SimError("unknown busy policy '" + std::string(name) + "'; expected one of: queue, drop",
                 context);
}

ProcessorCard::ProcessorCard(Simulator& sim, std::string name, const ProcessorCardConfig& config)
    : ProcessorCard(sim, std::move(name), config, cost_table(config.kind)) {}

ProcessorCard::ProcessorCard(Simulator& sim, std::string name, ProcessorCardConfig config,
                             const CostTable& table)
    : Component(sim, std::move(name)),
      config_(std::move(config)),
      table_(table),
      built_at_(sim.now()),
      done_(*this, this->name() + ".done", Phase::kCpu, [this] { finish(); }) {
  config_.name = this->name();
  if (config_.queue_depth < 0) {
    fail("queue_depth must be >= 0, got " + std::to_string(config_.queue_depth));
  }
  queue_.resize(static_cast<std::size_t>(config_.queue_depth));
}

TaskId ProcessorCard::add_task(TaskConfig task) {
  if (task.name.empty()) fail("a task needs a name");
  for (const TaskConfig& existing : tasks_) {
    if (existing.name == task.name) fail("task '" + task.name + "' is already on this card");
  }
  tasks_.push_back(std::move(task));
  task_stats_.emplace_back();
  task_queued_now_.push_back(0);
  return static_cast<TaskId>(tasks_.size() - 1);
}

TaskId ProcessorCard::find_task(std::string_view name) const {
  std::string names;
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    if (tasks_[i].name == name) return static_cast<TaskId>(i);
    names += (names.empty() ? "" : ", ") + tasks_[i].name;
  }
  fail("no task '" + std::string(name) +
       "' on this card; its tasks are: " + (names.empty() ? "(none)" : names));
}

const TaskConfig& ProcessorCard::task(TaskId id) const {
  check_task(id);
  return tasks_[static_cast<std::size_t>(id)];
}

const ProcessorStats& ProcessorCard::task_stats(TaskId task) const {
  check_task(task);
  return task_stats_[static_cast<std::size_t>(task)];
}

void ProcessorCard::check_task(TaskId task) const {
  if (task < 0 || task >= task_count()) {
    fail("task id " + std::to_string(task) + " is not a task of this card");
  }
}

Tick ProcessorCard::compute_ticks(const Work& work) const {
  return bunnysim::compute_ticks(table_, work);
}

SubmitOutcome ProcessorCard::submit(TaskId task, const Work& work, ResultCallback on_done) {
  check_task(task);
  const auto index = static_cast<std::size_t>(task);
  ProcessorStats& mine = task_stats_[index];
  Job job{task, next_sequence_++, now(), 0, compute_ticks(work), std::move(on_done)};
  ++stats_.submitted;
  ++mine.submitted;

  // Idle: run it now.
  if (!busy()) {
    start(std::move(job));
    return SubmitOutcome::kStarted;
  }
  // Busy: queue or drop, as the task (or else the card) says.
  const BusyPolicy policy = tasks_[index].busy_policy.value_or(config_.busy_policy);
  const bool room = queue_count_ < queue_.size();
  if (policy == BusyPolicy::kDrop || !room) {
    ++stats_.dropped;
    ++mine.dropped;
    if (policy == BusyPolicy::kQueue) {
      ++stats_.dropped_queue_full;
      ++mine.dropped_queue_full;
    }
    return SubmitOutcome::kDropped;
  }
  queue_[(queue_head_ + queue_count_) % queue_.size()] = std::move(job);
  ++queue_count_;
  ++task_queued_now_[index];
  ++stats_.queued;
  ++mine.queued;
  stats_.max_queue_depth = std::max(stats_.max_queue_depth, std::int64_t(queue_count_));
  mine.max_queue_depth = std::max(mine.max_queue_depth, task_queued_now_[index]);
  return SubmitOutcome::kQueued;
}

void ProcessorCard::start(Job job) {
  job.started_at = now();
  const Tick wait = job.started_at - job.submitted_at;
  ProcessorStats& mine = task_stats_[static_cast<std::size_t>(job.task)];
  ++stats_.started;
  ++mine.started;
  stats_.wait_ticks += wait;
  mine.wait_ticks += wait;
  const Tick finish_at = job.started_at + job.compute;
  running_ = std::move(job);
  done_.schedule(finish_at);
}

void ProcessorCard::finish() {
  Job job = std::move(*running_);
  running_.reset();
  ProcessorStats& mine = task_stats_[static_cast<std::size_t>(job.task)];
  ++stats_.completed;
  ++mine.completed;
  stats_.busy_ticks += job.compute;
  mine.busy_ticks += job.compute;

  // The next queued job starts at this tick, before the result is published, so that work the
  // callback submits queues behind it (FIFO).
  if (queue_count_ > 0) {
    Job next = std::move(queue_[queue_head_]);
    queue_[queue_head_] = Job{};
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_count_;
    --task_queued_now_[static_cast<std::size_t>(next.task)];
    start(std::move(next));
  }

  const CompletedJob done{job.task, job.sequence, job.submitted_at, job.started_at, now()};
  if (job.on_done) job.on_done(done);
}

Tick ProcessorCard::busy_ticks() const {
  return stats_.busy_ticks + (running_ ? now() - running_->started_at : 0);
}

double ProcessorCard::utilisation() const {
  const Tick elapsed = now() - built_at_;
  if (elapsed <= 0) return 0.0;
  return static_cast<double>(busy_ticks()) / static_cast<double>(elapsed);
}

}  // namespace bunnysim
