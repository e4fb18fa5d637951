// The four cards' cost tables (docs/processors.md has the derivation and the model-vs-paper
// table). The laptop and the OMAP3530 (BeagleBoard) are calibrated on Table 1 of the Bunny paper
// (/work/shared/seed/000_8330099441e93894.txt) through the work functions of sim/cpu/slam_work.h;
// the two XScale cards are derived from the OMAP3530 by clock and architecture scaling, whose
// assumptions are the named constants below.
#pragma once

#include <cstdint>
#include <string_view>

#include "sim/cpu/cost_table.h"

namespace bunnysim {

/// The laptop of Table 1 (the paper does not name it: "the 15 W of the laptop processor").
const CostTable& laptop_cost_table();
/// TI OMAP3530, Cortex-A8 at 600 MHz (BeagleBoard), code built by plain gcc: VFPLite doubles,
/// no NEON, no DSP — as the paper measured it.
const CostTable& omap3530_cost_table();
/// Intel/Marvell PXA270, XScale (ARMv5TE) at 500 MHz, no FPU, derived from the OMAP3530.
const CostTable& pxa270_cost_table();
/// Marvell PXA320, XScale v3 at 806 MHz, no FPU, derived from the OMAP3530.
const CostTable& pxa320_cost_table();

// --- Scaling from the OMAP3530 to an XScale card (assumptions; docs/processors.md) ---

inline constexpr std::int64_t kOmap3530ClockMhz = 600;
/// OMAP3530 SDRC: 32-bit LPDDR at 166 MHz, two transfers a clock.
inline constexpr std::int64_t kOmap3530MemoryPeakMbPerS = 1328;
/// Cortex-A8 work per clock over XScale's, times 10: ≈ 2.0 DMIPS/MHz (dual issue) against
/// ≈ 1.25 (single issue). Applied to pixel ops, correlation MACs and calls.
inline constexpr std::int64_t kCortexA8OverXScaleIpcTimes10 = 16;
/// XScale has no floating-point unit; gcc's soft-float routines spend about this many cycles
/// per double add or multiply, loads and loop included.
inline constexpr std::int64_t kXScaleSoftFloatCyclesPerFlop = 60;

/// What an XScale card differs in.
struct XScaleScaling {
  std::string_view name;              ///< the card's table name
  std::int64_t clock_mhz;             ///< core clock
  std::int64_t memory_peak_mb_per_s;  ///< peak SDRAM bandwidth
};

/// PXA270: 500 MHz; 32-bit SDR SDRAM at 104 MHz = 416 MB/s peak.
inline constexpr XScaleScaling kPxa270Scaling{"pxa270", 500, 416};
/// PXA320: 806 MHz; DDR SDRAM taken as 16 bits at 200 MHz = 800 MB/s peak.
inline constexpr XScaleScaling kPxa320Scaling{"pxa320", 806, 800};

/// An XScale card's table from the OMAP3530's: integer-pipeline kinds (pixel ops, MACs, calls)
/// scale with clock × IPC, double flops become soft-float cycles at the card's clock, memory
/// bytes scale with peak memory bandwidth.
constexpr CostTable derive_xscale_table(const CostTable& omap3530, const XScaleScaling& card) {
  CostTable table{card.name, {}};
  const auto integer_kind = [&](WorkKind kind) {
    return omap3530.fs(kind) * kOmap3530ClockMhz * kCortexA8OverXScaleIpcTimes10 /
           (card.clock_mhz * 10);
  };
  const auto set = [&](WorkKind kind, std::int64_t fs) {
    table.fs_per_unit[static_cast<std::size_t>(kind)] = fs;
  };
  set(WorkKind::kPixelOp, integer_kind(WorkKind::kPixelOp));
  set(WorkKind::kCorrelationMac, integer_kind(WorkKind::kCorrelationMac));
  set(WorkKind::kCall, integer_kind(WorkKind::kCall));
  // 1 cycle at f MHz is 1e9 / f femtoseconds.
  set(WorkKind::kMatrixFlop, kXScaleSoftFloatCyclesPerFlop * 1'000'000'000 / card.clock_mhz);
  set(WorkKind::kMemoryByte,
      omap3530.fs(WorkKind::kMemoryByte) * kOmap3530MemoryPeakMbPerS / card.memory_peak_mb_per_s);
  return table;
}

}  // namespace bunnysim
