// Vergence correlator (paper §II.B, eqs. 1 and 2; docs/fpga.md, "Vergence correlator") against
// plain whole-image references, cv::matchTemplate (TM_CCORR for eq. 2, TM_CCOEFF_NORMED for
// eq. 1: eq. 1 with sample standard deviations is Pearson's r, which is what TM_CCOEFF_NORMED
// computes), images shifted by a known (dx, dy), the stream timing and the jitter option.
#include "sim/fpga/vergence_correlator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "sim/core/error.h"
#include "sim/fpga/camera_stream.h"
#include "sim/fpga/luma_subsampler.h"
#include "sim/fpga/sync_extractor.h"

namespace bunnysim {
namespace {

constexpr int kW = 320;
constexpr int kH = 240;
constexpr int kT = 21;
constexpr int kFx = 150;  // the centred fovea (derivation in vergence_correlator.h)
constexpr int kFy = 110;

using Image = std::vector<std::uint8_t>;  // kW × kH, row-major

Image random_image(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  Image im(static_cast<std::size_t>(kW * kH));
  for (auto& p : im)
    p = static_cast<std::uint8_t>(byte(rng));
  return im;
}

// A texture of textures/ in grey (cv::COLOR_BGR2GRAY), 512 × 512.
cv::Mat texture_grey(const std::string& name) {
  const cv::Mat bgr = cv::imread(std::string(BUNNYSIM_SOURCE_DIR) + "/textures/" + name);
  if (bgr.empty()) return {};
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// The 320 × 240 crop of `tex` whose top-left pixel is tex(ox, oy).
Image crop(const cv::Mat& tex, int ox, int oy) {
  Image im(static_cast<std::size_t>(kW * kH));
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x)
      im[static_cast<std::size_t>(y * kW + x)] = tex.at<std::uint8_t>(oy + y, ox + x);
  }
  return im;
}

cv::Mat as_mat(const Image& im) {
  return cv::Mat(kH, kW, CV_8U, const_cast<std::uint8_t*>(im.data())).clone();
}

std::uint8_t at(const Image& im, int x, int y) {
  return im[static_cast<std::size_t>(y * kW + x)];
}

struct Argmax {
  int x = -1;
  int y = -1;
  std::int64_t correlation = 0;
  double score = 0.0;
};

// Eq. 2 in plain integer loops over the whole right image; first maximum in raster order.
Argmax reference_eq2(const Image& left, const Image& right, int fx = kFx, int fy = kFy) {
  Argmax best;
  best.correlation = -1;
  for (int y = 0; y + kT <= kH; ++y) {
    for (int x = 0; x + kT <= kW; ++x) {
      std::int64_t c = 0;
      for (int j = 0; j < kT; ++j) {
        for (int i = 0; i < kT; ++i)
          c += std::int64_t{at(left, fx + i, fy + j)} * at(right, x + i, y + j);
      }
      if (c > best.correlation) best = {x, y, c, static_cast<double>(c)};
    }
  }
  return best;
}

// Eq. 1 literally, in double: (1/(n−1)) Σ (f − f̄)(t − t̄) / (σ_f σ_t), σ with 1/(n−1); a flat
// window scores 0. First maximum in raster order.
Argmax reference_eq1(const Image& left, const Image& right) {
  const int n = kT * kT;
  double t_mean = 0.0;
  for (int j = 0; j < kT; ++j) {
    for (int i = 0; i < kT; ++i)
      t_mean += at(left, kFx + i, kFy + j);
  }
  t_mean /= n;
  double t_var = 0.0;
  for (int j = 0; j < kT; ++j) {
    for (int i = 0; i < kT; ++i) {
      const double d = at(left, kFx + i, kFy + j) - t_mean;
      t_var += d * d;
    }
  }
  const double sigma_t = std::sqrt(t_var / (n - 1));
  Argmax best;
  bool first = true;
  for (int y = 0; y + kT <= kH; ++y) {
    for (int x = 0; x + kT <= kW; ++x) {
      double f_mean = 0.0;
      for (int j = 0; j < kT; ++j) {
        for (int i = 0; i < kT; ++i)
          f_mean += at(right, x + i, y + j);
      }
      f_mean /= n;
      double cross = 0.0;
      double f_var = 0.0;
      for (int j = 0; j < kT; ++j) {
        for (int i = 0; i < kT; ++i) {
          const double df = at(right, x + i, y + j) - f_mean;
          cross += df * (at(left, kFx + i, kFy + j) - t_mean);
          f_var += df * df;
        }
      }
      const double sigma_f = std::sqrt(f_var / (n - 1));
      const double c =
          sigma_f == 0.0 || sigma_t == 0.0 ? 0.0 : cross / (n - 1) / (sigma_f * sigma_t);
      if (first || c > best.score) {
        best = {x, y, 0, c};
        first = false;
      }
    }
  }
  return best;
}

// cv::matchTemplate + cv::minMaxLoc on the same 8-bit data.
cv::Point opencv_argmax(const Image& left, const Image& right, int method) {
  const cv::Mat r = as_mat(right);
  const cv::Mat tmpl = as_mat(left)(cv::Rect(kFx, kFy, kT, kT)).clone();
  cv::Mat res;
  cv::matchTemplate(r, tmpl, res, method);
  cv::Point max_loc;
  cv::minMaxLoc(res, nullptr, nullptr, nullptr, &max_loc);
  return max_loc;
}

// How a frame's rows are cut into YRuns.
enum class Split { kRows, kRandom, kPixels };

// Feeds frames to a correlator as YRuns cut by `split`, and records which right run (its index,
// row and last pixel) made push_right() return true.
struct Feeder {
  Split split = Split::kRows;
  std::mt19937 rng{7};
  int right_runs = 0;   // runs pushed in the last right frame
  int result_run = -1;  // the run that completed the search (its index)
  int result_row = -1;  // its row and its last pixel
  int result_last_x = -1;

  template <class F>
  void for_runs(const Image& im, std::uint32_t frame, int row, F&& f) {
    const std::uint8_t* p = im.data() + static_cast<std::size_t>(row * kW);
    int x = 0;
    while (x < kW) {
      int len = kW;
      if (split == Split::kPixels) len = 1;
      if (split == Split::kRandom) len = std::uniform_int_distribution<int>(1, 80)(rng);
      len = std::min(len, kW - x);
      f(YRun{frame, row, x, std::span<const std::uint8_t>(p + x, static_cast<std::size_t>(len))});
      x += len;
    }
  }
  void left_row(VergenceCorrelator& c, const Image& im, std::uint32_t frame, int row) {
    for_runs(im, frame, row, [&](const YRun& r) { c.push_left(r); });
  }
  void right_row(VergenceCorrelator& c, const Image& im, std::uint32_t frame, int row) {
    for_runs(im, frame, row, [&](const YRun& r) {
      if (c.push_right(r)) {
        EXPECT_EQ(result_run, -1) << "a second result in one frame";
        result_run = right_runs;
        result_row = r.out_row;
        result_last_x = r.first_x + static_cast<int>(r.y.size()) - 1;
      }
      ++right_runs;
    });
  }
  // Left frame `frame` then right frame frame + 1, whole frames one after the other.
  void left_then_right(VergenceCorrelator& c, const Image& left, const Image& right,
                       std::uint32_t frame = 0) {
    c.begin_left_frame(frame);
    for (int r = 0; r < kH; ++r)
      left_row(c, left, frame, r);
    c.end_left_frame(true);
    c.begin_right_frame(frame + 1);
    right_runs = 0;
    result_run = -1;
    for (int r = 0; r < kH; ++r)
      right_row(c, right, frame + 1, r);
    c.end_right_frame(true);
  }
};

VergenceResult run_once(const Image& left, const Image& right, VergenceConfig cfg,
                        Split split = Split::kRows) {
  VergenceCorrelator c(cfg);
  Feeder f;
  f.split = split;
  f.left_then_right(c, left, right);
  EXPECT_TRUE(c.result().has_value());
  return c.result().value_or(VergenceResult{});
}

VergenceConfig eq2_config(VergenceEngine engine = VergenceEngine::kAuto) {
  VergenceConfig cfg;
  cfg.method = VergenceMethod::kCorrelation;
  cfg.engine = engine;
  return cfg;
}

VergenceConfig eq1_config(VergenceEngine engine = VergenceEngine::kAuto) {
  VergenceConfig cfg = eq2_config(engine);
  cfg.method = VergenceMethod::kNormalised;
  return cfg;
}

// ---- resources and timing ---------------------------------------------------------------

// The figures of docs/fpga.md, derived by hand from the design (vergence_correlator.h).
TEST(VergenceCosts, DefaultDesignFigures) {
  const VergenceCosts& c = kVergenceCosts;
  EXPECT_EQ(c.positions_x, 320 - 21 + 1);
  EXPECT_EQ(c.positions_y, 240 - 21 + 1);
  EXPECT_EQ(c.positions, 66'000);
  EXPECT_EQ(c.macs_per_frame, 66'000 * 441);  // 29'106'000
  EXPECT_EQ(c.multipliers_9x9, 21);
  EXPECT_EQ(c.multiplier_blocks_18x18, 11);
  EXPECT_EQ(c.line_buffer_bits, 21 * 320 * 8);  // 53'760
  EXPECT_EQ(c.template_bits, 2 * 21 * 21 * 8);  // 7'056
  EXPECT_EQ(c.ram_bits, 60'816);
  EXPECT_EQ(c.m9k_blocks, 11 + 6);  // 21 rows two a block (512×18); 21 lanes four a block (256×36)
  // 441 · 255² = 28'676'025 < 2^25; 21 · 255² = 1'365'525 < 2^21.
  EXPECT_EQ(c.accumulator_bits, 25);
  EXPECT_EQ(c.column_sum_bits, 21);
  EXPECT_EQ(c.cycles_per_position, 21);
  EXPECT_EQ(c.cycles_per_row, 300 * 21);
  EXPECT_EQ(c.cycles_per_frame, 66'000 * 21);
  EXPECT_EQ(c.result_latency_cycles, 1 + 1 + 21 + 2 + 2 + 5 + 1 + 1 + 1);
  // The device (DESIGN.md §6, EP3C25): 66 M9K = 608'256 bits, 132 9×9 multipliers.
  EXPECT_LE(c.m9k_blocks, 66);
  EXPECT_LE(c.multipliers_9x9, 132);
  // A whole 320×240 frame would not fit: the reason for streaming.
  EXPECT_GT(320 * 240 * 8, 608'256);
}

TEST(VergenceCosts, KeepsUpWithTheStreamAndResultTick) {
  const Ov7670Timing timing;
  const VergenceStreamTiming s = vergence_stream_timing(timing, VergenceConfig{});
  // 2 lines = 3136 PCLK of 41'667 ps = 130'667'712 ps = 26'133 whole 5 ns cycles.
  EXPECT_EQ(s.row_budget_cycles.count(), 26'133);
  // 4 PCLK = 166'668 ps = 33 whole cycles between sub-sampled pixels.
  EXPECT_EQ(s.pixel_budget_cycles.count(), 33);
  EXPECT_TRUE(s.keeps_up);
  EXPECT_LE(kVergenceCosts.cycles_per_row, s.row_budget_cycles.count());
  // Right pixel (319, 239): byte 1278 of camera row 479, + 1 PCLK (sub-sampler), + 35 cycles.
  const Tick expected = (479LL * 1568 + 1278 + 1) * 41'667 + 35LL * 5'000;
  EXPECT_EQ(s.result_offset_ticks, expected);
  EXPECT_EQ(s.result_offset_ticks, 31'348'384'117);
  EXPECT_LT(s.result_offset_ticks, timing.frame_period_ticks());  // inside frame n+1
  // A 1 GHz-starved clock: 21 cycles a position need 21 × 40 ns > 166.7 ns.
  EXPECT_FALSE(vergence_stream_timing(timing, VergenceConfig{}, 40'000).keeps_up);
}

TEST(VergenceConfig, BadConfigurationsAreRefused) {
  VergenceConfig cfg;
  cfg.template_px = 0;
  EXPECT_THROW(VergenceCorrelator{cfg}, SimError);
  cfg = {};
  cfg.template_px = 241;
  EXPECT_THROW(VergenceCorrelator{cfg}, SimError);
  cfg = {};
  cfg.fovea_x = 300;  // 300 + 21 > 320
  EXPECT_THROW(VergenceCorrelator{cfg}, SimError);
  cfg = {};
  cfg.fovea_y = -1;
  EXPECT_THROW(VergenceCorrelator{cfg}, SimError);
  cfg = {};
  cfg.jitter.enabled = true;  // no random stream
  EXPECT_THROW(VergenceCorrelator{cfg}, SimError);
  cfg.jitter.probability = 1.5;
  EXPECT_THROW(VergenceCorrelator(cfg, RandomStream(1)), SimError);
  cfg = {};
  EXPECT_EQ(VergenceCorrelator(cfg).fovea_x(), kFx);
  EXPECT_EQ(VergenceCorrelator(cfg).fovea_y(), kFy);
  const Ov7670Timing timing;
  cfg.width_px = 300;
  EXPECT_THROW(vergence_stream_timing(timing, cfg), SimError);
}

// ---- eq. 2 ------------------------------------------------------------------------------

TEST(VergenceEq2, EqualsIntegerReferenceOnRandomImages) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const Image left = random_image(seed);
    const Image right = random_image(seed + 100);
    const Argmax ref = reference_eq2(left, right);
    for (const VergenceEngine e :
         {VergenceEngine::kPortable, VergenceEngine::kSse2, VergenceEngine::kAvx2}) {
      const VergenceResult r = run_once(left, right, eq2_config(e));
      EXPECT_EQ(r.x, ref.x) << "seed " << seed << " engine " << static_cast<int>(e);
      EXPECT_EQ(r.y, ref.y) << "seed " << seed;
      EXPECT_EQ(r.correlation, ref.correlation) << "seed " << seed;
      EXPECT_EQ(r.dx, ref.x - kFx);
      EXPECT_EQ(r.dy, ref.y - kFy);
    }
  }
}

// The reference fails when the engine's sum is off by one product anywhere near the top:
// a right image with one bright spot, and planted near-ties (equal scores: first in raster
// order wins).
TEST(VergenceEq2, TiesGoToTheFirstPositionInRasterOrder) {
  Image left(static_cast<std::size_t>(kW * kH), 0);
  left[static_cast<std::size_t>((kFy + 10) * kW + kFx + 10)] = 200;  // one-pixel template
  Image right(static_cast<std::size_t>(kW * kH), 0);
  // Two equal peaks: pixel (60, 40) and (250, 40) and (30, 200): best windows at (50, 30),
  // (240, 30), (20, 190) all score 200 · 255; raster order picks (50, 30).
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{250, 40}, {60, 40}, {30, 200}})
    right[static_cast<std::size_t>(y * kW + x)] = 255;
  for (const VergenceEngine e :
       {VergenceEngine::kPortable, VergenceEngine::kSse2, VergenceEngine::kAvx2}) {
    const VergenceResult r = run_once(left, right, eq2_config(e));
    EXPECT_EQ(r.x, 50);
    EXPECT_EQ(r.y, 30);
    EXPECT_EQ(r.correlation, 200U * 255U);
    const VergenceResult n = run_once(left, right, eq1_config(e));
    EXPECT_EQ(n.x, 50);
    EXPECT_EQ(n.y, 30);
  }
  const cv::Point cvp = opencv_argmax(left, right, cv::TM_CCORR);
  EXPECT_EQ(cvp.x, 50);
  EXPECT_EQ(cvp.y, 30);
  // An all-dark right image: every position scores 0, the first one (0, 0) wins.
  const Image dark(static_cast<std::size_t>(kW * kH), 0);
  const VergenceResult d = run_once(left, dark, eq2_config());
  EXPECT_EQ(d.x, 0);
  EXPECT_EQ(d.y, 0);
}

TEST(VergenceEq2, ArgmaxEqualsOpenCvCcorr) {
  // TM_CCORR on CV_8U is computed in float (sums up to 2.9e7 > 2^24 are not even representable):
  // the maps differ from the exact sums, the argmax must not.
  for (std::uint32_t seed = 11; seed <= 15; ++seed) {
    const Image left = random_image(seed);
    const Image right = random_image(seed + 100);
    const VergenceResult r = run_once(left, right, eq2_config());
    const cv::Point p = opencv_argmax(left, right, cv::TM_CCORR);
    EXPECT_EQ(r.x, p.x) << "seed " << seed;
    EXPECT_EQ(r.y, p.y) << "seed " << seed;
  }
  const cv::Mat brick = texture_grey("wall_brick.png");
  ASSERT_FALSE(brick.empty());
  const Image left = crop(brick, 100, 120);
  const Image right = crop(brick, 93, 125);
  const VergenceResult r = run_once(left, right, eq2_config());
  const cv::Point p = opencv_argmax(left, right, cv::TM_CCORR);
  EXPECT_EQ(r.x, p.x);
  EXPECT_EQ(r.y, p.y);
}

// Other geometries (template sizes odd and even, 1..64; rows whose positions are not a whole
// number of SIMD vectors or blocks; the widest image): every engine's argmax and eq. 2 sum equal
// a plain integer loop, on random images and with the unique best window planted at the last
// position (W − t, H − t) (the last valid lane of the last row: padding lanes must not count).
TEST(VergenceEq2, EnginesEqualTheReferenceOnOtherGeometries) {
  struct Geometry {
    int w;
    int h;
    int t;
  };
  const Geometry geometries[] = {{64, 48, 1},  {64, 48, 2},   {100, 60, 7},  {333, 97, 21},
                                 {75, 75, 22}, {130, 70, 64}, {1024, 80, 33}};
  std::mt19937 rng(99);
  for (const Geometry& g : geometries) {
    for (const bool planted : {false, true}) {
      const auto size = static_cast<std::size_t>(g.w * g.h);
      Image left(size);
      Image right(size);
      // Planted: a template of 1..255 and a dim right image (0..100) with a t × t square of 255
      // at the last position: any other window holds a dim pixel, so it scores less.
      for (auto& p : left)
        p = static_cast<std::uint8_t>(planted ? 1 + rng() % 255 : rng() % 256);
      for (auto& p : right)
        p = static_cast<std::uint8_t>(planted ? rng() % 101 : rng() % 256);
      const int fx = (g.w - g.t + 1) / 2;
      const int fy = (g.h - g.t + 1) / 2;
      if (planted) {
        for (int y = g.h - g.t; y < g.h; ++y) {
          for (int x = g.w - g.t; x < g.w; ++x)
            right[static_cast<std::size_t>(y * g.w + x)] = 255;
        }
      }
      // Eq. 2 in plain loops, first maximum in raster order.
      int bx = -1;
      int by = -1;
      std::int64_t best = -1;
      for (int y = 0; y + g.t <= g.h; ++y) {
        for (int x = 0; x + g.t <= g.w; ++x) {
          std::int64_t c = 0;
          for (int j = 0; j < g.t; ++j) {
            for (int i = 0; i < g.t; ++i) {
              c += std::int64_t{left[static_cast<std::size_t>((fy + j) * g.w + fx + i)]} *
                   right[static_cast<std::size_t>((y + j) * g.w + x + i)];
            }
          }
          if (c > best) {
            best = c;
            bx = x;
            by = y;
          }
        }
      }
      if (planted) {
        EXPECT_EQ(bx, g.w - g.t);
        EXPECT_EQ(by, g.h - g.t);
      }
      for (const VergenceEngine e :
           {VergenceEngine::kPortable, VergenceEngine::kSse2, VergenceEngine::kAvx2}) {
        VergenceConfig cfg = eq2_config(e);
        cfg.width_px = g.w;
        cfg.height_px = g.h;
        cfg.template_px = g.t;
        VergenceCorrelator c(cfg);
        c.begin_left_frame(0);
        for (int y = 0; y < g.h; ++y) {
          c.push_left(YRun{
              0, y, 0,
              std::span<const std::uint8_t>(left.data() + y * g.w, static_cast<std::size_t>(g.w))});
        }
        c.end_left_frame(true);
        c.begin_right_frame(1);
        for (int y = 0; y < g.h; ++y) {
          c.push_right(YRun{1, y, 0,
                            std::span<const std::uint8_t>(right.data() + y * g.w,
                                                          static_cast<std::size_t>(g.w))});
        }
        c.end_right_frame(true);
        ASSERT_TRUE(c.result().has_value());
        const VergenceResult& r = *c.result();
        const std::string what = std::to_string(g.w) + "x" + std::to_string(g.h) + " t " +
                                 std::to_string(g.t) + (planted ? " planted" : " random") +
                                 " engine " + std::to_string(static_cast<int>(e));
        EXPECT_EQ(r.x, bx) << what;
        EXPECT_EQ(r.y, by) << what;
        EXPECT_EQ(r.correlation, best) << what;
      }
    }
  }
}

// ---- eq. 1 ------------------------------------------------------------------------------

TEST(VergenceEq1, EqualsPaperFormulaInDoubleAndOpenCvCcoeffNormed) {
  for (std::uint32_t seed = 21; seed <= 23; ++seed) {
    const Image left = random_image(seed);
    const Image right = random_image(seed + 100);
    const Argmax ref = reference_eq1(left, right);
    const cv::Point p = opencv_argmax(left, right, cv::TM_CCOEFF_NORMED);
    for (const VergenceEngine e : {VergenceEngine::kPortable, VergenceEngine::kAuto}) {
      const VergenceResult r = run_once(left, right, eq1_config(e));
      EXPECT_EQ(r.x, ref.x) << "seed " << seed;
      EXPECT_EQ(r.y, ref.y) << "seed " << seed;
      EXPECT_NEAR(r.score, ref.score, 1e-12) << "seed " << seed;
      EXPECT_EQ(r.x, p.x) << "seed " << seed;
      EXPECT_EQ(r.y, p.y) << "seed " << seed;
    }
  }
}

// ---- known shifts -----------------------------------------------------------------------

struct Shift {
  const char* texture;
  int ox;  // left crop origin in the texture
  int oy;
  int dx;  // the right image is the left one moved by (dx, dy)
  int dy;
};

// The right crop starts at (ox − dx, oy − dy): right(x, y) = left(x − dx, y − dy), so the fovea
// (150..170, 110..130) of the left image is at (150 + dx, 110 + dy) in the right one.
constexpr Shift kShifts[] = {
    {"tartan.png", 96, 136, 7, -3},       {"tartan.png", 150, 100, -25, 12},
    {"tartan.png", 60, 150, 40, 0},       {"wall_brick.png", 100, 120, 0, 0},
    {"wall_brick.png", 90, 130, -9, -14}, {"wall_brick.png", 120, 110, 31, 5},
};

TEST(VergenceShift, Eq1RecoversTheKnownShiftExactly) {
  for (const Shift& s : kShifts) {
    const cv::Mat tex = texture_grey(s.texture);
    ASSERT_FALSE(tex.empty()) << s.texture;
    const Image left = crop(tex, s.ox, s.oy);
    const Image right = crop(tex, s.ox - s.dx, s.oy - s.dy);
    const VergenceResult r = run_once(left, right, eq1_config());
    EXPECT_EQ(r.dx, s.dx) << s.texture << " " << s.dx << "," << s.dy;
    EXPECT_EQ(r.dy, s.dy) << s.texture << " " << s.dx << "," << s.dy;
    EXPECT_NEAR(r.score, 1.0, 1e-12);  // an exact copy: r = 1
    const cv::Point p = opencv_argmax(left, right, cv::TM_CCOEFF_NORMED);
    EXPECT_EQ(p.x - kFx, s.dx) << s.texture;
    EXPECT_EQ(p.y - kFy, s.dy) << s.texture;
  }
}

// Eq. 2 is unnormalised: Σ T·R grows with the window's brightness, so it peaks where the right
// image is bright, not where it equals the template (Cauchy–Schwarz bounds Σ T·R by |T|·|R|,
// and a brighter window has a larger |R|). The paper's argument for dropping the normalisation
// ("both are approximately the same field of view") does not make eq. 2's argmax the match.
// Here the kernel equals the exact reference and OpenCV on every shift, and on these textured
// scenes eq. 2 finds none of the six shifts (measured; docs/fpga.md).
constexpr int kEq2ShiftsRecovered = 0;

TEST(VergenceShift, Eq2OnTexturedScenesFollowsBrightness) {
  int recovered = 0;
  for (const Shift& s : kShifts) {
    const cv::Mat tex = texture_grey(s.texture);
    ASSERT_FALSE(tex.empty()) << s.texture;
    const Image left = crop(tex, s.ox, s.oy);
    const Image right = crop(tex, s.ox - s.dx, s.oy - s.dy);
    const VergenceResult r = run_once(left, right, eq2_config());
    const Argmax ref = reference_eq2(left, right);
    EXPECT_EQ(r.x, ref.x) << s.texture;
    EXPECT_EQ(r.y, ref.y) << s.texture;
    EXPECT_EQ(r.correlation, ref.correlation);
    const cv::Point p = opencv_argmax(left, right, cv::TM_CCORR);
    EXPECT_EQ(r.x, p.x) << s.texture;
    EXPECT_EQ(r.y, p.y) << s.texture;
    if (r.dx == s.dx && r.dy == s.dy) ++recovered;
    // Its peak is at least as high as the true match's score.
    std::int64_t at_match = 0;
    for (int j = 0; j < kT; ++j) {
      for (int i = 0; i < kT; ++i)
        at_match +=
            std::int64_t{at(left, kFx + i, kFy + j)} * at(right, kFx + s.dx + i, kFy + s.dy + j);
    }
    EXPECT_GE(static_cast<std::int64_t>(r.correlation), at_match);
  }
  EXPECT_EQ(recovered, kEq2ShiftsRecovered);
}

// Where eq. 2 does work: an object brighter than a uniform background, wholly inside the fovea
// (the ball on the pitch). With R = b + d(u − s), T = b + d(u), d ≥ 0: Σ T·R = n b² + b Σd +
// b Σ_window d(u − s) + Σ d(u) d(u − s); the third term is largest when the whole object is in
// the window and the fourth (Cauchy–Schwarz) only at s = 0, so the argmax is the shift.
TEST(VergenceShift, Eq2RecoversTheShiftOfABrightObjectOnAUniformBackground) {
  const cv::Mat tex = texture_grey("tartan.png");
  ASSERT_FALSE(tex.empty());
  constexpr int kBackground = 60;
  constexpr int kRadius = 8;
  // The object: a disc of tartan, brightened to 100..255 (above the background everywhere).
  const auto scene = [&](int cx, int cy) {
    Image im(static_cast<std::size_t>(kW * kH), kBackground);
    for (int y = -kRadius; y <= kRadius; ++y) {
      for (int x = -kRadius; x <= kRadius; ++x) {
        if (x * x + y * y > kRadius * kRadius) continue;
        const int v = 100 + tex.at<std::uint8_t>(200 + y, 200 + x) * 155 / 255;
        im[static_cast<std::size_t>((cy + y) * kW + cx + x)] = static_cast<std::uint8_t>(v);
      }
    }
    return im;
  };
  const Image left = scene(kFx + 10, kFy + 10);  // centred in the fovea
  for (const auto& [dx, dy] :
       std::vector<std::pair<int, int>>{{0, 0}, {12, -7}, {-60, 30}, {139, 99}, {-150, -110}}) {
    const Image right = scene(kFx + 10 + dx, kFy + 10 + dy);
    for (const VergenceConfig& cfg : {eq2_config(), eq1_config()}) {
      const VergenceResult r = run_once(left, right, cfg);
      EXPECT_EQ(r.dx, dx) << "method " << static_cast<int>(cfg.method);
      EXPECT_EQ(r.dy, dy) << "method " << static_cast<int>(cfg.method);
    }
  }
}

// ---- streaming --------------------------------------------------------------------------

TEST(VergenceStream, RunSplitsGiveTheSameResult) {
  const Image left = random_image(31);
  const Image right = random_image(131);
  for (const VergenceConfig& cfg : {eq2_config(), eq1_config()}) {
    const VergenceResult rows = run_once(left, right, cfg, Split::kRows);
    const VergenceResult random = run_once(left, right, cfg, Split::kRandom);
    const VergenceResult pixels = run_once(left, right, cfg, Split::kPixels);
    EXPECT_EQ(rows.x, random.x);
    EXPECT_EQ(rows.y, random.y);
    EXPECT_EQ(rows.x, pixels.x);
    EXPECT_EQ(rows.y, pixels.y);
    EXPECT_EQ(rows.correlation, pixels.correlation);
    EXPECT_EQ(rows.score, pixels.score);
  }
}

// The result appears with the run that carries right pixel (319, 239), the last one any window
// needs, and not before; nothing before the first template.
TEST(VergenceStream, ResultOnTheLastNeededPixel) {
  const Image left = random_image(41);
  const Image right = random_image(141);
  VergenceCorrelator c(eq2_config());
  Feeder f;
  f.split = Split::kPixels;
  // A right frame before any left frame: no template, no result.
  c.begin_right_frame(0);
  for (int r = 0; r < kH; ++r)
    f.right_row(c, right, 0, r);
  c.end_right_frame(true);
  EXPECT_EQ(f.result_run, -1);
  EXPECT_FALSE(c.result().has_value());
  EXPECT_EQ(c.frames_without_template(), 1U);

  f.left_then_right(c, left, right, 0);
  EXPECT_EQ(f.result_row, 239);
  EXPECT_EQ(f.result_last_x, 319);
  EXPECT_EQ(f.result_run, f.right_runs - 1);  // the very last pixel of the frame
  ASSERT_TRUE(c.result().has_value());
  EXPECT_EQ(c.results(), 1U);

  // A right frame cut short after row 238 gives no result and is counted.
  c.begin_left_frame(2);
  for (int r = 0; r < kH; ++r)
    f.left_row(c, left, 2, r);
  c.end_left_frame(true);
  c.begin_right_frame(3);
  f.result_run = -1;
  for (int r = 0; r < 239; ++r)
    f.right_row(c, right, 3, r);
  c.end_right_frame(false);
  EXPECT_EQ(f.result_run, -1);
  EXPECT_EQ(c.searches_incomplete(), 1U);
  EXPECT_EQ(c.result()->search_frame, 1U);  // still the last one
}

// Both eyes through camera stream → sync extraction → sub-sampling, interleaved line by line as
// synchronised cameras are. The left image is the same every frame and right frame f is it moved
// by (3f − 4, 2 − f), so the result of right frame f (template f − 1) must report right frame
// f's shift, and appear during frame line 499 (camera row 479) of right frame f.
TEST(VergenceStream, OneFrameDelayThroughTheCameraPipeline) {
  const cv::Mat tex = texture_grey("wall_brick.png");
  ASSERT_FALSE(tex.empty());
  constexpr int kFrames = 4;
  const auto shift_x = [](int f) { return 3 * f - 4; };
  const auto shift_y = [](int f) { return 2 - f; };
  const Image left_y = crop(tex, 100, 120);
  std::vector<Image> right_y;
  for (int f = 0; f < kFrames; ++f)
    right_y.push_back(crop(tex, 100 - shift_x(f), 120 - shift_y(f)));

  const Ov7670Timing timing;
  const CameraStreamGenerator gen(timing);
  // 640×480 YUYV whose 2×2 luma mean is the 320×240 image (every 2×2 block equal), U = V = 128.
  const auto yuyv_of = [](const Image& y) {
    std::vector<std::uint8_t> f(640 * 480 * 2);
    for (int r = 0; r < 480; ++r) {
      for (int k = 0; k < 320; ++k) {
        const std::uint8_t v = at(y, k, r / 2);
        std::uint8_t* q = f.data() + static_cast<std::size_t>(r * 1280 + 4 * k);
        q[0] = v;
        q[1] = 128;
        q[2] = v;
        q[3] = 128;
      }
    }
    return f;
  };

  VergenceCorrelator corr(eq1_config());
  struct Eye {
    VergenceCorrelator* c;
    bool left;
    SyncExtractor ex;
    LumaSubsampler sub;
    int line = -1;         // frame line being pushed
    int result_line = -1;  // frame line during which the result appeared
    void on_frame_start(const FrameStart& s) {
      sub.begin_frame(s.frame);
      if (left) {
        c->begin_left_frame(s.frame);
      } else {
        c->begin_right_frame(s.frame);
      }
    }
    void on_active(const ActiveRun& r) {
      struct Sink {
        Eye* e;
        void on_y(const YRun& y) {
          if (e->left) {
            e->c->push_left(y);
          } else if (e->c->push_right(y)) {
            e->result_line = e->line;
          }
        }
      } sink{this};
      sub.push(r, sink);
    }
    void on_line_end(const LineEnd&) {}
    void on_frame_end(const FrameEnd& e) {
      if (left) {
        c->end_left_frame(e.good);
      } else {
        c->end_right_frame(e.good);
      }
    }
  };
  Eye left{&corr, true, SyncExtractor(timing), LumaSubsampler(timing)};
  Eye right{&corr, false, SyncExtractor(timing), LumaSubsampler(timing)};
  std::vector<CameraBeat> beats(static_cast<std::size_t>(gen.line_beats()));
  std::vector<CameraBeat> idle(313);
  gen.generate_idle(idle);
  const auto left_yuyv = yuyv_of(left_y);
  for (int f = 0; f < kFrames; ++f) {
    const auto right_yuyv = yuyv_of(right_y[static_cast<std::size_t>(f)]);
    right.result_line = -1;
    for (int l = 0; l < gen.frame_lines(); ++l) {
      left.line = right.line = l;
      gen.generate_line(left_yuyv, static_cast<std::uint32_t>(f), l, beats);
      left.ex.push(beats, left);
      gen.generate_line(right_yuyv, static_cast<std::uint32_t>(f), l, beats);
      right.ex.push(beats, right);
    }
    left.ex.push(idle, left);
    right.ex.push(idle, right);
    if (f == 0) {
      EXPECT_EQ(right.result_line, -1);  // right frame 0 began before template 0 existed
      continue;
    }
    // Camera row 479 is frame line 499; its byte 1278 carries pixel (319, 239).
    EXPECT_EQ(right.result_line, 20 + 479) << "frame " << f;
    ASSERT_TRUE(corr.result().has_value());
    const VergenceResult& r = *corr.result();
    EXPECT_EQ(r.template_frame, static_cast<std::uint32_t>(f - 1));
    EXPECT_EQ(r.search_frame, static_cast<std::uint32_t>(f));
    EXPECT_TRUE(r.template_good);
    EXPECT_TRUE(r.search_good);
    EXPECT_EQ(r.dx, shift_x(f)) << "frame " << f;
    EXPECT_EQ(r.dy, shift_y(f)) << "frame " << f;
    // The same as the frame-at-once kernel on the sub-sampled images.
    const VergenceResult direct =
        run_once(left_y, right_y[static_cast<std::size_t>(f)], eq1_config());
    EXPECT_EQ(r.x, direct.x);
    EXPECT_EQ(r.y, direct.y);
    EXPECT_EQ(r.score, direct.score);
  }
  EXPECT_EQ(corr.results(), static_cast<std::uint64_t>(kFrames - 1));
  EXPECT_EQ(corr.frames_without_template(), 1U);
}

// ---- jitter -----------------------------------------------------------------------------

std::vector<VergenceResult> jitter_run(const VergenceConfig& cfg, std::optional<RandomStream> rng,
                                       const Image& left, const Image& right, int frames) {
  VergenceCorrelator c(cfg, std::move(rng));
  Feeder f;
  std::vector<VergenceResult> out;
  for (int n = 0; n < frames; ++n) {
    f.left_then_right(c, left, right, static_cast<std::uint32_t>(2 * n));
    out.push_back(c.result().value_or(VergenceResult{}));
  }
  return out;
}

TEST(VergenceJitter, OffIsTheReferenceOnIsReproducible) {
  const cv::Mat tex = texture_grey("wall_brick.png");
  ASSERT_FALSE(tex.empty());
  constexpr int kDx = 6;
  constexpr int kDy = -4;
  const Image left = crop(tex, 100, 120);
  const Image right = crop(tex, 100 - kDx, 120 - kDy);
  constexpr int kFrames = 40;

  // Off (the default), even with a stream: every frame is the reference result.
  VergenceConfig off = eq1_config();
  const auto plain = jitter_run(off, RandomStream(5), left, right, kFrames);
  for (const VergenceResult& r : plain) {
    EXPECT_EQ(r.dx, kDx);
    EXPECT_EQ(r.dy, kDy);
    EXPECT_EQ(r.jitter_dx, 0);
    EXPECT_EQ(r.jitter_dy, 0);
  }

  VergenceConfig on = off;
  on.jitter.enabled = true;
  on.jitter.max_dx_px = 2;
  on.jitter.max_dy_px = 1;
  const auto a = jitter_run(on, RandomStream(77, "vergence"), left, right, kFrames);
  const auto b = jitter_run(on, RandomStream(77, "vergence"), left, right, kFrames);
  const auto c = jitter_run(on, RandomStream(78, "vergence"), left, right, kFrames);
  std::set<int> seen_x;
  std::set<int> seen_y;
  bool differs = false;
  for (int n = 0; n < kFrames; ++n) {
    const auto i = static_cast<std::size_t>(n);
    EXPECT_EQ(a[i].dx, b[i].dx);
    EXPECT_EQ(a[i].dy, b[i].dy);
    EXPECT_EQ(a[i].jitter_dx, b[i].jitter_dx);
    differs = differs || a[i].jitter_dx != c[i].jitter_dx || a[i].jitter_dy != c[i].jitter_dy;
    EXPECT_LE(std::abs(a[i].jitter_dx), 2);
    EXPECT_LE(std::abs(a[i].jitter_dy), 1);
    // The reported disparity is the true one plus the capture offset.
    EXPECT_EQ(a[i].dx, kDx + a[i].jitter_dx);
    EXPECT_EQ(a[i].dy, kDy + a[i].jitter_dy);
    seen_x.insert(a[i].jitter_dx);
    seen_y.insert(a[i].jitter_dy);
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(seen_x.size(), 5U);  // −2..2 all occur in 40 frames
  EXPECT_EQ(seen_y.size(), 3U);

  // Probability 0: the same draws, no offset.
  on.jitter.probability = 0.0;
  for (const VergenceResult& r : jitter_run(on, RandomStream(77, "vergence"), left, right, 10)) {
    EXPECT_EQ(r.dx, kDx);
    EXPECT_EQ(r.jitter_dx, 0);
  }
}

}  // namespace
}  // namespace bunnysim
