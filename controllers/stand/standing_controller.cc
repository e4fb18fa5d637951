#include "controllers/stand/standing_controller.h"

namespace bunnysim {

StandingController::StandingController(Simulator& sim, std::string name, BusMaster& master,
                                       StandingControllerConfig config)
    : Component(sim, std::move(name)),
      master_(master),
      config_(std::move(config)),
      torque_on_(config_.goal_positions.size(), 1),
      tick_(*this, this->name() + ".tick", Phase::kControl,
            ClockDomain::from_frequency("stand_control", config_.rate_hz),
            [this](std::int64_t edge) { tick(edge); }) {
  for (std::size_t i = 0; i < config_.goal_positions.size(); ++i) {
    enable_entries_.push_back({config_.goal_positions[i].id, {&torque_on_[i], 1}});
  }
  tick_.start();
}

void StandingController::set_goal(std::uint8_t id, std::uint16_t position) {
  for (DxlIdValue& goal : config_.goal_positions) {
    if (goal.id == id) {
      goal.value = position;
      return;
    }
  }
  fail("set_goal: servo ID " + std::to_string(id) + " is not in the held pose");
}

std::optional<std::uint16_t> StandingController::goal(std::uint8_t id) const {
  for (const DxlIdValue& g : config_.goal_positions) {
    if (g.id == id) return g.value;
  }
  return std::nullopt;
}

void StandingController::tick(std::int64_t edge) {
  if (config_.goal_positions.empty()) return;
  // Goals first, so that torque comes on with the pose already set (no jump to a stale goal).
  master_.sync_write_u16(30, config_.goal_positions);
  ++packets_sent_;
  if (edge == 0) {
    master_.sync_write(24, 1, enable_entries_);
    ++packets_sent_;
  }
}

}  // namespace bunnysim
