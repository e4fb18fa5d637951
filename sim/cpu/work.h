// The work a task reports to the processor that runs it, counted by kind (docs/processors.md,
// "Work kinds"). A processor's cost table (sim/cpu/cost_table.h) turns the counts into simulated
// time. Five kinds, because Table 1 of the paper shows four distinct laptop-to-ARM slow-downs
// (image kernels ≈ 8×, patch correlation ≈ 15×, double-precision matrix algebra ≈ 45×,
// memory traffic and per-call overhead ≈ 5×), and calls and bytes grow with different things.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace bunnysim {

/// What one unit of work is.
enum class WorkKind : std::uint8_t {
  kPixelOp = 0,     ///< one arithmetic operation on one pixel of an image kernel (filter tap,
                    ///< product, comparison, conversion), plain C, no SIMD
  kCorrelationMac,  ///< one multiply-accumulate of an image-patch correlation (pixel × pixel)
  kMatrixFlop,      ///< one double-precision add or multiply of dense matrix algebra
  kMemoryByte,      ///< one byte moved by a copy, fill or format conversion
  kCall,            ///< one call's fixed overhead (library call, temporary allocation, logging)
};

inline constexpr int kWorkKindCount = 5;

/// Lower-case name of a work kind, for reports: "pixel_op", "correlation_mac", "matrix_flop",
/// "memory_byte", "call".
std::string_view work_kind_name(WorkKind kind);

/// Counts of work by kind. Counts are never negative; adding beyond int64 throws SimError.
class Work {
 public:
  constexpr Work() = default;

  /// Adds `units` of `kind` (units >= 0); returns *this so that additions chain.
  Work& add(WorkKind kind, std::int64_t units);
  /// The count of `kind`.
  [[nodiscard]] std::int64_t units(WorkKind kind) const {
    return units_[static_cast<std::size_t>(kind)];
  }
  /// True when every count is zero.
  [[nodiscard]] bool empty() const;

  Work& operator+=(const Work& other);
  friend Work operator+(Work a, const Work& b) { return a += b; }
  /// This work repeated `count` times (count >= 0).
  [[nodiscard]] Work times(std::int64_t count) const;
  friend bool operator==(const Work&, const Work&) = default;

 private:
  std::array<std::int64_t, kWorkKindCount> units_{};
};

}  // namespace bunnysim
