#include "controllers/tracking/servo_follower.h"

#include <algorithm>
#include <cmath>

namespace bunnysim {

void ServoFollower::move_to(Tick t) {
  if (t <= time_) return;
  const double step = slew_ * seconds_from_ticks(t - time_);
  angle_ += std::clamp(target_ - angle_, -step, step);
  time_ = t;
}

double ServoFollower::angle_at(Tick t) {
  while (!pending_.empty() && pending_.front().effective <= t) {
    move_to(pending_.front().effective);
    target_ = pending_.front().target;
    pending_.pop_front();
  }
  move_to(t);
  return angle_;
}

}  // namespace bunnysim
