// Eye vergence correlator (paper §II.B, eqs. 1 and 2, Fig. 4–6; docs/fpga.md, "Vergence
// correlator"): the left eye's central 21×21 fovea of frame n is correlated with the whole right
// 320×240 Y image of frame n+1 as that image streams in; the argmax gives dx, dy.
//
// Geometry (defaults; W×H = 320×240 sub-sampled Y, t = 21):
//   fovea      left-image pixels x = fovea_x .. fovea_x + t − 1, y = fovea_y .. fovea_y + t − 1,
//              centred by default: fovea_x = (W − t + 1)/2 = 150, fovea_y = (H − t + 1)/2 = 110,
//              i.e. columns 150..170, rows 110..130, centre pixel (160, 120). The image centre
//              (the principal point, 159.5, 119.5 in this resolution) falls between pixels, so no
//              odd window is centred exactly: this one is 0.5 px right of and below it (the same
//              offset in both eyes, so dx = 0 still means the target is at the same pixel).
//   positions  every window of the right image inside the image: top-left (x, y) with
//              0 ≤ x ≤ W − t = 299 and 0 ≤ y ≤ H − t = 219, 300 × 220 = 66'000 positions.
//   result     the best position (x, y) and dx = x − fovea_x, dy = y − fovea_y (dx > 0: the
//              fovea's content is further right in the right image).
//
// Scores (VergenceMethod):
//   kCorrelation (eq. 2, the hardware's):  C(x, y) = Σ_{i,j} T(i, j) · R(x + i, y + j), unsigned
//              8-bit × 8-bit products, exact in integers; max 441 · 255² = 28'676'025, a 25-bit
//              unsigned accumulator.
//   kNormalised (eq. 1, for comparison):  C(x, y) = (1/(n−1)) Σ (f − f̄)(t − t̄) / (σ_f σ_t) with
//              n = t² samples and σ the sample standard deviations (1/(n−1) normalisation), which
//              makes eq. 1 exactly Pearson's r, OpenCV's TM_CCOEFF_NORMED. Computed from exact
//              integer window sums: N = n·ΣfT − Σf·ΣT, D_f = n·Σf² − (Σf)², D_T = n·ΣT² − (ΣT)²,
//              r = N / √(D_f·D_T) (the same quantity: multiply eq. 1 out). A flat window
//              (D_f = 0) or a flat template (D_T = 0) scores 0 (eq. 1 is undefined there).
//              With population σ (1/n) eq. 1 would be n/(n−1) · r: the same argmax.
//   Argmax: the highest score, ties to the first position in raster order (smallest y, then
//   smallest x), as cv::minMaxLoc. Eq. 2 compares integers; eq. 1 compares the exact rationals
//   (N²·D_f' against N'²·D_f in 128-bit integers, signs first), so neither depends on floating
//   point; VergenceResult::score is eq. 1's r in double.
//
// Frames (the paper's one-frame delay): the template of left frame n is complete when its last
// fovea pixel (170, 130) arrives. A right frame latches, at begin_right_frame(), the latest
// complete template; with synchronised cameras that is left frame n for right frame n+1 (right
// frame n's rows 0..130 have already streamed past when template n completes, and the device
// cannot hold a frame: 320 × 240 × 8 = 614'400 bits > 608'256). The template is double-buffered
// (frame n+1's fovea is captured while template n is in use). The search runs while right frame
// n+1 streams: positions of window row y are computed when right row y + t − 1 arrives, and the
// result is out result_latency_cycles (35) core cycles after right pixel (319, 239), the last
// one needed, reaches the correlator. A right frame that begins before any template completed
// gives no result.
//
// Hardware (for kCorrelation; VergenceCosts, vergence_costs()):
//   line buffers  a chain of t = 21 row buffers of W × 8 bits (53'760 bits): buffer k holds right
//                 row r − k; when pixel x of row r arrives, column x moves one buffer down the
//                 chain (buffer 20's old row r − 21 drops out) and the new pixel enters buffer 0.
//                 Two rows a M9K in 512 × 18 mode (both lanes are written together): 11 M9K.
//   template      2 banks × 21 × 21 × 8 = 7'056 bits, 42 words (bank, column) of 21 9-bit lanes
//                 (lane j = template row j, written by byte enable as the fovea streams in),
//                 4 lanes a M9K in 256 × 36 mode: 6 M9K. Total 60'816 bits in 17 M9K.
//   multipliers   21 9×9 (unsigned 8-bit operands zero-extended; 11 of the 66 18×18 blocks):
//                 multiplier j takes template row j and chain buffer 20 − j, one template column
//                 i a cycle; a 5-stage adder tree sums the 21 products (21 bits), the accumulator
//                 (25 bits) sums the t columns: one position every t = 21 cycles.
//   timing        position x − 20 of window row r − 20 starts when right pixel (x, r) arrives;
//                 pixels arrive every 4 PCLK = 33.3 core cycles (200 MHz), so the 21 MAC cycles
//                 keep up with the stream: 300 × 21 = 6'300 busy cycles a sub-sampled row against
//                 2 camera lines = 26'133 cycles; 1'386'000 busy cycles a frame of 6.67 M
//                 (29'106'000 MACs). Result latency after the last needed pixel: shift read 1,
//                 chain write 1, 21 column reads, M9K read 2, multiplier 2, adder tree 5,
//                 accumulate 1, compare 1, result register 1: 35 cycles.
// Eq. 1 is a comparison model only: its costs (Σf² needs another multiplier, the comparison
// 68 × 34-bit products) are not in VergenceCosts.
//
// Jitter (VergenceJitter, off by default): the paper's correlator "does not fully steer the
// slave eye, as it operates with some jitter" because of "synchronisation issues inside the
// correlation operator" between its input signals. Modelled as a misaligned capture of the
// template: at each left frame, with probability p, the fovea window is taken at
// (fovea_x + jx, fovea_y + jy), jx, jy uniform integers in [−max_dx_px, max_dx_px] and
// [−max_dy_px, max_dy_px] (drawn from the RandomStream passed in: three draws a left frame,
// always), while dx, dy are still reported against the nominal fovea. So the reported disparity
// is the true one plus (jx, jy): it dithers by up to ±k px from frame to frame, and a controller
// that steers the slave eye by it never settles (the paper's observation), while the average
// is unbiased. The offsets used are in VergenceResult.
//
// Inputs: YRuns of the two luma sub-samplers (any split), between begin_*_frame() and
// end_*_frame(); calls in time order (the wrapper interleaves both eyes line by line). Pixels
// outside the image are ignored. Nothing allocates after construction.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "sim/core/rng.h"
#include "sim/core/time.h"
#include "sim/fpga/luma_subsampler.h"
#include "sim/sensors/ov7670_timing.h"

namespace bunnysim {

/// Which score the correlator maximises.
enum class VergenceMethod : std::uint8_t {
  kCorrelation,  ///< eq. 2: Σ T·R, integer (the hardware's)
  kNormalised,   ///< eq. 1: the correlation coefficient (TM_CCOEFF_NORMED), for comparison
};

/// The host code path of the model (all give identical results; kAuto picks the fastest the
/// CPU has).
enum class VergenceEngine : std::uint8_t { kAuto, kPortable, kSse2, kAvx2 };

/// The paper's jitter, as a misaligned template capture (see the file comment).
struct VergenceJitter {
  bool enabled = false;
  int max_dx_px = 2;         ///< |jx| ≤ this
  int max_dy_px = 2;         ///< |jy| ≤ this
  double probability = 1.0;  ///< chance that a left frame's capture is misaligned
};

/// Configuration of the correlator.
struct VergenceConfig {
  int width_px = 320;   ///< sub-sampled image width
  int height_px = 240;  ///< sub-sampled image height
  int template_px = 21;
  std::optional<int> fovea_x;  ///< left column of the fovea; default (W − t + 1)/2 = 150
  std::optional<int> fovea_y;  ///< top row of the fovea; default (H − t + 1)/2 = 110
  VergenceMethod method = VergenceMethod::kCorrelation;
  VergenceJitter jitter;
  VergenceEngine engine = VergenceEngine::kAuto;
};

/// Resources and cycles of the hardware design for one geometry (see the file comment).
struct VergenceCosts {
  int positions_x = 0;                ///< W − t + 1 (300)
  int positions_y = 0;                ///< H − t + 1 (220)
  std::int64_t positions = 0;         ///< 66'000
  std::int64_t macs_per_frame = 0;    ///< positions · t² (29'106'000)
  int multipliers_9x9 = 0;            ///< t (21): one per template row
  int multiplier_blocks_18x18 = 0;    ///< ⌈t/2⌉ (11)
  int line_buffers = 0;               ///< t (21)
  int line_buffer_bits = 0;           ///< t · W · 8 (53'760)
  int template_bits = 0;              ///< 2 banks · t² · 8 (7'056)
  int ram_bits = 0;                   ///< line buffers + template (60'816)
  int m9k_blocks = 0;                 ///< 11 + 6 = 17
  int product_bits = 0;               ///< 16
  int column_sum_bits = 0;            ///< t products: 21
  int accumulator_bits = 0;           ///< t² products: 25
  int registers_estimate = 0;         ///< flip-flops outside the RAM and DSP blocks
  int les_estimate = 0;               ///< logic elements
  int cycles_per_position = 0;        ///< t (21)
  std::int64_t cycles_per_row = 0;    ///< busy cycles a sub-sampled row: positions_x · t (6'300)
  std::int64_t cycles_per_frame = 0;  ///< positions · t (1'386'000)
  int result_latency_cycles = 0;      ///< last needed pixel → result register (35)
};

/// The costs of the design for a W × H image and a t × t template. Requires 1 ≤ t ≤ W, H and
/// W ≤ 1024 (the M9K packing), as VergenceCorrelator checks.
constexpr VergenceCosts vergence_costs(int width_px, int height_px, int template_px) {
  VergenceCosts c;
  const int t = template_px;
  c.positions_x = width_px - t + 1;
  c.positions_y = height_px - t + 1;
  c.positions = std::int64_t{c.positions_x} * c.positions_y;
  c.macs_per_frame = c.positions * t * t;
  c.multipliers_9x9 = t;
  c.multiplier_blocks_18x18 = (t + 1) / 2;
  c.line_buffers = t;
  c.line_buffer_bits = t * width_px * 8;
  c.template_bits = 2 * t * t * 8;
  c.ram_bits = c.line_buffer_bits + c.template_bits;
  // M9K modes 256×36, 512×18, 1K×9: lanes of 9 bits a block by depth.
  const auto lanes = [](int depth) { return depth <= 256 ? 4 : depth <= 512 ? 2 : 1; };
  const int line_lanes = lanes(width_px);
  const int template_lanes = lanes(2 * t);
  c.m9k_blocks = (t + line_lanes - 1) / line_lanes + (t + template_lanes - 1) / template_lanes;
  const auto bits = [](std::int64_t v) {
    int b = 0;
    while (v > 0) {
      ++b;
      v >>= 1;
    }
    return b;
  };
  c.product_bits = 16;
  c.column_sum_bits = bits(std::int64_t{t} * 255 * 255);
  c.accumulator_bits = bits(std::int64_t{t} * t * 255 * 255);
  // Registers: the chain's held column (8t), the adder-tree pipeline (each level's sums, one bit
  // wider than the level before), accumulator, best score and result score (3 × acc), positions
  // and results (x, y, dx, dy: 4 × 10), the capture window and control (≈ 60).
  int tree_bits = 0;
  for (int n = t, w = c.product_bits + 1; n > 1; n = (n + 1) / 2, ++w)
    tree_bits += (n / 2) * w + (n % 2) * (w - 1);
  c.registers_estimate = 8 * t + tree_bits + 3 * c.accumulator_bits + 40 + 60;
  // LEs: an adder bit or a register bit each (packed together where they meet), the comparator,
  // counters and the capture/control logic (≈ 250).
  c.les_estimate = tree_bits + c.registers_estimate / 2 + 2 * c.accumulator_bits + 250;
  c.cycles_per_position = t;
  c.cycles_per_row = std::int64_t{c.positions_x} * t;
  c.cycles_per_frame = c.positions * t;
  // Shift read 1, chain write 1, t column reads, M9K read 2, multiplier 2, adder tree
  // ⌈log2 t⌉, accumulate 1, compare 1, result register 1.
  int tree_levels = 0;
  for (int n = t; n > 1; n = (n + 1) / 2)
    ++tree_levels;
  c.result_latency_cycles = 1 + 1 + t + 2 + 2 + tree_levels + 1 + 1 + 1;
  return c;
}

/// The default design's figures: 320 × 240, 21 × 21.
inline constexpr VergenceCosts kVergenceCosts = vergence_costs(320, 240, 21);

/// How the design sits in the stream timing (core clock period given; 5 ns = 200 MHz).
struct VergenceStreamTiming {
  Cycles row_budget_cycles;    ///< whole core cycles in 2 camera lines (26'133 at 200 MHz)
  Cycles pixel_budget_cycles;  ///< whole core cycles between sub-sampled pixels, 4 PCLK (33)
  bool keeps_up = false;       ///< cycles_per_position ≤ pixel budget (so rows keep up too)
  /// Capture tick of the right frame → result out, without the CDC FIFO the wrapper adds: the
  /// sub-sampler emits pixel (W−1, H−1) 1 PCLK after byte 2·(2W) − 2 of camera row 2H − 1
  /// (byte 1278 of row 479), then result_latency_cycles core cycles: 31'348'384'117 ps at 200 MHz.
  Tick result_offset_ticks = 0;
};

/// The stream timing for `costs` on the camera `timing` (2W × 2H YUYV) and a core clock.
/// Throws SimError unless the camera image is twice the correlator's in each direction and the
/// core period is positive.
VergenceStreamTiming vergence_stream_timing(const Ov7670Timing& timing,
                                            const VergenceConfig& config,
                                            Tick core_period_ticks = 5'000);

/// One vergence result: the template of left frame `template_frame` searched in right frame
/// `search_frame`.
struct VergenceResult {
  std::uint32_t template_frame = 0;
  std::uint32_t search_frame = 0;
  bool template_good = true;  ///< the left frame had no sync error (end_left_frame)
  bool search_good = true;    ///< the right frame had none (set by end_right_frame)
  VergenceMethod method = VergenceMethod::kCorrelation;
  int x = 0;                      ///< best window's left column in the right image
  int y = 0;                      ///< best window's top row
  int dx = 0;                     ///< x − fovea_x
  int dy = 0;                     ///< y − fovea_y
  std::uint32_t correlation = 0;  ///< eq. 2's Σ T·R at (x, y) (both methods)
  double score = 0.0;             ///< eq. 2: = correlation; eq. 1: r at (x, y), in [−1, 1]
  int jitter_dx = 0;              ///< template capture offset used (0 without jitter)
  int jitter_dy = 0;
};

/// The streaming vergence correlator (see the file comment).
class VergenceCorrelator {
 public:
  /// Throws SimError for a template outside 1..64 px or larger than the image, an image wider
  /// than 1024 px, a fovea outside the image, a bad jitter range or probability, or jitter
  /// enabled without a random stream.
  explicit VergenceCorrelator(const VergenceConfig& config,
                              std::optional<RandomStream> jitter_stream = std::nullopt);

  [[nodiscard]] const VergenceConfig& config() const { return config_; }
  [[nodiscard]] int fovea_x() const { return fovea_x_; }
  [[nodiscard]] int fovea_y() const { return fovea_y_; }
  [[nodiscard]] const VergenceCosts& costs() const { return costs_; }
  /// The host code path in use (kAuto resolved).
  [[nodiscard]] VergenceEngine engine() const { return engine_; }

  /// Left eye: starts frame `frame` (draws this frame's jitter offsets when enabled).
  void begin_left_frame(std::uint32_t frame);
  /// Left eye: pixels of the sub-sampled image; those inside the fovea window fill the template.
  void push_left(const YRun& run);
  /// Left eye: the frame ended; `good` is the sync extractor's verdict (stored with a template
  /// completed in it).
  void end_left_frame(bool good);

  /// Right eye: starts frame `frame` and latches the latest complete template (none: no search).
  void begin_right_frame(std::uint32_t frame);
  /// Right eye: pixels of the sub-sampled image. Returns true when this run completed the
  /// frame's search (it held the last needed pixel); result() then holds it.
  bool push_right(const YRun& run);
  /// Right eye: the frame ended; sets the result's search_good.
  void end_right_frame(bool good);

  /// The latest result (none before the first).
  [[nodiscard]] const std::optional<VergenceResult>& result() const { return result_; }
  /// Results produced so far.
  [[nodiscard]] std::uint64_t results() const { return results_; }
  /// Right frames that began without a complete template.
  [[nodiscard]] std::uint64_t frames_without_template() const { return frames_without_template_; }
  /// Searched right frames that ended before their last needed pixel (no result).
  [[nodiscard]] std::uint64_t searches_incomplete() const { return searches_incomplete_; }
  /// Left frames that ended before their fovea was complete.
  [[nodiscard]] std::uint64_t templates_incomplete() const { return templates_incomplete_; }

 private:
  struct Template {
    std::vector<std::uint8_t> pixels;  // t × t, row-major
    std::uint32_t frame = 0;
    bool good = true;
    int jitter_dx = 0;
    int jitter_dy = 0;
  };
  // One output row of window positions (window top row y): scores and argmax update.
  void search_row(int y);
  void finish_search();
  void correlate_row(int y);

  VergenceConfig config_;
  VergenceCosts costs_;
  VergenceEngine engine_;
  int t_;
  int width_;
  int height_;
  int fovea_x_;
  int fovea_y_;
  int pairs_;   // ⌈t/2⌉ tap pairs a template row
  int padded_;  // positions a row computed (positions_x rounded up to 8, one AVX2 vector)
  int stride_;  // uint32 pair words a ring row
  std::optional<RandomStream> rng_;

  // Left side: the template being captured in the current left frame.
  Template capture_;
  int capture_x_ = 0;  // window origin in this frame (jitter included)
  int capture_y_ = 0;
  bool capture_done_ = false;
  bool left_open_ = false;
  Template latest_;  // the latest complete template (when has_latest_)
  bool has_latest_ = false;

  // Right side.
  std::uint32_t right_frame_ = 0;
  bool searching_ = false;
  bool result_pending_ = false;         // result_ belongs to the open right frame
  Template active_;                     // the latched template
  std::vector<std::uint32_t> weights_;  // t × pairs_ tap pairs T(2k, j) | T(2k+1, j) << 16
  std::int64_t sum_t_ = 0;
  std::int64_t d_t_ = 0;  // n·ΣT² − (ΣT)²
  // The model's row store: t + 1 slots (right row r in slot r mod (t + 1)), so that the row
  // leaving the window is still there when the next one completes (eq. 1's column sums).
  int slots_ = 0;
  std::vector<std::uint8_t> ring_y_;       // slots × (W + padding) pixels
  std::vector<std::uint32_t> ring_pairs_;  // slots × stride_: R(x) | R(x+1) << 16
  std::vector<std::int32_t> scores_;       // padded_ positions of one row
  std::vector<std::uint32_t> col_sum_;     // eq. 1: Σ_j R and Σ_j R² per column
  std::vector<std::uint32_t> col_sq_;
  int col_sums_row_ = -2;  // the window row the column sums are for
  int best_x_ = 0;
  int best_y_ = 0;
  std::int64_t best_c_ = -1;  // eq. 2 best score; eq. 1: ΣfT at the best
  std::int64_t best_n_ = 0;   // eq. 1: N and D_f at the best
  std::int64_t best_d_ = 0;
  bool best_set_ = false;

  std::optional<VergenceResult> result_;
  std::uint64_t results_ = 0;
  std::uint64_t frames_without_template_ = 0;
  std::uint64_t searches_incomplete_ = 0;
  std::uint64_t templates_incomplete_ = 0;
};

}  // namespace bunnysim
