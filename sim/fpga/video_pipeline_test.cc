// The clocked FPGA pipeline (video_pipeline.h) on synthetic camera streams, without rendering:
// the message latencies against the timing documented there and in docs/fpga.md (OV7670 line
// timing from its datasheet, 200 MHz core), FIFO high-water marks at the nominal pixel clock,
// overflow counting for a core too slow for the stream, per-line against per-frame fidelity, and
// the vergence result of frame n delivered during frame n+1 (the Bunny paper's one-frame delay,
// §II.B).
#include "sim/fpga/video_pipeline.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "sim/core/event.h"
#include "sim/core/simulator.h"
#include "sim/fpga/fpga_resources.h"
#include "sim/fpga/synthetic_cameras.h"

namespace bunnysim {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
// The orange ball colour of the default class, BT.601 studio YUV (blob_tracker.cc).
constexpr std::uint8_t kBallY = 139, kBallU = 57, kBallV = 198;
constexpr int kBallX = 200, kBallY0 = 150, kBallR = 20;
// The right eye sees the scene shifted by (14, −6) px: (7, −3) in the sub-sampled image.
constexpr int kShiftX = 14, kShiftY = -6;

/// A grey texture of 4×4 blocks and, in the left eye, an orange disc; the right eye sees the
/// same scene shifted.
std::vector<std::uint8_t> make_frame(int eye) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> grey(30, 220);
  std::vector<int> blocks((kWidth / 4 + 8) * (kHeight / 4 + 8));
  for (int& b : blocks)
    b = grey(rng);
  std::vector<std::uint8_t> yuyv(static_cast<std::size_t>(kWidth * kHeight * 2));
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; x += 2) {
      // Scene coordinates of this pixel pair.
      const int sx = eye == 0 ? x : x - kShiftX;
      const int sy = eye == 0 ? y : y - kShiftY;
      const auto block = [&](int px) {
        const int bx = (px + 16) / 4, by = (sy + 16) / 4;
        return blocks[static_cast<std::size_t>(by * (kWidth / 4 + 8) + bx)];
      };
      std::uint8_t* p = yuyv.data() + (static_cast<std::size_t>(y) * kWidth + x) * 2;
      p[0] = static_cast<std::uint8_t>(block(sx));
      p[1] = 128;
      p[2] = static_cast<std::uint8_t>(block(sx + 1));
      p[3] = 128;
      const int dx = x - kBallX, dy = y - kBallY0;
      if (eye == 0 && dx * dx + dy * dy <= kBallR * kBallR) {
        p[0] = p[2] = kBallY;
        p[1] = kBallU;
        p[3] = kBallV;
      }
    }
  }
  return yuyv;
}

/// Everything the ports delivered.
struct Delivered {
  std::vector<YFrameMessage> y[2];
  std::vector<std::vector<std::uint8_t>> y_pixels[2];
  std::vector<BlobMessage> blobs[2];
  std::vector<VergenceMessage> vergence[2];
  std::vector<Tick> delivered_at_vergence[2];
  std::vector<FpgaFrameRecord> records;
};

struct Rig {
  explicit Rig(const FpgaConfig& config, int frames = 3)
      : sim(1),
        fpga(sim.add<FpgaVideoPipeline>("fpga", timing, config)),
        cameras(sim.add<SyntheticCameras>("cameras", fpga, timing,
                                          std::array{make_frame(0), make_frame(1)})) {
    for (int p = 0; p < 2; ++p) {
      DmaPort& port = fpga.port(p);
      port.add_y_frame_sink([this, p](const YFrameMessage& m) {
        out.y[p].push_back(m);
        out.y_pixels[p].emplace_back(m.y.begin(), m.y.end());
      });
      port.add_blob_sink([this, p](const BlobMessage& m) { out.blobs[p].push_back(m); });
      port.add_vergence_sink([this, p](const VergenceMessage& m) {
        out.vergence[p].push_back(m);
        out.delivered_at_vergence[p].push_back(sim.now());
      });
    }
    fpga.add_frame_record_sink([this](const FpgaFrameRecord& r) { out.records.push_back(r); });
    sim.run_until(cameras.row_tick(frames - 1, timing.height_px() - 1) + 10 * kTicksPerMillisecond);
  }
  Ov7670Timing timing;
  Simulator sim;
  FpgaVideoPipeline& fpga;
  SyntheticCameras& cameras;
  Delivered out;
};

constexpr Tick kCore = 5'000;   // 200 MHz
constexpr Tick kPclk = 41'667;  // 24 MHz (Ov7670Timing)
constexpr Tick kPort = 41'667;  // 24 MB/s DMA port, one byte a cycle

Tick ceil_to(Tick t, Tick period) {
  return (t + period - 1) / period * period;
}

/// A message of `bytes` queued at `t` (one byte a core cycle) on an idle port: 2 synchroniser
/// cycles, then one byte a port cycle (dma_port.h).
Tick over_idle_port(Tick t, int bytes) {
  return ceil_to(t + 2 * kPort, kPort) + bytes * kPort;
}

FpgaConfig normalised_config() {
  FpgaConfig c;
  c.vergence.method = VergenceMethod::kNormalised;  // eq. 1: robust on the random texture
  return c;
}

TEST(VideoPipeline, CentroidArrivesAtTheDocumentedTickAfterTheFrame) {
  Rig rig(normalised_config(), 2);
  ASSERT_EQ(rig.out.blobs[0].size(), 2U);
  // Frame 0: the port is idle at the frame end (no vergence result yet).
  const Tick t_end0 = rig.cameras.row_tick(0, kHeight - 1);
  // The frame end is seen 1 PCLK after the last byte (HREF low), registered (1 PCLK), crosses
  // into the core (2 cycles), then the divider runs 16 cycles a quotient, 2 a class, 4 classes.
  const Tick result0 = ceil_to(t_end0 + 2 * kPclk + 2 * kCore, kCore) + 128 * kCore;
  EXPECT_EQ(rig.out.blobs[0][0].header.available_tick, over_idle_port(result0, 16 + 4 * 16));
  // Frame 1: the centroids queue behind the vergence result (24 bytes, queued first).
  const BlobMessage& m = rig.out.blobs[0][1];
  EXPECT_EQ(m.header.frame_index, 1);
  EXPECT_TRUE(m.header.good);
  ASSERT_EQ(rig.out.vergence[0].size(), 1U);
  EXPECT_EQ(m.header.available_tick, rig.out.vergence[0][0].header.available_tick + 80 * kPort);
  EXPECT_EQ(m.header.capture_tick, rig.cameras.capture_tick(1));
  // The disc: every pixel within 20 px of (200, 150); the centroid is its centre exactly (the
  // pixel set is symmetric about it), Q10.6.
  const BlobClassResult& ball = m.result.classes[0];
  int count = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      count += (x - kBallX) * (x - kBallX) + (y - kBallY0) * (y - kBallY0) <= kBallR * kBallR;
  // Both pixels of a pair take the pair's chroma: the disc's pairs whose first pixel is inside.
  EXPECT_NEAR(static_cast<double>(ball.count), count, 2.0 * 2 * kBallR + 2);
  EXPECT_TRUE(ball.has_centroid);
  EXPECT_NEAR(ball.cx_q6 / 64.0, kBallX, 0.6);
  EXPECT_NEAR(ball.cy_q6 / 64.0, kBallY0, 0.02);
  EXPECT_EQ(rig.out.blobs[1][1].result.classes[0].count, 0U);  // the right eye has no ball
}

TEST(VideoPipeline, VergenceResultOfFrameNArrivesDuringFrameNPlusOne) {
  Rig rig(normalised_config(), 3);
  // Right frame 0 has no template (left frame 0's fovea completes after right frame 0 began).
  ASSERT_EQ(rig.out.vergence[0].size(), 2U);
  for (int k = 0; k < 2; ++k) {
    const VergenceMessage& m = rig.out.vergence[0][static_cast<std::size_t>(k)];
    EXPECT_EQ(m.result.template_frame, static_cast<std::uint32_t>(k));
    EXPECT_EQ(m.result.search_frame, static_cast<std::uint32_t>(k + 1));
    EXPECT_EQ(m.result.dx, kShiftX / 2);
    EXPECT_EQ(m.result.dy, kShiftY / 2);
    EXPECT_TRUE(m.header.good);
    EXPECT_EQ(m.header.capture_tick, rig.cameras.capture_tick(k + 1));
    EXPECT_EQ(m.template_capture_tick, rig.cameras.capture_tick(k));
    // Pixel (319, 239) leaves the sub-sampler with byte 1278 of row 479: that byte is in the CDC
    // FIFO at t_end (it left 1 PCLK before the last byte and was registered 1 PCLK), read 2
    // cycles later, 1 cycle in the sub-sampler; then the last position and 35 cycles.
    const Tick t_end = rig.cameras.row_tick(k + 1, kHeight - 1);
    const Tick result = ceil_to(t_end + 2 * kCore, kCore) + kCore + 35 * kCore;
    EXPECT_EQ(m.header.available_tick, over_idle_port(result, 16 + 8));
    EXPECT_EQ(rig.out.delivered_at_vergence[0][static_cast<std::size_t>(k)],
              m.header.available_tick);
    // Inside frame n+1: after its last row, before frame n+2 starts.
    EXPECT_GT(m.header.available_tick, t_end);
    EXPECT_LT(m.header.available_tick, (k + 2) * rig.timing.frame_period_ticks());
  }
}

TEST(VideoPipeline, YFramesAreTheSubSampledImageAfterTheirLastRow) {
  Rig rig(normalised_config(), 2);
  ASSERT_EQ(rig.out.y[1].size(), 2U);
  const std::vector<std::uint8_t> right = make_frame(1);
  const std::vector<std::uint8_t>& y = rig.out.y_pixels[1][1];
  ASSERT_EQ(y.size(), 320U * 240U);
  for (int r = 0; r < 240; r += 17) {
    for (int x = 0; x < 320; x += 13) {
      const auto at = [&](int rr, int xx) {
        return int{
            right[(static_cast<std::size_t>(rr) * kWidth + static_cast<std::size_t>(xx)) * 2]};
      };
      const int mean = (at(2 * r, 2 * x) + at(2 * r, 2 * x + 1) + at(2 * r + 1, 2 * x) +
                        at(2 * r + 1, 2 * x + 1) + 2) >>
                       2;  // Fig. 3's 2×2 mean, rounded
      ASSERT_EQ(int{y[static_cast<std::size_t>(r * 320 + x)]}, mean) << r << "," << x;
    }
  }
  // The last Y byte: pixel (319, 239) leaves the sub-sampler at ceil(t_end + 2T) + T and crosses
  // the port (24 MB/s keeps up with one pixel every 4 PCLK).
  const Tick t_end = rig.cameras.row_tick(1, kHeight - 1);
  EXPECT_EQ(rig.out.y[1][1].header.available_tick,
            ceil_to(ceil_to(t_end + 2 * kCore, kCore) + kCore + 2 * kPort, kPort) + kPort);
}

TEST(VideoPipeline, TwoNominalStreamsNeverOverflowAnyFifo) {
  Rig rig(FpgaConfig{}, 3);
  ASSERT_EQ(rig.out.records.size(), 3U);
  for (const FpgaFrameRecord& r : rig.out.records) {
    for (int eye = 0; eye < 2; ++eye) {
      EXPECT_TRUE(r.good[static_cast<std::size_t>(eye)]);
      EXPECT_EQ(r.cdc_overflow_bytes[static_cast<std::size_t>(eye)], 0);
      EXPECT_EQ(r.dma_overflow_bytes[static_cast<std::size_t>(eye)], 0);
      // One byte a PCLK read at 200 MHz: one byte waits at a time.
      EXPECT_EQ(r.cdc_high_water_bytes[static_cast<std::size_t>(eye)], 1);
      EXPECT_LE(r.dma_high_water_bytes[static_cast<std::size_t>(eye)], 80);
      EXPECT_EQ(r.sync_errors[static_cast<std::size_t>(eye)], 0U);
    }
    EXPECT_EQ(r.correlator_overflow_px, 0);
    EXPECT_EQ(r.correlator_high_water_px, 1);  // 21 cycles a position < 4 PCLK a pixel
  }
}

TEST(VideoPipeline, ACoreTooSlowForTheStreamOverflowsAndIsCounted) {
  // At 100 MHz a position takes 21 × 10 ns = 210 ns, a pixel comes every 166.7 ns: the
  // correlator falls behind by 300 · (1 − 166.7/210) = 62 pixels a row, its 32-pixel FIFO loses
  // the rest. At 20 MHz (50 ns a byte against 41.7 ns) the camera FIFOs overflow too.
  FpgaConfig slow;
  slow.core_clock_hz = 100e6;
  Rig a(slow, 2);
  ASSERT_EQ(a.out.records.size(), 2U);
  EXPECT_GT(a.out.records[1].correlator_overflow_px, 0);
  EXPECT_EQ(a.out.records[1].cdc_overflow_bytes[0], 0);
  ASSERT_EQ(a.out.vergence[0].size(), 1U);
  EXPECT_FALSE(a.out.vergence[0][0].header.good);
  EXPECT_GT(a.fpga.correlator_overflow_px(), 0);

  slow.core_clock_hz = 20e6;
  Rig b(slow, 2);
  EXPECT_GT(b.out.records[1].cdc_overflow_bytes[0], 0);
  EXPECT_FALSE(b.out.records[1].good[0]);
  EXPECT_FALSE(b.out.y[0][1].header.good);
  EXPECT_GT(b.fpga.cdc_overflow_bytes(1), 0);
}

TEST(VideoPipeline, PerFrameFidelityGivesThePerLineOutputsAndTicks) {
  FpgaConfig line_config = normalised_config();
  FpgaConfig frame_config = normalised_config();
  frame_config.fidelity = FpgaFidelity::kPerFrame;
  Rig line(line_config, 3);
  Rig frame(frame_config, 3);
  for (int p = 0; p < 2; ++p) {
    ASSERT_EQ(line.out.y[p].size(), frame.out.y[p].size());
    ASSERT_EQ(line.out.blobs[p].size(), frame.out.blobs[p].size());
    ASSERT_EQ(line.out.vergence[p].size(), frame.out.vergence[p].size());
    for (std::size_t i = 0; i < line.out.y[p].size(); ++i) {
      EXPECT_EQ(line.out.y_pixels[p][i], frame.out.y_pixels[p][i]);
      EXPECT_EQ(line.out.y[p][i].header.available_tick, frame.out.y[p][i].header.available_tick);
    }
    for (std::size_t i = 0; i < line.out.blobs[p].size(); ++i) {
      const BlobClassResult& a = line.out.blobs[p][i].result.classes[0];
      const BlobClassResult& b = frame.out.blobs[p][i].result.classes[0];
      EXPECT_EQ(a.count, b.count);
      EXPECT_EQ(a.cx_q6, b.cx_q6);
      EXPECT_EQ(a.cy_q6, b.cy_q6);
      EXPECT_EQ(line.out.blobs[p][i].header.available_tick,
                frame.out.blobs[p][i].header.available_tick);
    }
    for (std::size_t i = 0; i < line.out.vergence[p].size(); ++i) {
      EXPECT_EQ(line.out.vergence[p][i].result.dx, frame.out.vergence[p][i].result.dx);
      EXPECT_EQ(line.out.vergence[p][i].result.dy, frame.out.vergence[p][i].result.dy);
      EXPECT_EQ(line.out.vergence[p][i].header.available_tick,
                frame.out.vergence[p][i].header.available_tick);
    }
  }
  EXPECT_EQ(line.fpga.sync_errors(0), 0U);
}

TEST(VideoPipeline, Bt656StreamGivesTheSameResultsFourPclkLaterAtTheFrameEnd) {
  FpgaConfig bt656 = normalised_config();
  bt656.stream_format = StreamFormat::kBt656;
  Rig dvp(normalised_config(), 2);
  Rig emb(bt656, 2);
  EXPECT_EQ(emb.fpga.sync_errors(0) + emb.fpga.sync_errors(1), 0U);
  ASSERT_EQ(emb.out.blobs[0].size(), 2U);
  EXPECT_EQ(emb.out.blobs[0][1].result.classes[0].count,
            dvp.out.blobs[0][1].result.classes[0].count);
  // The EAV's XY comes 4 PCLK after the last byte instead of HREF low after 1: 3 PCLK later, to
  // a port cycle (frame 0: nothing else on the port).
  const Tick later =
      emb.out.blobs[0][0].header.available_tick - dvp.out.blobs[0][0].header.available_tick;
  EXPECT_GE(later, 3 * kPclk - kPort);
  EXPECT_LE(later, 3 * kPclk + kPort);
  EXPECT_EQ(emb.out.vergence[0][0].result.dx, kShiftX / 2);
}

TEST(FpgaResources, DefaultDesignFitsTheEp3c25) {
  const ResourceReport report =
      make_resource_report(fpga_stage_resources(FpgaConfig{}), FpgaDevice{});
  EXPECT_TRUE(report.fits());
  // The correlator: 21 9×9 multipliers in 11 blocks, 60'816 RAM bits in 17 M9K (its header).
  const auto verg =
      std::find_if(report.stages.begin(), report.stages.end(),
                   [](const StageResources& s) { return s.stage == "vergence_correlator"; });
  ASSERT_NE(verg, report.stages.end());
  EXPECT_EQ(verg->multiplier_blocks_18x18, 11);
  EXPECT_EQ(verg->m9k_blocks, 17);
  EXPECT_EQ(report.total.multiplier_blocks_18x18, 12);  // + the gaze stabiliser's one
  EXPECT_LE(report.total.m9k_blocks, 66);
  EXPECT_LE(report.total.ram_bits, 608'256);
  EXPECT_NO_THROW(require_fit(report));
  const auto json = to_json(report);
  EXPECT_TRUE(json["fits"].get<bool>());
  EXPECT_EQ(json["total"]["multiplier_blocks_18x18"].get<int>(), 12);
}

TEST(FpgaResources, OverBudgetConfigurationIsRefusedNamingTheStage) {
  FpgaConfig big;
  big.dma[1].fifo_bytes = 64 * 1024;  // 64 blocks of 1K×9 on its own
  const ResourceReport report = make_resource_report(fpga_stage_resources(big), FpgaDevice{});
  EXPECT_FALSE(report.fits());
  try {
    require_fit(report, ErrorContext{"scene.yaml", 12, 0, {}, ""});
    FAIL() << "expected a SimError";
  } catch (const SimError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dma_port_1"), std::string::npos) << what;
    EXPECT_NE(what.find("M9K"), std::string::npos) << what;
    EXPECT_NE(what.find("scene.yaml"), std::string::npos) << what;
  }
  // Multipliers: a 64×64 template needs 32 blocks; with a device of 24 it does not fit.
  FpgaConfig wide;
  wide.vergence.template_px = 64;
  FpgaDevice small;
  small.multiplier_blocks_18x18 = 24;
  const ResourceReport r2 = make_resource_report(fpga_stage_resources(wide), small);
  EXPECT_FALSE(r2.fits());
  EXPECT_THROW(require_fit(r2), SimError);
}

}  // namespace
}  // namespace bunnysim
