// A processor's cost table: the time one unit of each work kind takes on it, in femtoseconds
// (1/1000 tick), so that sub-picosecond costs such as one double multiply on a laptop
// (≈ 346 fs) stay exact integers. compute_ticks() turns a Work into simulated time with integer
// arithmetic only (DESIGN.md §3: no double time).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "sim/core/time.h"
#include "sim/cpu/work.h"

namespace bunnysim {

inline constexpr std::int64_t kFemtosecondsPerTick = 1000;

/// Femtoseconds per unit of each work kind on one processor.
struct CostTable {
  std::string_view name;  ///< the processor, e.g. "omap3530"
  /// Indexed by WorkKind; every entry >= 0.
  std::array<std::int64_t, kWorkKindCount> fs_per_unit{};

  [[nodiscard]] constexpr std::int64_t fs(WorkKind kind) const {
    return fs_per_unit[static_cast<std::size_t>(kind)];
  }
};

/// Σ units(k) · fs(k) over the kinds, rounded up to a whole tick (work never finishes early).
/// Computed in 128-bit integers; throws SimError when the result exceeds kMaxTick or the table
/// holds a negative cost.
Tick compute_ticks(const CostTable& table, const Work& work);

}  // namespace bunnysim
