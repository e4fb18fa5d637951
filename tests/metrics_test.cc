// The ground-truth gaze metrics (sim/record/gaze_metrics.h) on a standing robot: a target put 5°
// to the right of and 3° below the left optical axis reads 5.83° of gaze error (the angle between
// the axis and the direction, acos(cos 5° cos 3°) for a target along (tan 5°, tan 3°, 1)) and
// atan(tan 3°) = 3° vertical, to within the standing sway; the retinal slip of a standing robot
// is small. And the RMS and nearest-rank 95th percentile on known data.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/record/gaze_metrics.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_loader.h"

namespace bunnysim {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

TEST(GazeMetrics, RmsAndNearestRankPercentile) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i)
    v.push_back(i % 2 == 0 ? i : -i);
  EXPECT_DOUBLE_EQ(p95_of(v), 95.0);  // the 95th of 100 ranked magnitudes
  EXPECT_NEAR(rms_of({3.0, -4.0}), std::sqrt(12.5), 1e-12);
  EXPECT_EQ(rms_of({}), 0.0);
}

TEST(GazeMetrics, StandingRobotReadsTheTargetsKnownAngle) {
  const std::vector<std::string> overrides = {
      "robot.joints_deg={neck_pitch: 0}", "robot.initial_joint_noise_deg=0", "vor.enabled=false"};
  Eigen::Isometry3d X_WC;
  {
    auto probe = build_scene(load_scene("scenes/stand.yaml", overrides));
    attach_cameras(*probe);
    probe->sim->run_until(ticks_from_seconds(1.0));
    X_WC = probe->cameras->X_WC(0);
  }
  GazeMetricsConfig config;
  config.enabled = true;
  config.start = ticks_from_seconds(1.0);
  config.target_W =
      X_WC * (3.0 * Eigen::Vector3d(std::tan(5 * kRadPerDeg), std::tan(3 * kRadPerDeg), 1.0));
  auto built = build_scene(load_scene("scenes/stand.yaml", overrides));
  auto& recorder = built->sim->add<GazeMetricsRecorder>("metrics", *built->physics, config);
  built->sim->run_until(ticks_from_seconds(3.0));
  const nlohmann::ordered_json m = recorder.metrics();
  const double expected = std::acos(1.0 / std::sqrt(1 + std::pow(std::tan(5 * kRadPerDeg), 2) +
                                                    std::pow(std::tan(3 * kRadPerDeg), 2))) /
                          kRadPerDeg;
  EXPECT_NEAR(m["gaze_error_rms_deg"].get<double>(), expected, 0.2);
  EXPECT_NEAR(m["gaze_error_vertical_rms_deg"].get<double>(), 3.0, 0.2);
  EXPECT_LT(m["retinal_slip_rms_deg_s"].get<double>(), 5.0);
  EXPECT_EQ(m["samples"].get<int>(), 401);  // [1 s, 3 s] at 200 Hz, both ends
  std::printf(
      "[ measured ] gaze error %.3f deg (expected %.3f), vertical %.3f deg, slip rms "
      "%.2f deg/s, p95 %.2f deg/s\n",
      m["gaze_error_rms_deg"].get<double>(), expected,
      m["gaze_error_vertical_rms_deg"].get<double>(), m["retinal_slip_rms_deg_s"].get<double>(),
      m["retinal_slip_p95_deg_s"].get<double>());
}

// What the VOR does to a robot standing still (docs/vor.md, "Metrics"): eq. 3's pulse dithers
// with the skull's sway and the sensor noise, and each change past the Titch44's 5 us deadband
// is a 1 deg jump at 60 deg/s; vor.hysteresis_counts = 2 (not in the paper) keeps it from
// dithering and cuts the vertical slip's 95th percentile by more than half (measured 69.8 ->
// 19.4 deg/s). The VOR off is far stiller (1.6 deg/s).
TEST(GazeMetrics, StandingVorSlipAndTheOutputHysteresis) {
  const auto slip_p95 = [](const std::string& extra) {
    GazeMetricsConfig config;
    config.enabled = true;
    config.start = ticks_from_seconds(1.0);
    config.target_W = Eigen::Vector3d(4.0, 0.03, 0.45);
    auto built = build_scene(load_scene("scenes/stand.yaml", {extra}));
    auto& recorder = built->sim->add<GazeMetricsRecorder>("metrics", *built->physics, config);
    built->sim->run_until(ticks_from_seconds(3.0));
    return recorder.metrics()["retinal_slip_vertical_p95_deg_s"].get<double>();
  };
  const double paper = slip_p95("vor.hysteresis_counts=0");
  const double hysteresis = slip_p95("vor.hysteresis_counts=2");
  const double off = slip_p95("vor.enabled=false");
  std::printf(
      "[ measured ] vertical slip p95: VOR %.1f, with 2 counts of hysteresis %.1f, off %.1f "
      "deg/s\n",
      paper, hysteresis, off);
  EXPECT_LT(hysteresis, 0.5 * paper);
  EXPECT_LT(off, hysteresis);
}

}  // namespace
}  // namespace bunnysim
