// Colour-blob centre of mass (paper §II, "centre of mass colour blob tracking"; docs/fpga.md,
// "Colour-blob centre of mass"): per frame and colour class, the number of pixels in the class,
// Σx, Σy, the bounding box and the centroid in fixed point, emitted at the end of the frame.
//
// Classes: up to kMaxBlobClasses (8; the default set has 4: orange ball, yellow goal, sky-blue
// goal, spare), each a YUV box of 8-bit inclusive limits. Pixel x of YUYV pair k = x / 2 (bytes
// Y0 U Y1 V at 4k .. 4k+3) is in class c when
//     y_min ≤ Y ≤ y_max  and  u_min ≤ U ≤ u_max  and  v_min ≤ V ≤ v_max,
// with Y its own luma (Y0 for x = 2k, Y1 for x = 2k+1) and U, V those of its pair (shared by
// both pixels). Classes are independent: a pixel may count in several. A box with a min above
// its max matches nothing.
//
// Coordinates: full resolution, x = column 0..639, y = row 0..479, a pixel's centre at its
// integer coordinates.
// Accumulators (per class; widths for 640×480, the bits needed for the largest possible value,
// all pixels in the class):
//     count  19 bits (≤ 307'200)        Σx  27 bits (≤ 480 · 639·640/2 = 98'150'400)
//     Σy     27 bits (≤ 640 · 479·480/2 = 73'574'400)
//     bounding box x_min, x_max 10 bits, y_min, y_max 9 bits (inclusive; count > 0 = valid)
// Centroid: unsigned Q10.6 (16 bits: 10 integer bits, 6 fractional bits, LSB = 1/64 px),
// rounded to nearest with halves up:  c_q6 = floor((128·Σ + count) / (2·count))
//                                          = floor(64·Σ/count + 1/2),
// a 34-bit dividend over a 20-bit divisor with a 16-bit quotient. A class with count 0 has no
// centroid (has_centroid false; centroid and bounding box fields 0).
//
// Timing: a pair is classified when its V byte arrives (Y0, U, Y1 held: 24 bits), so the
// accumulators include a pair 1 beat after its V byte; the frame's sums are final 1 beat after
// the last byte of row 479. The centroids are then computed by one shared sequential divider
// (16 iterations a quotient, 2 quotients a class): kDividerCyclesPerQuotient · 2 · classes core
// cycles (128 for 4 classes, 0.64 µs at 200 MHz) — the figure the timing wrapper adds after the
// frame's last byte.
//
// Inputs: runs of consecutive active bytes of one row (any split), between begin_frame() and
// end_frame(). Bytes outside the frame are ignored. Nothing allocates after construction.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sim/fpga/sync_extractor.h"
#include "sim/sensors/ov7670_timing.h"

namespace bunnysim {

inline constexpr int kMaxBlobClasses = 8;

/// A colour class: inclusive 8-bit limits on Y, U and V.
struct YuvBox {
  std::uint8_t y_min = 255;
  std::uint8_t y_max = 0;
  std::uint8_t u_min = 255;
  std::uint8_t u_max = 0;
  std::uint8_t v_min = 255;
  std::uint8_t v_max = 0;
  /// True when (y, u, v) is inside the box (never for an empty box, the default).
  [[nodiscard]] constexpr bool contains(int y, int u, int v) const {
    return y >= y_min && y <= y_max && u >= u_min && u <= u_max && v >= v_min && v <= v_max;
  }
};

/// A named colour class.
struct BlobClass {
  std::string name;
  YuvBox box;
};

/// The four default classes: "orange_ball", "yellow_goal", "sky_blue_goal" (boxes around the
/// football scene's colours in BT.601 studio YUV at 50-100 % brightness; a scene's
/// fpga.blob_classes replaces them) and "spare" (an empty box).
std::vector<BlobClass> default_blob_classes();

/// One class's result for one frame.
struct BlobClassResult {
  std::uint32_t count = 0;  ///< pixels in the class
  std::uint32_t sum_x = 0;  ///< Σx over them
  std::uint32_t sum_y = 0;  ///< Σy over them
  std::uint16_t x_min = 0;  ///< bounding box, inclusive (0 when count = 0)
  std::uint16_t x_max = 0;
  std::uint16_t y_min = 0;
  std::uint16_t y_max = 0;
  bool has_centroid = false;  ///< count > 0
  std::uint16_t cx_q6 = 0;    ///< centroid x, Q10.6 (see the file comment); 0 without centroid
  std::uint16_t cy_q6 = 0;    ///< centroid y, Q10.6
};

/// The tracker's output at the end of a frame.
struct BlobFrameResult {
  std::uint32_t frame = 0;
  bool good = false;  ///< the sync extractor's verdict on the frame
  int num_classes = 0;
  std::array<BlobClassResult, kMaxBlobClasses> classes{};  ///< [0, num_classes) are used
};

/// Per-class centre of mass, bounding box and pixel count of a YUYV stream.
class BlobTracker {
 public:
  /// Throws SimError unless width and height are even, in 2..1024 (Q10.6), and there are
  /// 1..kMaxBlobClasses classes.
  BlobTracker(int width_px, int height_px, std::span<const BlobClass> classes);
  /// The timing's image size; throws SimError unless it has 2 bytes a pixel.
  BlobTracker(const Ov7670Timing& timing, std::span<const BlobClass> classes);

  [[nodiscard]] int num_classes() const { return static_cast<int>(classes_.size()); }
  [[nodiscard]] const std::vector<BlobClass>& classes() const { return classes_; }
  /// Replaces class `index`'s box (run-time register write); the wrapper applies it between
  /// frames. Throws std::out_of_range for a bad index.
  void set_box(int index, const YuvBox& box);

  /// Clears the accumulators for frame `frame`.
  void begin_frame(std::uint32_t frame);
  /// Consumes bytes first_byte .. first_byte + bytes.size() − 1 of row `row`.
  void push(int row, int first_byte, std::span<const std::uint8_t> bytes);
  void push(const ActiveRun& run) { push(run.row, run.first_byte, run.bytes); }
  /// Computes the centroids; the result stays valid until the next begin_frame().
  const BlobFrameResult& end_frame(bool good);
  [[nodiscard]] const BlobFrameResult& result() const { return result_; }

  /// Accumulator widths for this image size (see the file comment).
  [[nodiscard]] int count_bits() const;
  [[nodiscard]] int sum_x_bits() const;
  [[nodiscard]] int sum_y_bits() const;
  [[nodiscard]] int bbox_bits() const;
  /// Register bits: per class the accumulators, the box (48) and the two Q10.6 outputs (32);
  /// plus the held Y0, U, Y1 (24).
  [[nodiscard]] int storage_bits() const;
  /// Core cycles of the end-of-frame centroid division (see the file comment).
  [[nodiscard]] int centroid_divider_cycles() const {
    return kDividerCyclesPerQuotient * 2 * num_classes();
  }
  static constexpr int kDividerCyclesPerQuotient = 16;
  /// Input beats from a pair's V byte to its inclusion in the accumulators: 1.
  static constexpr int kLatencyBeats = 1;

 private:
  struct Accumulator {
    std::uint32_t count;
    std::uint32_t sum_x;
    std::uint32_t sum_y;
    std::uint32_t x_min;
    std::uint32_t x_max;
    std::uint32_t y_min;
    std::uint32_t y_max;
  };

  void rebuild_tables();
  // What one row (one push) adds to a class; folded into the frame's Accumulator at the end of
  // the push (x grows within a row, so the first and last x are the row's x extremes).
  struct RowAccumulator {
    std::uint32_t count;
    std::uint32_t sum_x;
    std::uint32_t x_first;
    std::uint32_t x_last;
  };

  // Adds pixel x of the current row to every class whose bit is set in `mask`.
  void add(unsigned mask, std::uint32_t x) {
    while (mask != 0) {
      const int c = std::countr_zero(mask);
      mask &= mask - 1;
      RowAccumulator& a = row_acc_[static_cast<std::size_t>(c)];
      if (a.count == 0) a.x_first = x;
      ++a.count;
      a.sum_x += x;
      a.x_last = x;
    }
  }
  // Classifies one complete pair k of the current row.
  void pair(int k, const std::uint8_t* q) {
    const unsigned uv = u_mask_[q[1]] & v_mask_[q[3]];
    if (uv == 0) return;
    const unsigned m0 = uv & y_mask_[q[0]];
    const unsigned m1 = uv & y_mask_[q[2]];
    const auto x = static_cast<std::uint32_t>(2 * k);
    if (m0 != 0) add(m0, x);
    if (m1 != 0) add(m1, x + 1);
  }
  // Adds the row accumulators of row `row` to the frame's and clears them.
  void fold_row(int row);
  void step(int row, int byte, std::uint8_t v);

  int width_px_;
  int height_px_;
  std::vector<BlobClass> classes_;
  // Per-channel class masks: bit c of y_mask_[Y] is set when Y is inside class c's Y limits
  // (the model's equivalent of the hardware's 6 comparators a class).
  std::array<std::uint8_t, 256> y_mask_{};
  std::array<std::uint8_t, 256> u_mask_{};
  std::array<std::uint8_t, 256> v_mask_{};
  std::array<Accumulator, kMaxBlobClasses> acc_{};
  std::array<RowAccumulator, kMaxBlobClasses> row_acc_{};
  BlobFrameResult result_;
  std::uint32_t frame_ = 0;
  // A pair split across runs: its row, first byte and the bytes seen so far.
  int hold_row_ = -1;
  int hold_base_ = -1;
  int hold_have_ = 0;
  std::array<std::uint8_t, 4> hold_{};
};

}  // namespace bunnysim
