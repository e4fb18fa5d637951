#include "sim/cpu/cost_table.h"

#include <string>

#include "sim/core/error.h"

namespace bunnysim {
namespace {

__extension__ using UInt128 = unsigned __int128;

}  // namespace

Tick compute_ticks(const CostTable& table, const Work& work) {
  UInt128 total_fs = 0;
  for (int k = 0; k < kWorkKindCount; ++k) {
    const auto kind = static_cast<WorkKind>(k);
    if (table.fs(kind) < 0) {
      throw SimError("cost table '" + std::string(table.name) + "' has a negative cost for " +
                     std::string(work_kind_name(kind)));
    }
    // Each product is below 2^126 (both factors are non-negative int64), and there are five.
    total_fs += static_cast<UInt128>(work.units(kind)) * static_cast<UInt128>(table.fs(kind));
  }
  const UInt128 ticks = (total_fs + (kFemtosecondsPerTick - 1)) / kFemtosecondsPerTick;
  if (ticks > static_cast<UInt128>(kMaxTick)) {
    throw SimError("work on '" + std::string(table.name) +
                   "' takes longer than the simulated time range (about 106 days)");
  }
  return static_cast<Tick>(ticks);
}

}  // namespace bunnysim
