// The kinds of processor card the card cage takes (DESIGN.md §6, "Processors"), their names in
// scene files and their cost tables.
#pragma once

#include <cstdint>
#include <string_view>

#include "sim/core/error.h"
#include "sim/cpu/cost_table.h"

namespace bunnysim {

enum class ProcessorKind : std::uint8_t {
  kPxa270,    ///< XScale PXA270, 500 MHz
  kPxa320,    ///< XScale PXA320, 806 MHz
  kOmap3530,  ///< TI OMAP3530, Cortex-A8 600 MHz (BeagleBoard)
  kLaptop,    ///< the paper's laptop, for comparison
};

/// The scene-file name: "pxa270", "pxa320", "omap3530", "laptop".
std::string_view processor_kind_name(ProcessorKind kind);

/// The kind called `name` (exact, lower case). Throws SimError with `context` and the list of
/// expected names when there is none.
ProcessorKind processor_kind_from_name(std::string_view name, const ErrorContext& context = {});

/// The cost table of a kind (sim/cpu/cost_tables.h).
const CostTable& cost_table(ProcessorKind kind);

}  // namespace bunnysim
