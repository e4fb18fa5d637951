// Table 1 of the Bunny paper ("Comparison of Processing Times for a Laptop and Beagleboard",
// /work/shared/seed/000_8330099441e93894.txt, §III.A) reproduced by the work functions of
// sim/cpu/slam_work.h priced by the laptop and OMAP3530 cost tables (docs/processors.md).
//
// Tolerances (docs/processors.md, "Calibration"):
//   exact (1e-5, integer rounding only): Shi–Tomasi and display map, one figure per card
//     and the only rows of their kinds' last fitted coefficient;
//   3.5 %: the EKF rows (prediction, update, add feature, measurement prediction, 1st and
//     20th), which share the flop and call coefficients; and the two ends of the
//     patch-matching range (one MAC coefficient a card for two figures);
//   10 %: the throughput, a whole frame made of the above.
#include <gtest/gtest.h>

#include "sim/core/time.h"
#include "sim/cpu/cost_tables.h"
#include "sim/cpu/slam_work.h"

namespace bunnysim {
namespace {

constexpr double kExact = 1e-5;
constexpr double kShared = 0.035;
constexpr double kThroughput = 0.10;

double model_seconds(const CostTable& table, const Work& work) {
  return seconds_from_ticks(compute_ticks(table, work));
}

// Checks both cards against one Table 1 row (seconds).
void expect_row(const char* row, const Work& work, double laptop_s, double beagle_s,
                double tolerance) {
  const double laptop = model_seconds(laptop_cost_table(), work);
  const double beagle = model_seconds(omap3530_cost_table(), work);
  EXPECT_NEAR(laptop / laptop_s, 1.0, tolerance)
      << row << ": laptop model " << laptop << " s, paper " << laptop_s << " s";
  EXPECT_NEAR(beagle / beagle_s, 1.0, tolerance)
      << row << ": BeagleBoard model " << beagle << " s, paper " << beagle_s << " s";
}

TEST(Table1, ShiTomasiDetectorPerVgaFrame) {
  expect_row("Shi-Tomasi detector", shi_tomasi_work(640, 480), 16e-3, 122.7e-3, kExact);
}

TEST(Table1, DisplayMap) {
  expect_row("Display map", display_map_work(640, 480), 2e-3, 10e-3, kExact);
}

// The range 30–300 ms / 500 ms–4.462 s: its low end is 20 landmarks searched in 41 × 41
// windows, its high end 50 landmarks (the paper's maximum) in 80 × 80 windows.
TEST(Table1, MatchingByImagePatchRange) {
  expect_row("Matching by image patch (low)", patch_match_work(20, std::int64_t{41} * 41), 30e-3,
             500e-3, kShared);
  expect_row("Matching by image patch (high)", patch_match_work(50, std::int64_t{80} * 80), 300e-3,
             4.462, kShared);
}

TEST(Table1, AddNewFeature) {
  expect_row("Add new feature (1st)", add_feature_work(1), 293e-6, 1770e-6, kShared);
  expect_row("Add new feature (20th)", add_feature_work(20), 9.236e-3, 167e-3, kShared);
}

TEST(Table1, Update) {
  expect_row("Update (1st)", ekf_update_work(1), 5e-3, 91e-3, kShared);
  expect_row("Update (20th)", ekf_update_work(20), 16.5e-3, 349e-3, kShared);
}

TEST(Table1, Prediction) {
  expect_row("Prediction (1st)", ekf_prediction_work(1), 3e-3, 45e-3, kShared);
  expect_row("Prediction (20th)", ekf_prediction_work(20), 6e-3, 192e-3, kShared);
}

// The range 4–8 ms / 20–75 ms: its ends are 1 and 20 landmarks; every size between lies inside
// the range (widened by the tolerance).
TEST(Table1, MeasurementPredictionRange) {
  expect_row("Measurement prediction (1)", measurement_prediction_work(1), 4e-3, 20e-3, kShared);
  expect_row("Measurement prediction (20)", measurement_prediction_work(20), 8e-3, 75e-3, kShared);
  for (int n = 1; n <= 20; ++n) {
    const double laptop = model_seconds(laptop_cost_table(), measurement_prediction_work(n));
    const double beagle = model_seconds(omap3530_cost_table(), measurement_prediction_work(n));
    EXPECT_GE(laptop, 4e-3 * (1 - kShared)) << n;
    EXPECT_LE(laptop, 8e-3 * (1 + kShared)) << n;
    EXPECT_GE(beagle, 20e-3 * (1 - kShared)) << n;
    EXPECT_LE(beagle, 75e-3 * (1 + kShared)) << n;
  }
}

// "Throughput 7.2 frames/sec / 0.5 frames/sec", for the frame of SlamFrameShape's defaults.
TEST(Table1, Throughput) {
  const Work frame = slam_frame_work();
  const double laptop_fps = 1.0 / model_seconds(laptop_cost_table(), frame);
  const double beagle_fps = 1.0 / model_seconds(omap3530_cost_table(), frame);
  EXPECT_NEAR(laptop_fps / 7.2, 1.0, kThroughput) << laptop_fps << " frames/s";
  EXPECT_NEAR(beagle_fps / 0.5, 1.0, kThroughput) << beagle_fps << " frames/s";
}

// The paper: "the laptop is overall about 13 times faster", "parts of the processing show only
// a five-fold drop". The model's whole frame is 13–17 times faster; the display 5 times.
TEST(Table1, OverallSpeedRatio) {
  const Work frame = slam_frame_work();
  const double ratio =
      model_seconds(omap3530_cost_table(), frame) / model_seconds(laptop_cost_table(), frame);
  EXPECT_GT(ratio, 13.0);
  EXPECT_LT(ratio, 17.0);
}

}  // namespace
}  // namespace bunnysim
