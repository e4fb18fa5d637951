#include "sim/fpga/vergence_correlator.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "sim/core/error.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define BUNNYSIM_VERGENCE_X86 1
#endif

namespace bunnysim {
namespace {

[[noreturn]] void bad(const std::string& what) {
  ErrorContext context;
  context.component = "vergence_correlator";
  throw SimError("vergence correlator: " + what, context);
}

// Window positions are computed in SIMD vectors of 4 (SSE2) or 8 (AVX2) positions; a row's
// positions are padded to a multiple of 8 so that both engines run whole vectors (300 → 304).
constexpr int kPadPositions = 8;
// A row's vectors run in blocks of at most kMaxBlock* vectors, of balanced sizes (38 AVX2
// vectors: 13, 13, 12): one accumulator register a vector, so a block's sums stay in registers
// over all t · ⌈t/2⌉ tap pairs. AVX2: 13 accumulators, the broadcast tap pair and one product
// (15 of the 16 ymm registers; the loads fold into vpmaddwd). SSE2's pmaddwd overwrites its
// operand and cannot fold unaligned loads, so it needs more scratch registers: 8 (measured
// fastest of 6..13 on the 320-px row).
constexpr int kMaxBlockAvx2 = 13;
constexpr int kMaxBlockSse2 = 8;

__extension__ using U128 = unsigned __int128;

// Portable engine, from the pixels: out[x] = Σ_j Σ_i T(i, j) · R_j(x + i) for x < positions.
void correlate_portable(const std::uint8_t* const* rows, const std::uint8_t* tmpl, int t,
                        int positions, std::int32_t* out) {
  std::fill(out, out + positions, 0);
  for (int j = 0; j < t; ++j) {
    const std::uint8_t* r = rows[j];
    for (int i = 0; i < t; ++i) {
      const std::int32_t w = tmpl[j * t + i];
      const std::uint8_t* ri = r + i;
      for (int x = 0; x < positions; ++x)
        out[x] += w * std::int32_t{ri[x]};
    }
  }
}

// The first maximum of c[0 .. n) if it is above `above`, else −1 (eq. 2's argmax step).
int first_max_portable(const std::int32_t* c, int n, std::int32_t above) {
  int bx = -1;
  for (int x = 0; x < n; ++x) {
    if (c[x] > above) {
      above = c[x];
      bx = x;
    }
  }
  return bx;
}

// The pair words of one complete row: P(x) = R(x) | R(x+1) << 16 for x < W, with R(W) = 0.
void build_pair_words(const std::uint8_t* row, int width, std::uint32_t* pw) {
  int x = 0;
#if defined(BUNNYSIM_VERGENCE_X86)
  // 16 words at a time from R(x .. x+16) (all inside the row): zero-extend to 16 bits and
  // interleave R(x + m) with R(x + m + 1).
  const __m128i zero = _mm_setzero_si128();
  for (; x + 16 < width; x += 16) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x + 1));
    const __m128i a_lo = _mm_unpacklo_epi8(a, zero);
    const __m128i a_hi = _mm_unpackhi_epi8(a, zero);
    const __m128i b_lo = _mm_unpacklo_epi8(b, zero);
    const __m128i b_hi = _mm_unpackhi_epi8(b, zero);
    auto* out = reinterpret_cast<__m128i*>(pw + x);
    _mm_storeu_si128(out, _mm_unpacklo_epi16(a_lo, b_lo));
    _mm_storeu_si128(out + 1, _mm_unpackhi_epi16(a_lo, b_lo));
    _mm_storeu_si128(out + 2, _mm_unpacklo_epi16(a_hi, b_hi));
    _mm_storeu_si128(out + 3, _mm_unpackhi_epi16(a_hi, b_hi));
  }
#endif
  for (; x < width - 1; ++x)
    pw[x] = std::uint32_t{row[x]} | std::uint32_t{row[x + 1]} << 16U;
  pw[width - 1] = row[width - 1];
}

#if defined(BUNNYSIM_VERGENCE_X86)
// SIMD engines on the pair words P(x) = R(x) | R(x+1) << 16 and the tap pairs
// W(k) = T(2k) | T(2k+1) << 16: one pmaddwd gives, for 4 (8) consecutive positions,
// R(x+2k)·T(2k) + R(x+2k+1)·T(2k+1). Operands are 0..255 in signed 16-bit lanes, so the
// products and their sums (≤ t² · 255² < 2^31) are exact.
//
// One block: B vectors from position x0 (the loops over b are unrolled, so acc[] is held in
// registers; the loads fold into pmaddwd). Per tap pair: one broadcast, B pmaddwd, B adds.
using BlockFn = void (*)(const std::uint32_t* const* rows, const std::uint32_t* weights, int t,
                         int pairs, int x0, std::int32_t* out);

template <int B>
void sse2_block(const std::uint32_t* const* rows, const std::uint32_t* weights, int t, int pairs,
                int x0, std::int32_t* out) {
  __m128i acc[B];
#pragma GCC unroll 16
  for (int b = 0; b < B; ++b)
    acc[b] = _mm_setzero_si128();
  for (int j = 0; j < t; ++j) {
    const std::uint32_t* r = rows[j] + x0;
    const std::uint32_t* w = weights + j * pairs;
    for (int k = 0; k < pairs; ++k) {
      const __m128i wk = _mm_set1_epi32(static_cast<int>(w[k]));
      const std::uint32_t* p = r + 2 * k;
#pragma GCC unroll 16
      for (int b = 0; b < B; ++b) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 4 * b));
        acc[b] = _mm_add_epi32(acc[b], _mm_madd_epi16(v, wk));
      }
    }
  }
#pragma GCC unroll 16
  for (int b = 0; b < B; ++b)
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + x0 + 4 * b), acc[b]);
}

template <int B>
__attribute__((target("avx2"))) void avx2_block(const std::uint32_t* const* rows,
                                                const std::uint32_t* weights, int t, int pairs,
                                                int x0, std::int32_t* out) {
  __m256i acc[B];
#pragma GCC unroll 16
  for (int b = 0; b < B; ++b)
    acc[b] = _mm256_setzero_si256();
  for (int j = 0; j < t; ++j) {
    const std::uint32_t* r = rows[j] + x0;
    const std::uint32_t* w = weights + j * pairs;
    for (int k = 0; k < pairs; ++k) {
      const __m256i wk = _mm256_set1_epi32(static_cast<int>(w[k]));
      const std::uint32_t* p = r + 2 * k;
#pragma GCC unroll 16
      for (int b = 0; b < B; ++b) {
        const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 8 * b));
        acc[b] = _mm256_add_epi32(acc[b], _mm256_madd_epi16(v, wk));
      }
    }
  }
#pragma GCC unroll 16
  for (int b = 0; b < B; ++b)
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + x0 + 8 * b), acc[b]);
}

// The block kernels by size (index B, 1..kMaxBlock*).
constexpr BlockFn kSse2Blocks[kMaxBlockSse2 + 1] = {nullptr,       sse2_block<1>, sse2_block<2>,
                                                    sse2_block<3>, sse2_block<4>, sse2_block<5>,
                                                    sse2_block<6>, sse2_block<7>, sse2_block<8>};
constexpr BlockFn kAvx2Blocks[kMaxBlockAvx2 + 1] = {
    nullptr,        avx2_block<1>,  avx2_block<2>,  avx2_block<3>, avx2_block<4>,
    avx2_block<5>,  avx2_block<6>,  avx2_block<7>,  avx2_block<8>, avx2_block<9>,
    avx2_block<10>, avx2_block<11>, avx2_block<12>, avx2_block<13>};

// A row of `padded` positions in vectors of `lanes`, as balanced blocks of at most
// `max_block` vectors (kernels[1 .. max_block]).
void correlate_blocks(const BlockFn* kernels, int max_block, int lanes,
                      const std::uint32_t* const* rows, const std::uint32_t* weights, int t,
                      int pairs, int padded, std::int32_t* out) {
  const int vectors = padded / lanes;
  const int blocks = (vectors + max_block - 1) / max_block;
  int x0 = 0;
  for (int i = 0; i < blocks; ++i) {
    const int n = vectors / blocks + (i < vectors % blocks ? 1 : 0);
    kernels[n](rows, weights, t, pairs, x0, out);
    x0 += lanes * n;
  }
}

// first_max_portable with the row maximum found 4 (8) lanes at a time; the position is then
// looked up only when the maximum beats `above` (a few rows a frame).
int first_max_sse2(const std::int32_t* c, int n, std::int32_t above) {
  int x = 0;
  std::int32_t m = above;
  if (n >= 4) {
    __m128i mv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c));
    for (x = 4; x + 4 <= n; x += 4) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + x));
      const __m128i gt = _mm_cmpgt_epi32(v, mv);  // SSE2 has no pmaxsd
      mv = _mm_or_si128(_mm_and_si128(gt, v), _mm_andnot_si128(gt, mv));
    }
    alignas(16) std::int32_t lanes[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), mv);
    for (const std::int32_t l : lanes)
      m = std::max(m, l);
  }
  for (; x < n; ++x)
    m = std::max(m, c[x]);
  if (m <= above) return -1;
  return static_cast<int>(std::find(c, c + n, m) - c);
}

__attribute__((target("avx2"))) int first_max_avx2(const std::int32_t* c, int n,
                                                   std::int32_t above) {
  int x = 0;
  std::int32_t m = above;
  if (n >= 8) {
    __m256i mv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c));
    for (x = 8; x + 8 <= n; x += 8)
      mv = _mm256_max_epi32(mv, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + x)));
    __m128i h = _mm_max_epi32(_mm256_castsi256_si128(mv), _mm256_extracti128_si256(mv, 1));
    h = _mm_max_epi32(h, _mm_shuffle_epi32(h, 0x4E));
    h = _mm_max_epi32(h, _mm_shuffle_epi32(h, 0xB1));
    m = std::max(m, _mm_cvtsi128_si32(h));
  }
  for (; x < n; ++x)
    m = std::max(m, c[x]);
  if (m <= above) return -1;
  return static_cast<int>(std::find(c, c + n, m) - c);
}
#endif

VergenceEngine resolve_engine(VergenceEngine wanted) {
#if defined(BUNNYSIM_VERGENCE_X86)
  const bool avx2 = __builtin_cpu_supports("avx2") != 0;
  switch (wanted) {
    case VergenceEngine::kAuto:
      return avx2 ? VergenceEngine::kAvx2 : VergenceEngine::kSse2;
    case VergenceEngine::kAvx2:
      return avx2 ? VergenceEngine::kAvx2 : VergenceEngine::kSse2;
    case VergenceEngine::kSse2:
    case VergenceEngine::kPortable:
      return wanted;
  }
  return VergenceEngine::kSse2;
#else
  (void)wanted;
  return VergenceEngine::kPortable;
#endif
}

// Eq. 1's exact order: is N1/√D1 > N2/√D2 (the common √D_T left out)? A zero D, or a flat
// template (flat_template), scores 0.
bool normalised_greater(std::int64_t n1, std::int64_t d1, std::int64_t n2, std::int64_t d2,
                        bool flat_template) {
  const auto sign = [flat_template](std::int64_t n, std::int64_t d) {
    if (flat_template || d == 0 || n == 0) return 0;
    return n > 0 ? 1 : -1;
  };
  const int s1 = sign(n1, d1);
  const int s2 = sign(n2, d2);
  if (s1 != s2) return s1 > s2;
  if (s1 == 0) return false;
  // Same sign: compare N1²·D2 with N2²·D1 (|N| < 2^41, D < 2^42 for t ≤ 64: < 2^124).
  const auto a1 = static_cast<U128>(n1 < 0 ? -n1 : n1);
  const auto a2 = static_cast<U128>(n2 < 0 ? -n2 : n2);
  const U128 lhs = a1 * a1 * static_cast<U128>(d2);
  const U128 rhs = a2 * a2 * static_cast<U128>(d1);
  return s1 > 0 ? lhs > rhs : lhs < rhs;
}

}  // namespace

VergenceStreamTiming vergence_stream_timing(const Ov7670Timing& timing,
                                            const VergenceConfig& config, Tick core_period_ticks) {
  if (timing.bytes_per_pixel() != 2 || timing.width_px() != 2 * config.width_px ||
      timing.height_px() != 2 * config.height_px) {
    bad("the camera image must be YUYV at twice the correlator's " +
        std::to_string(config.width_px) + "x" + std::to_string(config.height_px) + ", got " +
        std::to_string(timing.width_px()) + "x" + std::to_string(timing.height_px()));
  }
  if (core_period_ticks <= 0) bad("the core clock period must be positive");
  const VergenceCosts costs = vergence_costs(config.width_px, config.height_px, config.template_px);
  VergenceStreamTiming s;
  // A sub-sampled row takes two camera lines; a sub-sampled pixel four PCLK (2 bytes × 2 rows'
  // worth of columns: 4 bytes of the odd row).
  s.row_budget_cycles = Cycles(2 * timing.line_period_ticks() / core_period_ticks);
  s.pixel_budget_cycles = Cycles(4 * timing.pclk_period_ticks() / core_period_ticks);
  s.keeps_up = costs.cycles_per_position <= s.pixel_budget_cycles.count() &&
               costs.cycles_per_row <= s.row_budget_cycles.count();
  s.result_offset_ticks =
      timing.byte_offset_ticks(timing.height_px() - 1, timing.line_bytes() - 2) +
      timing.pclk_period_ticks() + costs.result_latency_cycles * core_period_ticks;
  return s;
}

VergenceCorrelator::VergenceCorrelator(const VergenceConfig& config,
                                       std::optional<RandomStream> jitter_stream)
    : config_(config), rng_(std::move(jitter_stream)) {
  t_ = config.template_px;
  width_ = config.width_px;
  height_ = config.height_px;
  if (t_ < 1 || t_ > 64) bad("template_px must be in 1..64, got " + std::to_string(t_));
  if (width_ < t_ || height_ < t_ || width_ > 1024) {
    bad("the image (" + std::to_string(width_) + "x" + std::to_string(height_) +
        ") must hold the template (" + std::to_string(t_) + " px) and be at most 1024 px wide");
  }
  fovea_x_ = config.fovea_x.value_or((width_ - t_ + 1) / 2);
  fovea_y_ = config.fovea_y.value_or((height_ - t_ + 1) / 2);
  if (fovea_x_ < 0 || fovea_x_ > width_ - t_ || fovea_y_ < 0 || fovea_y_ > height_ - t_) {
    bad("the fovea at (" + std::to_string(fovea_x_) + ", " + std::to_string(fovea_y_) +
        ") must lie inside the image: x in 0.." + std::to_string(width_ - t_) + ", y in 0.." +
        std::to_string(height_ - t_));
  }
  const VergenceJitter& j = config.jitter;
  if (j.max_dx_px < 0 || j.max_dy_px < 0 || j.max_dx_px > width_ || j.max_dy_px > height_) {
    bad("jitter ranges must be in 0..image size, got " + std::to_string(j.max_dx_px) + ", " +
        std::to_string(j.max_dy_px));
  }
  if (!(j.probability >= 0.0 && j.probability <= 1.0)) {
    bad("jitter probability must be in [0, 1], got " + std::to_string(j.probability));
  }
  if (j.enabled && !rng_) bad("jitter is enabled but no random stream was given");

  costs_ = vergence_costs(width_, height_, t_);
  engine_ = resolve_engine(config.engine);
  pairs_ = (t_ + 1) / 2;
  padded_ = (costs_.positions_x + kPadPositions - 1) / kPadPositions * kPadPositions;
  stride_ = padded_ + 2 * pairs_ + 8;

  const auto n = static_cast<std::size_t>(t_);
  const auto w = static_cast<std::size_t>(width_);
  capture_.pixels.assign(n * n, 0);
  latest_.pixels.assign(n * n, 0);
  active_.pixels.assign(n * n, 0);
  weights_.assign(n * static_cast<std::size_t>(pairs_), 0);
  slots_ = t_ + 1;
  const auto slots = static_cast<std::size_t>(slots_);
  ring_y_.assign(slots * (w + static_cast<std::size_t>(padded_)), 0);
  ring_pairs_.assign(slots * static_cast<std::size_t>(stride_), 0);
  scores_.assign(static_cast<std::size_t>(padded_), 0);
  col_sum_.assign(w, 0);
  col_sq_.assign(w, 0);
}

void VergenceCorrelator::begin_left_frame(std::uint32_t frame) {
  if (left_open_ && !capture_done_) ++templates_incomplete_;
  left_open_ = true;
  capture_done_ = false;
  capture_.frame = frame;
  capture_.good = true;
  int jx = 0;
  int jy = 0;
  if (config_.jitter.enabled) {
    // Always three draws a frame, so the sequence does not depend on the probability.
    const auto draw = [this](int k) {
      return static_cast<int>(std::floor(rng_->uniform() * (2 * k + 1))) - k;
    };
    const double u = rng_->uniform();
    jx = draw(config_.jitter.max_dx_px);
    jy = draw(config_.jitter.max_dy_px);
    if (u >= config_.jitter.probability) {
      jx = 0;
      jy = 0;
    }
  }
  capture_x_ = std::clamp(fovea_x_ + jx, 0, width_ - t_);
  capture_y_ = std::clamp(fovea_y_ + jy, 0, height_ - t_);
  capture_.jitter_dx = capture_x_ - fovea_x_;
  capture_.jitter_dy = capture_y_ - fovea_y_;
}

void VergenceCorrelator::push_left(const YRun& run) {
  if (!left_open_ || capture_done_) return;
  const int row = run.out_row - capture_y_;
  if (row < 0 || row >= t_) return;
  const int lo = std::max(run.first_x, capture_x_);
  const int hi = std::min(run.first_x + static_cast<int>(run.y.size()), capture_x_ + t_);
  if (lo >= hi) return;
  std::memcpy(capture_.pixels.data() + row * t_ + (lo - capture_x_),
              run.y.data() + (lo - run.first_x), static_cast<std::size_t>(hi - lo));
  // The window's last pixel completes the template (a bad frame may leave stale pixels).
  if (row == t_ - 1 && hi == capture_x_ + t_) {
    capture_done_ = true;
    latest_.pixels = capture_.pixels;  // same size: no allocation
    latest_.frame = capture_.frame;
    latest_.good = true;
    latest_.jitter_dx = capture_.jitter_dx;
    latest_.jitter_dy = capture_.jitter_dy;
    has_latest_ = true;
  }
}

void VergenceCorrelator::end_left_frame(bool good) {
  if (!left_open_) return;
  if (capture_done_) {
    latest_.good = good;
  } else {
    ++templates_incomplete_;
  }
  left_open_ = false;
}

void VergenceCorrelator::begin_right_frame(std::uint32_t frame) {
  if (searching_ && !result_pending_) ++searches_incomplete_;
  right_frame_ = frame;
  result_pending_ = false;
  best_set_ = false;
  col_sums_row_ = -2;
  if (!has_latest_) {
    searching_ = false;
    ++frames_without_template_;
    return;
  }
  searching_ = true;
  active_.pixels = latest_.pixels;
  active_.frame = latest_.frame;
  active_.good = latest_.good;
  active_.jitter_dx = latest_.jitter_dx;
  active_.jitter_dy = latest_.jitter_dy;
  // Tap pairs and the template's sums for eq. 1.
  std::int64_t s = 0;
  std::int64_t ss = 0;
  for (int j = 0; j < t_; ++j) {
    const std::uint8_t* row = active_.pixels.data() + j * t_;
    for (int k = 0; k < pairs_; ++k) {
      const std::uint32_t lo = row[2 * k];
      const std::uint32_t hi = 2 * k + 1 < t_ ? row[2 * k + 1] : 0U;
      weights_[static_cast<std::size_t>(j * pairs_ + k)] = lo | hi << 16U;
    }
    for (int i = 0; i < t_; ++i) {
      s += row[i];
      ss += std::int64_t{row[i]} * row[i];
    }
  }
  sum_t_ = s;
  d_t_ = std::int64_t{t_} * t_ * ss - s * s;
}

bool VergenceCorrelator::push_right(const YRun& run) {
  const int r = run.out_row;
  if (r < 0 || r >= height_) return false;
  const int lo = std::max(run.first_x, 0);
  const int hi = std::min(run.first_x + static_cast<int>(run.y.size()), width_);
  if (lo >= hi) return false;
  const int slot = r % slots_;
  const std::size_t ring_w = static_cast<std::size_t>(width_ + padded_);
  std::uint8_t* dst = ring_y_.data() + static_cast<std::size_t>(slot) * ring_w;
  std::memcpy(dst + lo, run.y.data() + (lo - run.first_x), static_cast<std::size_t>(hi - lo));
  if (hi != width_) return false;  // the row completes with its last pixel

  // Row r complete: its pair words, then the window row whose last row it is.
  std::uint32_t* pw = ring_pairs_.data() + static_cast<std::size_t>(slot) * stride_;
  build_pair_words(dst, width_, pw);
  const int y = r - (t_ - 1);
  if (!searching_ || y < 0 || y >= costs_.positions_y) return false;
  search_row(y);
  if (y != costs_.positions_y - 1) return false;
  finish_search();
  return true;
}

void VergenceCorrelator::end_right_frame(bool good) {
  if (result_pending_) {
    result_->search_good = good;
  } else if (searching_) {
    ++searches_incomplete_;
  }
  searching_ = false;
  result_pending_ = false;
}

void VergenceCorrelator::correlate_row(int y) {
  const std::uint32_t* pair_rows[64];
  const std::uint8_t* pixel_rows[64];
  const std::size_t ring_w = static_cast<std::size_t>(width_ + padded_);
  for (int j = 0; j < t_; ++j) {
    const auto slot = static_cast<std::size_t>((y + j) % slots_);
    pair_rows[j] = ring_pairs_.data() + slot * static_cast<std::size_t>(stride_);
    pixel_rows[j] = ring_y_.data() + slot * ring_w;
  }
  switch (engine_) {
#if defined(BUNNYSIM_VERGENCE_X86)
    case VergenceEngine::kAvx2:
      correlate_blocks(kAvx2Blocks, kMaxBlockAvx2, 8, pair_rows, weights_.data(), t_, pairs_,
                       padded_, scores_.data());
      return;
    case VergenceEngine::kSse2:
      correlate_blocks(kSse2Blocks, kMaxBlockSse2, 4, pair_rows, weights_.data(), t_, pairs_,
                       padded_, scores_.data());
      return;
#endif
    default:
      correlate_portable(pixel_rows, active_.pixels.data(), t_, costs_.positions_x, scores_.data());
      return;
  }
}

void VergenceCorrelator::search_row(int y) {
  correlate_row(y);
  const int px = costs_.positions_x;
  const std::int32_t* c = scores_.data();
  if (config_.method == VergenceMethod::kCorrelation) {
    // First maximum in raster order: strictly greater only.
    const std::int32_t above = best_set_ ? static_cast<std::int32_t>(best_c_) : -1;
    int bx = -1;
    switch (engine_) {
#if defined(BUNNYSIM_VERGENCE_X86)
      case VergenceEngine::kAvx2:
        bx = first_max_avx2(c, px, above);
        break;
      case VergenceEngine::kSse2:
        bx = first_max_sse2(c, px, above);
        break;
#endif
      default:
        bx = first_max_portable(c, px, above);
        break;
    }
    if (bx >= 0) {
      best_c_ = c[bx];
      best_x_ = bx;
      best_y_ = y;
      best_set_ = true;
    }
    return;
  }

  // Eq. 1: column sums of R and R² over the window rows (updated by the entering and leaving
  // rows when the window moves down by one row, else summed afresh), then sliding window sums.
  const std::size_t ring_w = static_cast<std::size_t>(width_ + padded_);
  const auto row_at = [&](int r) {
    return ring_y_.data() + static_cast<std::size_t>(r % slots_) * ring_w;
  };
  std::uint32_t* cs = col_sum_.data();
  std::uint32_t* cq = col_sq_.data();
  if (col_sums_row_ == y - 1) {
    const std::uint8_t* in = row_at(y + t_ - 1);
    const std::uint8_t* out = row_at(y - 1);
    for (int x = 0; x < width_; ++x) {
      const std::uint32_t a = in[x];
      const std::uint32_t b = out[x];
      cs[x] = cs[x] + a - b;
      cq[x] = cq[x] + a * a - b * b;
    }
  } else {
    std::fill(col_sum_.begin(), col_sum_.end(), 0U);
    std::fill(col_sq_.begin(), col_sq_.end(), 0U);
    for (int j = 0; j < t_; ++j) {
      const std::uint8_t* row = row_at(y + j);
      for (int x = 0; x < width_; ++x) {
        const std::uint32_t v = row[x];
        cs[x] += v;
        cq[x] += v * v;
      }
    }
  }
  col_sums_row_ = y;

  const std::int64_t n = std::int64_t{t_} * t_;
  const bool flat_template = d_t_ == 0;
  std::int64_t sf = 0;
  std::int64_t sff = 0;
  for (int i = 0; i < t_; ++i) {
    sf += cs[i];
    sff += cq[i];
  }
  for (int x = 0; x < px; ++x) {
    if (x > 0) {
      sf += std::int64_t{cs[x + t_ - 1]} - cs[x - 1];
      sff += std::int64_t{cq[x + t_ - 1]} - cq[x - 1];
    }
    const std::int64_t num = n * c[x] - sum_t_ * sf;
    const std::int64_t den = n * sff - sf * sf;
    // Most positions lose clearly: a non-positive N against a positive best, or a square
    // ratio N²/D far (beyond double rounding, 1e-9) below the best's. Close calls are decided
    // exactly.
    if (best_set_ && best_n_ > 0 && den > 0) {
      if (num <= 0) continue;
      const double lhs =
          static_cast<double>(num) * static_cast<double>(num) * static_cast<double>(best_d_);
      const double rhs =
          static_cast<double>(best_n_) * static_cast<double>(best_n_) * static_cast<double>(den);
      if (lhs < rhs * (1.0 - 1e-9)) continue;
    }
    if (!best_set_ || normalised_greater(num, den, best_n_, best_d_, flat_template)) {
      best_n_ = num;
      best_d_ = den;
      best_c_ = c[x];
      best_x_ = x;
      best_y_ = y;
      best_set_ = true;
    }
  }
}

void VergenceCorrelator::finish_search() {
  VergenceResult r;
  r.template_frame = active_.frame;
  r.search_frame = right_frame_;
  r.template_good = active_.good;
  r.search_good = true;
  r.method = config_.method;
  r.x = best_x_;
  r.y = best_y_;
  r.dx = best_x_ - fovea_x_;
  r.dy = best_y_ - fovea_y_;
  r.correlation = static_cast<std::uint32_t>(best_c_);
  if (config_.method == VergenceMethod::kCorrelation) {
    r.score = static_cast<double>(best_c_);
  } else if (d_t_ == 0 || best_d_ == 0) {
    r.score = 0.0;
  } else {
    r.score = static_cast<double>(best_n_) /
              std::sqrt(static_cast<double>(best_d_) * static_cast<double>(d_t_));
  }
  r.jitter_dx = active_.jitter_dx;
  r.jitter_dy = active_.jitter_dy;
  result_ = r;
  result_pending_ = true;
  ++results_;
}

}  // namespace bunnysim
