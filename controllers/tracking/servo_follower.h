// What the robot's software expects its eye servo to be doing: the Titch44 turns towards each
// accepted pulse at its slew rate (60°/s, the paper) from the PWM frame start that latches it.
// The ball tracker asks where the eye was when a frame was captured, to know where the ball was
// rather than where the eye was told to go (a prediction, as a Smith predictor would make).
#pragma once

#include <deque>

#include "sim/core/time.h"

namespace bunnysim {

class ServoFollower {
 public:
  ServoFollower(double angle_rad, double slew_rad_s)
      : angle_(angle_rad), target_(angle_rad), slew_(slew_rad_s) {}

  /// The servo is told to go to `target_rad` from `effective` on (ticks never decrease).
  void command(Tick effective, double target_rad) { pending_.push_back({effective, target_rad}); }
  /// The expected angle at `t` (t never decreases between calls).
  double angle_at(Tick t);

 private:
  struct Command {
    Tick effective;
    double target;
  };
  void move_to(Tick t);

  double angle_;
  double target_;
  double slew_;
  Tick time_ = 0;
  std::deque<Command> pending_;
};

}  // namespace bunnysim
