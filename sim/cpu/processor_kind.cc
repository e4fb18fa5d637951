#include "sim/cpu/processor_kind.h"

#include <array>
#include <string>

#include "sim/cpu/cost_tables.h"

namespace bunnysim {
namespace {

constexpr std::array<ProcessorKind, 4> kAllKinds = {ProcessorKind::kPxa270, ProcessorKind::kPxa320,
                                                    ProcessorKind::kOmap3530,
                                                    ProcessorKind::kLaptop};

}  // namespace

std::string_view processor_kind_name(ProcessorKind kind) {
  switch (kind) {
    case ProcessorKind::kPxa270:
      return "pxa270";
    case ProcessorKind::kPxa320:
      return "pxa320";
    case ProcessorKind::kOmap3530:
      return "omap3530";
    case ProcessorKind::kLaptop:
      return "laptop";
  }
  return "unknown";
}

ProcessorKind processor_kind_from_name(std::string_view name, const ErrorContext& context) {
  std::string expected;
  for (const ProcessorKind kind : kAllKinds) {
    if (name == processor_kind_name(kind)) return kind;
    if (!expected.empty()) expected += ", ";
    expected += processor_kind_name(kind);
  }
  throw SimError("unknown processor kind '" + std::string(name) + "'; expected one of: " + expected,
                 context);
}

const CostTable& cost_table(ProcessorKind kind) {
  switch (kind) {
    case ProcessorKind::kPxa270:
      return pxa270_cost_table();
    case ProcessorKind::kPxa320:
      return pxa320_cost_table();
    case ProcessorKind::kOmap3530:
      return omap3530_cost_table();
    case ProcessorKind::kLaptop:
      return laptop_cost_table();
  }
  throw SimError("processor kind out of range");
}

}  // namespace bunnysim
