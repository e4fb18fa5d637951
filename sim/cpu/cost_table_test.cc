// Work counts, the integer cost arithmetic, the card-kind names and the XScale derivation.
#include "sim/cpu/cost_table.h"

#include <gtest/gtest.h>

#include "sim/core/error.h"
#include "sim/cpu/cost_tables.h"
#include "sim/cpu/processor_kind.h"
#include "sim/cpu/slam_work.h"
#include "sim/cpu/work.h"

namespace bunnysim {
namespace {

TEST(Work, AddsAndRepeatsByKind) {
  Work a;
  a.add(WorkKind::kPixelOp, 5).add(WorkKind::kCall, 2);
  Work b;
  b.add(WorkKind::kPixelOp, 1).add(WorkKind::kMatrixFlop, 7);
  const Work sum = a + b;
  EXPECT_EQ(sum.units(WorkKind::kPixelOp), 6);
  EXPECT_EQ(sum.units(WorkKind::kMatrixFlop), 7);
  EXPECT_EQ(sum.units(WorkKind::kCall), 2);
  EXPECT_EQ(sum.units(WorkKind::kMemoryByte), 0);
  EXPECT_EQ(a.times(3).units(WorkKind::kPixelOp), 15);
  EXPECT_TRUE(Work{}.empty());
  EXPECT_FALSE(a.empty());
}

TEST(Work, RejectsNegativeAndOverflowingCounts) {
  Work w;
  EXPECT_THROW(w.add(WorkKind::kCall, -1), SimError);
  w.add(WorkKind::kCall, INT64_MAX);
  EXPECT_THROW(w.add(WorkKind::kCall, 1), SimError);
  EXPECT_THROW((void)w.times(2), SimError);
  EXPECT_THROW((void)Work{}.times(-1), SimError);
}

TEST(ComputeTicks, SumsFemtosecondsAndRoundsUpToATick) {
  const CostTable table{"test", {1, 2, 3, 1000, 1'000'000}};
  Work w;
  w.add(WorkKind::kPixelOp, 1000);  // 1000 fs = 1 ps exactly
  EXPECT_EQ(compute_ticks(table, w), 1);
  w.add(WorkKind::kCorrelationMac, 1);  // + 2 fs -> 1.002 ps, rounded up
  EXPECT_EQ(compute_ticks(table, w), 2);
  Work calls;
  calls.add(WorkKind::kCall, 3).add(WorkKind::kMemoryByte, 5);  // 3 ns + 5 ps
  EXPECT_EQ(compute_ticks(table, calls), 3005);
  EXPECT_EQ(compute_ticks(table, Work{}), 0);
}

TEST(ComputeTicks, ThrowsBeyondTheTickRange) {
  const CostTable table{"slow", {0, 0, 0, 0, INT64_MAX}};
  Work w;
  w.add(WorkKind::kCall, 2000);
  EXPECT_THROW(compute_ticks(table, w), SimError);
  const CostTable negative{"bad", {-1, 0, 0, 0, 0}};
  EXPECT_THROW(compute_ticks(negative, Work{}), SimError);
}

TEST(ProcessorKind, NamesRoundTrip) {
  for (const ProcessorKind kind : {ProcessorKind::kPxa270, ProcessorKind::kPxa320,
                                   ProcessorKind::kOmap3530, ProcessorKind::kLaptop}) {
    EXPECT_EQ(processor_kind_from_name(processor_kind_name(kind)), kind);
    EXPECT_EQ(cost_table(kind).name, processor_kind_name(kind));
  }
}

TEST(ProcessorKind, UnknownNameNamesTheExpectedValues) {
  ErrorContext where;
  where.file = "scenes/slam.yaml";
  where.line = 12;
  try {
    processor_kind_from_name("OMAP3530", where);
    FAIL() << "no exception";
  } catch (const SimError& e) {
    EXPECT_NE(e.message().find("'OMAP3530'"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("pxa270, pxa320, omap3530, laptop"), std::string::npos)
        << e.message();
    EXPECT_EQ(e.context().file, "scenes/slam.yaml");
    EXPECT_EQ(e.context().line, 12);
  }
}

// The XScale tables follow from the OMAP3530's by the constants of cost_tables.h.
TEST(XScaleTables, FollowTheDocumentedScaling) {
  const CostTable& omap = omap3530_cost_table();
  const CostTable& pxa270 = pxa270_cost_table();
  const CostTable& pxa320 = pxa320_cost_table();
  // 60 soft-float cycles at 500 MHz = 120 ns; at 806 MHz = 74.44 ns.
  EXPECT_EQ(pxa270.fs(WorkKind::kMatrixFlop), 120'000'000);
  EXPECT_EQ(pxa320.fs(WorkKind::kMatrixFlop), 74'441'687);
  // Integer kinds: × (600 / 500) × 1.6 = × 1.92 on the PXA270.
  EXPECT_EQ(pxa270.fs(WorkKind::kPixelOp), omap.fs(WorkKind::kPixelOp) * 192 / 100);
  EXPECT_EQ(pxa270.fs(WorkKind::kCall), omap.fs(WorkKind::kCall) * 192 / 100);
  // Memory: × 1328 / 416 on the PXA270, × 1328 / 800 on the PXA320.
  EXPECT_EQ(pxa270.fs(WorkKind::kMemoryByte), omap.fs(WorkKind::kMemoryByte) * 1328 / 416);
  EXPECT_EQ(pxa320.fs(WorkKind::kMemoryByte), omap.fs(WorkKind::kMemoryByte) * 1328 / 800);
}

TEST(XScaleTables, OrderTheCardsBySpeed) {
  const Work frame = slam_frame_work();
  const Tick laptop = compute_ticks(laptop_cost_table(), frame);
  const Tick omap = compute_ticks(omap3530_cost_table(), frame);
  const Tick pxa320 = compute_ticks(pxa320_cost_table(), frame);
  const Tick pxa270 = compute_ticks(pxa270_cost_table(), frame);
  EXPECT_LT(laptop, omap);
  EXPECT_LT(omap, pxa320);
  EXPECT_LT(pxa320, pxa270);
}

TEST(SlamWork, RejectsOutOfRangeSizes) {
  EXPECT_THROW(shi_tomasi_work(0, 480), SimError);
  EXPECT_THROW(ekf_update_work(-1), SimError);
  EXPECT_THROW(ekf_update_work(5, 6), SimError);
  EXPECT_THROW(add_feature_work(0), SimError);
  EXPECT_THROW(patch_match_work(1, -1), SimError);
  EXPECT_THROW(measurement_prediction_work(3, 4), SimError);
  EXPECT_EQ(ekf_state_size(20), 133);
}

TEST(SlamWork, PredictionGrowsAsTheCubeOfTheState) {
  // 4N³ + N² + fixed: the difference between 20 and 1 landmarks is 4(133³ − 19³) + 133² − 19².
  const std::int64_t d = ekf_prediction_work(20).units(WorkKind::kMatrixFlop) -
                         ekf_prediction_work(1).units(WorkKind::kMatrixFlop);
  EXPECT_EQ(d, 4 * (133LL * 133 * 133 - 19LL * 19 * 19) + 133LL * 133 - 19LL * 19);
}

}  // namespace
}  // namespace bunnysim
