#include "sim/cpu/work.h"

#include <string>

#include "sim/core/error.h"

namespace bunnysim {

std::string_view work_kind_name(WorkKind kind) {
  switch (kind) {
    case WorkKind::kPixelOp:
      return "pixel_op";
    case WorkKind::kCorrelationMac:
      return "correlation_mac";
    case WorkKind::kMatrixFlop:
      return "matrix_flop";
    case WorkKind::kMemoryByte:
      return "memory_byte";
    case WorkKind::kCall:
      return "call";
  }
  return "unknown";
}

Work& Work::add(WorkKind kind, std::int64_t units) {
  if (units < 0) {
    throw SimError("work of kind " + std::string(work_kind_name(kind)) +
                   " must be a count >= 0, got " + std::to_string(units));
  }
  std::int64_t& slot = units_[static_cast<std::size_t>(kind)];
  if (__builtin_add_overflow(slot, units, &slot)) {
    throw SimError("work of kind " + std::string(work_kind_name(kind)) +
                   " overflows a 64-bit count");
  }
  return *this;
}

bool Work::empty() const {
  for (const std::int64_t n : units_) {
    if (n != 0) return false;
  }
  return true;
}

Work& Work::operator+=(const Work& other) {
  for (int k = 0; k < kWorkKindCount; ++k) {
    add(static_cast<WorkKind>(k), other.units_[static_cast<std::size_t>(k)]);
  }
  return *this;
}

Work Work::times(std::int64_t count) const {
  if (count < 0) throw SimError("work repeated a negative number of times");
  Work result;
  for (int k = 0; k < kWorkKindCount; ++k) {
    std::int64_t product = 0;
    if (__builtin_mul_overflow(units_[static_cast<std::size_t>(k)], count, &product)) {
      throw SimError("work of kind " + std::string(work_kind_name(static_cast<WorkKind>(k))) +
                     " overflows a 64-bit count");
    }
    result.units_[static_cast<std::size_t>(k)] = product;
  }
  return result;
}

}  // namespace bunnysim
