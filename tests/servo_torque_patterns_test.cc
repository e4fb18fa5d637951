// Whatever a bus client does with the servos' torque, physics must not diverge: the first thing a
// new Dynamixel user tries (one servo torqued, the rest limp), and long random sequences of
// torque-enable subsets, goals, speeds and torque limits, standing and lying on the floor, with
// the falls they cause (docs/physics.md, "Falls and impacts").
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "sim/bus/bus_master.h"
#include "sim/bus/bus_test_util.h"
#include "sim/core/error.h"
#include "sim/record/trajectory_recorder.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_loader.h"

namespace bunnysim {
namespace {

// AX-12 control table (e-manual): Torque Enable 24, Goal Position 30, Moving Speed 32, Torque
// Limit 34.
constexpr std::uint8_t kTorqueEnable = 24;
constexpr std::uint8_t kGoalPosition = 30;
constexpr std::uint8_t kMovingSpeed = 32;
constexpr std::uint8_t kTorqueLimit = 34;
constexpr int kServoCount = 20;  // IDs 1–20 (docs/dynamixel.md)

/// stand.yaml with no scene controller: the test's own bus master is the client.
std::unique_ptr<BuiltScene> client_scene(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), "robot.controller=none");
  return build_scene(load_scene("scenes/stand.yaml", overrides));
}

// The sequence of the first user of --dxl-pty: torque on for the neck yaw (ID 19) and a goal
// for it, every other servo left limp. Before the exact-solver fallback it diverged in 6 of 6
// seeds at 0.5 ms steps within 1.2 s (goal 700); here every seed, at both step lengths, falls
// and comes to rest without diverging, and the fall went through the fallback.
class OneServoTorqued : public ::testing::TestWithParam<const char*> {};

TEST_P(OneServoTorqued, TheRobotFallsWithoutDiverging) {
  for (const int seed : {1, 2, 3, 4, 5, 6}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto built = client_scene({"duration_s=5", "seed=" + std::to_string(seed), GetParam()});
    auto& client = built->sim->add<BusMaster>("client", *built->bus);
    auto& script = built->sim->add<test::Script>("script");
    auto& watch = built->sim->add<TrajectoryRecorder>("recorder", *built->physics, nullptr,
                                                      TrajectoryRates{});
    script.at(ticks_from_seconds(0.05), [&client] {
      const std::array<std::uint8_t, 1> on{1};
      client.write(19, kTorqueEnable, on);
      const std::array<std::uint8_t, 2> goal{700 & 0xFF, 700 >> 8};
      client.write(19, kGoalPosition, goal);
    });
    EXPECT_NO_THROW(built->sim->run_until(built->scene.duration));
    EXPECT_TRUE(watch.fell());
    EXPECT_GT(built->physics->exact_steps(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(StepLengths, OneServoTorqued,
                         ::testing::Values("physics.step_ms=1", "physics.step_ms=0.5"));

/// A client that, at random moments 0.2–3 s apart, turns the torque of a random subset on or
/// off, sends random goals to random servos, changes speeds and torque limits, or lets the whole
/// robot go. Its random numbers are its own (seeded by the test), not the simulation's.
class RandomClient {
 public:
  RandomClient(BuiltScene& built, std::uint64_t seed)
      : client_(built.sim->add<BusMaster>("random_client", *built.bus)),
        script_(built.sim->add<test::Script>("random_script")),
        rng_(seed) {}

  /// Schedules actions until `end`.
  void plan(Tick end) {
    std::uniform_real_distribution<double> gap_s(0.2, 3.0);
    for (Tick t = ticks_from_seconds(0.05); t < end; t += ticks_from_seconds(gap_s(rng_))) {
      script_.at(t, [this] { act(); });
    }
  }
  [[nodiscard]] int actions() const { return actions_; }

 private:
  void act() {
    ++actions_;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double choice = unit(rng_);
    if (choice < 0.35) {
      write_bytes(kTorqueEnable, subset(unit(rng_)), [](std::mt19937_64&) { return 1; });
    } else if (choice < 0.45) {
      write_bytes(kTorqueEnable, subset(1.0), [](std::mt19937_64&) { return 0; });  // let go
    } else if (choice < 0.8) {
      std::uniform_int_distribution<int> position(0, 1023);
      write_u16(kGoalPosition, subset(unit(rng_)),
                [&position](std::mt19937_64& rng) { return position(rng); });
    } else if (choice < 0.9) {
      std::uniform_int_distribution<int> speed(0, 1023);
      write_u16(kMovingSpeed, subset(unit(rng_)),
                [&speed](std::mt19937_64& rng) { return speed(rng); });
    } else {
      std::uniform_int_distribution<int> limit(0, 1023);
      write_u16(kTorqueLimit, subset(unit(rng_)),
                [&limit](std::mt19937_64& rng) { return limit(rng); });
    }
  }

  /// IDs 1–20, each kept with probability p.
  std::vector<std::uint8_t> subset(double p) {
    std::bernoulli_distribution keep(p);
    std::vector<std::uint8_t> ids;
    for (int id = 1; id <= kServoCount; ++id) {
      if (keep(rng_)) ids.push_back(static_cast<std::uint8_t>(id));
    }
    return ids;
  }

  template <typename Value>
  void write_bytes(std::uint8_t address, const std::vector<std::uint8_t>& ids, Value value) {
    for (const std::uint8_t id : ids) {
      const std::array<std::uint8_t, 1> data{static_cast<std::uint8_t>(value(rng_))};
      client_.write(id, address, data);
    }
  }

  template <typename Value>
  void write_u16(std::uint8_t address, const std::vector<std::uint8_t>& ids, Value value) {
    std::vector<DxlIdValue> entries;
    for (const std::uint8_t id : ids) {
      entries.push_back({id, static_cast<std::uint16_t>(value(rng_))});
    }
    if (!entries.empty()) client_.sync_write_u16(address, entries);
  }

  BusMaster& client_;
  test::Script& script_;
  std::mt19937_64 rng_;
  int actions_ = 0;
};

struct Sequence {
  std::uint64_t seed;
  bool lying;  ///< starts lying on its back instead of standing
};
void PrintTo(const Sequence& sequence, std::ostream* out) {
  *out << "seed " << sequence.seed << (sequence.lying ? ", lying" : ", standing");
}

class RandomTorquePatterns : public ::testing::TestWithParam<Sequence> {};

// 60 simulated seconds of a random client: no divergence, every step taken.
TEST_P(RandomTorquePatterns, SixtySecondsNeverDiverge) {
  const Sequence sequence = GetParam();
  std::vector<std::string> overrides = {"duration_s=60", "seed=" + std::to_string(sequence.seed)};
  if (sequence.lying) {
    overrides.insert(overrides.end(), {"robot.pose.pitch_deg=-90", "robot.pose.z_m=0.12"});
  }
  auto built = client_scene(overrides);
  RandomClient client(*built, sequence.seed);
  client.plan(built->scene.duration);
  EXPECT_NO_THROW(built->sim->run_until(built->scene.duration));
  EXPECT_EQ(built->physics->steps_taken(), 60000);
  EXPECT_GT(client.actions(), 20);
  std::printf("[ measured ] seed %llu%s: %d client actions, %lld exact steps of 60000\n",
              static_cast<unsigned long long>(sequence.seed), sequence.lying ? " (lying)" : "",
              client.actions(), static_cast<long long>(built->physics->exact_steps()));
}

INSTANTIATE_TEST_SUITE_P(Sequences, RandomTorquePatterns,
                         ::testing::Values(Sequence{1, false}, Sequence{2, false},
                                           Sequence{3, false}, Sequence{4, false},
                                           Sequence{5, false}, Sequence{6, false},
                                           Sequence{7, true}, Sequence{8, true}, Sequence{9, true},
                                           Sequence{10, true}, Sequence{11, true},
                                           Sequence{12, true}),
                         [](const ::testing::TestParamInfo<Sequence>& param_info) {
                           return "seed" + std::to_string(param_info.param.seed) +
                                  (param_info.param.lying ? "_lying" : "");
                         });

}  // namespace
}  // namespace bunnysim
