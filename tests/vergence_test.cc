// The vergence loop in a whole scene (controllers/vergence; paper §II.B): the left (master) eye
// looks straight ahead at a textured card; the right eye starts parallel and is steered from the
// FPGA's vergence results (eq. 1: on a textured card eq. 2 follows brightness, docs/fpga.md)
// until it fixates the same point; the distance from the vergence angle and the eyes' baseline
// is compared with the ground-truth distance from the left camera to the card.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "controllers/vergence/eye_geometry.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_loader.h"

namespace bunnysim {
namespace {

std::vector<std::string> base_overrides() {
  return {
      "robot.joints_deg={neck_pitch: 0}", "robot.initial_joint_noise_deg=0", "cameras.enabled=true",
      "fpga.fidelity=per_frame",          "fpga.vergence.method=normalised", "vor.enabled=false"};
}

struct Trace {
  std::vector<int> dx, dy;
  std::vector<std::int64_t> frame;  // the searched (right) frame
  std::vector<double> distance_m;
  double truth_m = 0.0;
};

/// Runs the loop with the card `distance_m` ahead of the left camera for `seconds`.
Trace run_loop(double distance_m, double seconds) {
  // Where the left camera is and looks once the robot stands (the card is placed on its axis).
  Eigen::Isometry3d X_WC;
  {
    auto probe = build_scene(load_scene("scenes/stand.yaml", base_overrides()));
    probe->sim->run_until(ticks_from_seconds(0.3));
    X_WC = probe->cameras->X_WC(0);
  }
  const Eigen::Vector3d p = X_WC.translation() + distance_m * X_WC.linear().col(2);
  char object[400];
  std::snprintf(object, sizeof object,
                "world.objects=[{name: card, type: box, position_m: [%.4f, %.4f, %.4f], size_m: "
                "[0.01, 0.4, 0.4], collides: false, texture: textures/backdrop.png, "
                "texture_tile_m: 0.2}]",
                p.x(), p.y(), p.z());
  std::vector<std::string> overrides = base_overrides();
  overrides.emplace_back(object);
  overrides.emplace_back("vergence.enabled=true");
  auto built = build_scene(load_scene("scenes/stand.yaml", overrides));
  EXPECT_NE(built->vergence, nullptr);
  Trace trace;
  built->fpga->port(1).add_vergence_sink([&](const VergenceMessage& m) {
    trace.frame.push_back(m.header.frame_index);
    trace.dx.push_back(m.result.dx);
    trace.dy.push_back(m.result.dy);
    trace.distance_m.push_back(built->vergence->distance_m());
  });
  built->sim->run_until(ticks_from_seconds(seconds));
  // Ground truth: the left camera's centre to the card's front face along its axis.
  const Eigen::Isometry3d X_WC_end = built->cameras->X_WC(0);
  trace.truth_m = (p - X_WC_end.translation()).dot(X_WC_end.linear().col(2)) - 0.005;
  return trace;
}

// Converged: every result from some frame on has |dx|, |dy| ≤ 1 px of the 320×240 image (one
// PWM count of the right eye's servo is 1/3° = 1.6 px there, so it cannot be held at 0: it
// dithers between 0 and ±1). Within 30 frames (1 s) of the loop's start at 0.3 s (frame 9), and
// the distance from vergence (the median of the last 15 results) within 5 % of the truth at
// 0.5, 1.0 and 1.5 m.
TEST(VergenceLoop, ConvergesAndGivesTheDistance) {
  constexpr std::int64_t kStartFrame = 9;  // the first frame captured after 0.3 s
  for (const double d : {0.5, 1.0, 1.5}) {
    SCOPED_TRACE("card at " + std::to_string(d) + " m");
    const Trace t = run_loop(d, 2.0);
    ASSERT_GE(t.dx.size(), 50U);
    std::int64_t converged = -1;
    for (std::size_t i = t.dx.size(); i-- > 0;) {
      if (std::abs(t.dx[i]) > 1 || std::abs(t.dy[i]) > 1) break;
      converged = t.frame[i];
    }
    ASSERT_GE(converged, 0) << "the last result is not within 1 px";
    EXPECT_LE(converged - kStartFrame, 30);
    std::vector<double> last(t.distance_m.end() - 15, t.distance_m.end());
    std::nth_element(last.begin(), last.begin() + 7, last.end());
    const double distance = last[7];
    EXPECT_NEAR(distance, t.truth_m, 0.05 * t.truth_m);
    std::printf(
        "[ measured ] card %.2f m: converged to |d| <= 1 px at frame %lld (%lld after the "
        "start), distance from vergence %.3f m (%.1f %%)\n",
        t.truth_m, static_cast<long long>(converged),
        static_cast<long long>(converged - kStartFrame), distance,
        100.0 * (distance - t.truth_m) / t.truth_m);
  }
}

// The start-up toe-in (paper §II.B: "a toe-in of both cameras to verge to a near-field point upon
// start-up"): with vergence.toe_in_m the eyes are turned inwards at power-on so that their axes
// meet that far ahead: the pans are mirror images, and the distance from vergence of the
// commanded pans, and of the eyes' actual joint angles at 0.25 s, is the toe-in distance.
TEST(VergenceLoop, StartUpToeInVergesBothEyesOnTheNearFieldPoint) {
  const RobotModel model = RobotModel::load("models/bunny.urdf");
  const EyeGeometry eyes(model);
  for (const double d : {0.3, 0.8, 2.0}) {
    const std::array<double, 2> pan = eyes.toe_in_pan_rad(d);
    EXPECT_NEAR(pan[0], -pan[1], 1e-9);
    EXPECT_LT(pan[0], 0.0);  // the left eye turns right (pan positive turns left)
    EXPECT_NEAR(eyes.fixation_distance_m(pan, {0.0, 0.0}), d, 0.01 * d);
  }
  std::vector<std::string> overrides = base_overrides();
  overrides.emplace_back("vergence.enabled=true");
  overrides.emplace_back("vergence.toe_in_m=0.5");
  auto built = build_scene(load_scene("scenes/stand.yaml", overrides));
  // Latched at 20 ms, 3.7 deg at 60 deg/s: settled by 0.1 s; the loop itself starts at 0.3 s.
  built->sim->run_until(ticks_from_seconds(0.25));
  const auto q = [&](const char* joint) {
    return built->physics->joint_state(built->model.movable_index(built->model.find_joint(joint)))
        .position_rad;
  };
  const double distance = eyes.fixation_distance_m({q("l_eye_pan"), q("r_eye_pan")},
                                                   {q("l_eye_tilt"), q("r_eye_tilt")});
  std::printf("[ measured ] toe-in 0.5 m: pans %.2f, %.2f deg; the actual axes meet at %.3f m\n",
              q("l_eye_pan") * 180 / M_PI, q("r_eye_pan") * 180 / M_PI, distance);
  // One PWM count is 1/3 deg: at 0.5 m the vergence angle is 7.3 deg, so within 5 %.
  EXPECT_NEAR(distance, 0.5, 0.025);
}

}  // namespace
}  // namespace bunnysim
