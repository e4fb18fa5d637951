#include "sim/fpga/video_pipeline.h"

#include <algorithm>
#include <cmath>

#include "sim/core/error.h"
#include "sim/core/simulator.h"

namespace bunnysim {

namespace {

// The camera port's core side: 2 synchroniser cycles, one byte a cycle, 1 cycle into the
// sub-sampler's and blob tracker's input register.
constexpr StageTiming kCameraPortTiming{Cycles(2), Cycles(1), Cycles(1)};

ClockDomain core_clock_for(const FpgaConfig& config) {
  if (!(config.core_clock_hz > 0.0) || !std::isfinite(config.core_clock_hz)) {
    throw SimError("fpga.core_clock_mhz must be a positive number");
  }
  return ClockDomain::from_frequency("fpga_core", config.core_clock_hz);
}

const FpgaConfig& checked(const FpgaConfig& config) {
  if (config.cdc_fifo_bytes < 1) throw SimError("fpga.cdc_fifo_bytes must be at least 1");
  if (config.correlator_fifo_px < 1) throw SimError("fpga.correlator_fifo_px must be at least 1");
  return config;
}

}  // namespace

/// One camera port and the stages behind it.
struct FpgaVideoPipeline::EyePath {
  EyePath(const Ov7670Timing& timing, const FpgaConfig& config)
      : generator(timing, config.stream_format),
        extractor(timing, config.stream_format),
        luma(timing),
        blobs(timing, config.blob_classes),
        frame_yuyv(generator.frame_bytes(), 0),
        beats(static_cast<std::size_t>(generator.line_beats())),
        y_image(static_cast<std::size_t>(timing.width_px() / 2 * (timing.height_px() / 2)), 0) {}

  CameraStreamGenerator generator;
  SyncExtractor extractor;
  LumaSubsampler luma;
  BlobTracker blobs;
  std::vector<std::uint8_t> frame_yuyv;  // the rows received so far (the generator reads frames)
  std::vector<CameraBeat> beats;         // one line of beats
  std::vector<std::uint8_t> y_image;     // the sub-sampled frame being assembled

  std::int64_t frame_index = -1;
  Tick capture_tick = 0;
  std::int64_t gaps = 0;  // idle gaps generated (for the fractional idle beats)
  bool streamed = false;  // a frame's trailing lines have been generated

  // This frame's functional results.
  bool frame_ended = false;
  bool frame_good = true;
  SyncErrorCounts errors{};
  BlobFrameResult blob_result{};
  std::uint64_t sync_errors_total = 0;

  // Timing.
  Tick cdc_ready = 0;
  std::int64_t cdc_high_water = 0;
  std::int64_t cdc_overflow_frame = 0;
  std::int64_t cdc_overflow_total = 0;
  Tick y_available = 0;
  Tick blob_available = 0;
};

/// The sync extractor's consumer: feeds the stages of one eye.
struct FpgaVideoPipeline::Consumer {
  FpgaVideoPipeline* p;
  int eye;

  struct YSinkImpl {
    FpgaVideoPipeline* p;
    int eye;
    void on_y(const YRun& r) {
      EyePath& e = *p->eyes_[static_cast<std::size_t>(eye)];
      YImageWriter{e.y_image, p->config_.vergence.width_px}.on_y(r);
      if (eye == 0) {
        p->correlator_.push_left(r);
      } else if (p->correlator_.push_right(r)) {
        p->vergence_done_ = true;
      }
    }
  };

  void on_frame_start(const FrameStart&) {
    EyePath& e = *p->eyes_[static_cast<std::size_t>(eye)];
    const auto frame = static_cast<std::uint32_t>(e.frame_index);
    e.luma.begin_frame(frame);
    e.blobs.begin_frame(frame);
    e.frame_ended = false;
    if (eye == 0) {
      p->correlator_.begin_left_frame(frame);
    } else {
      p->correlator_.begin_right_frame(frame);
      p->vergence_done_ = false;
    }
  }
  void on_active(const ActiveRun& run) {
    EyePath& e = *p->eyes_[static_cast<std::size_t>(eye)];
    YSinkImpl sink{p, eye};
    e.luma.push(run, sink);
    e.blobs.push(run);
  }
  void on_line_end(const LineEnd&) {}
  void on_frame_end(const FrameEnd& end) {
    EyePath& e = *p->eyes_[static_cast<std::size_t>(eye)];
    e.blob_result = e.blobs.end_frame(end.good);
    e.frame_ended = true;
    e.frame_good = end.good;
    e.errors = end.errors;
    for (const std::uint32_t n : end.errors)
      e.sync_errors_total += n;
    if (eye == 0) {
      p->correlator_.end_left_frame(end.good);
    } else {
      p->correlator_.end_right_frame(end.good);
    }
  }
};

/// A burst of bytes for a DMA port, and what it completes.
struct FpgaVideoPipeline::Transfer {
  enum class What : std::uint8_t { kYHeader, kYRow, kYLastRow, kBlob, kVergence };
  int port = 0;
  UniformBurst burst;
  What what = What::kYRow;
};

FpgaVideoPipeline::FpgaVideoPipeline(Simulator& sim, std::string name, const Ov7670Timing& timing,
                                     const FpgaConfig& config,
                                     std::optional<RandomStream> jitter_stream)
    : Component(sim, std::move(name)),
      timing_(timing),
      config_(checked(config)),
      core_(core_clock_for(config)),
      correlator_(config.vergence, std::move(jitter_stream)) {
  for (int e = 0; e < 2; ++e) {
    eyes_[static_cast<std::size_t>(e)] = std::make_unique<EyePath>(timing_, config_);
    ports_[static_cast<std::size_t>(e)] =
        std::make_unique<DmaPort>(*this, e, config_.dma[static_cast<std::size_t>(e)]);
  }
  if (timing_.width_px() / 2 != config_.vergence.width_px ||
      timing_.height_px() / 2 != config_.vergence.height_px) {
    throw SimError("fpga.vergence: the correlator's image must be the sub-sampled " +
                   std::to_string(timing_.width_px() / 2) + "x" +
                   std::to_string(timing_.height_px() / 2) + " Y image");
  }
}

FpgaVideoPipeline::~FpgaVideoPipeline() = default;

void FpgaVideoPipeline::connect(CameraRig& rig) {
  if (config_.fidelity == FpgaFidelity::kPerLine) {
    rig.add_line_sink([this](const CameraLine& line) { push_line(line); });
  } else {
    rig.add_sink([this](const StereoFrame& frame) { push_frame(frame); });
  }
}

std::uint64_t FpgaVideoPipeline::sync_errors(int eye) const {
  return eyes_.at(static_cast<std::size_t>(eye))->sync_errors_total;
}

std::int64_t FpgaVideoPipeline::cdc_overflow_bytes(int eye) const {
  return eyes_.at(static_cast<std::size_t>(eye))->cdc_overflow_total;
}

void FpgaVideoPipeline::begin_frame(int eye, std::int64_t frame_index, Tick capture_tick) {
  EyePath& e = *eyes_[static_cast<std::size_t>(eye)];
  e.frame_index = frame_index;
  e.capture_tick = capture_tick;
  if (eye == 0) {
    // The template captured in this left frame is searched in the next right frame.
    vergence_template_capture_ = last_capture_[0];
  }
}

void FpgaVideoPipeline::generate_and_extract(int eye, const CameraLine& line) {
  EyePath& e = *eyes_[static_cast<std::size_t>(eye)];
  const int bytes = timing_.line_bytes();
  const std::span<const std::uint8_t> row = line.yuyv[static_cast<std::size_t>(eye)];
  if (static_cast<int>(row.size()) != bytes) fail("camera line of the wrong length");
  std::copy(row.begin(), row.end(), e.frame_yuyv.begin() + std::ptrdiff_t{line.row} * bytes);
  Consumer consumer{this, eye};
  const auto frame = static_cast<std::uint32_t>(line.frame_index);
  const auto push_line_beats = [&](int frame_line) {
    e.generator.generate_line(e.frame_yuyv, frame, frame_line, e.beats);
    e.extractor.push(e.beats, consumer);
  };
  const int first_active = e.generator.first_active_line();
  if (line.row == 0) {
    if (e.streamed) {
      // The idle time after the previous frame's last line: a fractional number of beats, so
      // gap k has floor((k+1)·idle/P) − floor(k·idle/P) of them.
      const Tick idle = timing_.idle_ticks();
      const Tick p = timing_.pclk_period_ticks();
      std::int64_t n = (e.gaps + 1) * idle / p - e.gaps * idle / p;
      std::int64_t done = 0;
      while (n > 0) {
        const auto chunk = std::min<std::int64_t>(n, static_cast<std::int64_t>(e.beats.size()));
        std::span<CameraBeat> out(e.beats.data(), static_cast<std::size_t>(chunk));
        e.generator.generate_idle(out, done);
        e.extractor.push(out, consumer);
        n -= chunk;
        done += chunk;
      }
      ++e.gaps;
    }
    for (int l = 0; l < first_active; ++l)
      push_line_beats(l);
  }
  push_line_beats(first_active + line.row);
  if (line.row == timing_.height_px() - 1) {
    for (int l = first_active + timing_.height_px(); l < e.generator.frame_lines(); ++l) {
      push_line_beats(l);
    }
    e.streamed = true;
  }
}

void FpgaVideoPipeline::push_line(const CameraLine& line) {
  for (int eye = 0; eye < 2; ++eye) {
    if (line.row == 0) begin_frame(eye, line.frame_index, line.capture_tick);
    generate_and_extract(eye, line);
  }
  time_row(line.row, line.tick, line.tick);
  if (line.row == timing_.height_px() - 1) finish_frame();
}

void FpgaVideoPipeline::push_frame(const StereoFrame& frame) {
  const int height = timing_.height_px();
  const int bytes = timing_.line_bytes();
  for (int eye = 0; eye < 2; ++eye) {
    const CameraFrame& f = frame.eyes[static_cast<std::size_t>(eye)];
    if (f.yuyv.size() != static_cast<std::size_t>(bytes) * static_cast<std::size_t>(height)) {
      fail("camera frame without its YUYV image");
    }
    begin_frame(eye, f.frame_index, f.capture_tick);
    Consumer{this, eye}.on_frame_start(FrameStart{static_cast<std::uint32_t>(f.frame_index)});
  }
  const Tick last_offset = timing_.row_offset_ticks(height - 1);
  for (int r = 0; r < height; ++r) {
    std::array<Tick, 2> t_end{};
    for (int eye = 0; eye < 2; ++eye) {
      const CameraFrame& f = frame.eyes[static_cast<std::size_t>(eye)];
      Consumer consumer{this, eye};
      const auto fi = static_cast<std::uint32_t>(f.frame_index);
      consumer.on_active(
          ActiveRun{fi, r, 0,
                    std::span<const std::uint8_t>(f.yuyv.data() + std::ptrdiff_t{r} * bytes,
                                                  static_cast<std::size_t>(bytes))});
      if (r == height - 1) consumer.on_frame_end(FrameEnd{fi, true, height, {}});
      t_end[static_cast<std::size_t>(eye)] =
          f.available_tick - (last_offset - timing_.row_offset_ticks(r));
    }
    time_row(r, t_end[0], t_end[1]);
  }
  finish_frame();
}

void FpgaVideoPipeline::time_row(int row, Tick t_end_left, Tick t_end_right) {
  const Tick pclk = timing_.pclk_period_ticks();
  const Tick core = core_.period();
  const int bytes = timing_.line_bytes();
  const int height = timing_.height_px();
  const int t = config_.vergence.template_px;
  const int width_y = config_.vergence.width_px;
  const int height_y = config_.vergence.height_px;
  // A message read out of its registers one byte a core cycle.
  const auto burst_of = [&](Tick first, int n_bytes) {
    return UniformBurst::spaced(first, core, n_bytes);
  };
  std::array<Transfer, 8> transfers{};
  std::size_t n = 0;
  for (int eye = 0; eye < 2; ++eye) {
    EyePath& e = *eyes_[static_cast<std::size_t>(eye)];
    const Tick t_end = eye == 0 ? t_end_left : t_end_right;
    // Camera port: byte b written into the CDC FIFO one PCLK after it left the sensor.
    const UniformBurst in{t_end - (bytes - 2) * pclk, t_end + pclk, bytes};
    const BurstService cdc =
        serve_burst(in, core_, kCameraPortTiming, e.cdc_ready, config_.cdc_fifo_bytes);
    e.cdc_ready = cdc.ready;
    e.cdc_high_water = std::max(e.cdc_high_water, cdc.max_occupancy);
    e.cdc_overflow_frame += cdc.overflowed;
    e.cdc_overflow_total += cdc.overflowed;
    if (row % 2 == 1) {
      // Sub-sampled row R: pixel X leaves with byte 4X + 2 (one cycle in the sub-sampler).
      const int out_row = row / 2;
      const auto out_of_byte = [&](int b) {
        return item_start(in, core_, kCameraPortTiming, cdc, b) +
               core_.cycles_to_ticks(kCameraPortTiming.latency);
      };
      const UniformBurst y{out_of_byte(2), out_of_byte(bytes - 2), width_y};
      if (out_row == 0)
        transfers[n++] = {eye, burst_of(y.first, kDmaHeaderBytes), Transfer::What::kYHeader};
      transfers[n++] = {
          eye, y, out_row == height_y - 1 ? Transfer::What::kYLastRow : Transfer::What::kYRow};
      if (eye == 1 && out_row >= t - 1) {
        // Position X − (t − 1) starts with pixel X, one every t cycles.
        const UniformBurst positions{y.at(t - 1), y.last, width_y - t + 1};
        const BurstService c = serve_burst(positions, core_, {Cycles(0), Cycles(t), Cycles(0)},
                                           correlator_ready_, config_.correlator_fifo_px);
        correlator_ready_ = c.ready;
        correlator_high_water_ = std::max(correlator_high_water_, c.max_occupancy);
        correlator_overflow_frame_ += c.overflowed;
        correlator_overflow_total_ += c.overflowed;
        // (vergence_done_: the functional search of this row completed; it ran first)
        if (out_row == height_y - 1 && vergence_done_) {
          const Tick result = c.last_start + core_.cycles_to_ticks(
                                                 Cycles(correlator_.costs().result_latency_cycles));
          for (int p = 0; p < 2; ++p) {
            transfers[n++] = {p, burst_of(result, kDmaHeaderBytes + kVergenceBytes),
                              Transfer::What::kVergence};
          }
        }
      }
    }
    if (row == height - 1) {
      // The frame end is seen 1 PCLK (DVP: HREF low) or 4 PCLK (BT.656: the EAV's XY) after the
      // last byte, registered, synchronised into the core; then the centroid divider runs.
      const int seen = config_.stream_format == StreamFormat::kDvp ? 1 : 4;
      const Tick strobe = core_.first_edge_at_or_after(t_end + (seen + 1) * pclk + 2 * core);
      const Tick result = std::max(strobe, cdc.last_out) +
                          core_.cycles_to_ticks(Cycles(e.blobs.centroid_divider_cycles()));
      transfers[n++] = {eye,
                        burst_of(result, kDmaHeaderBytes + kBlobClassBytes * e.blobs.num_classes()),
                        Transfer::What::kBlob};
    }
  }
  // Each port takes its bursts in the order they arrive.
  std::stable_sort(
      transfers.begin(), transfers.begin() + static_cast<std::ptrdiff_t>(n),
      [](const Transfer& a, const Transfer& b) { return a.burst.first < b.burst.first; });
  for (std::size_t i = 0; i < n; ++i) {
    const Transfer& x = transfers[i];
    const Tick done = ports_[static_cast<std::size_t>(x.port)]->transfer(x.burst);
    EyePath& e = *eyes_[static_cast<std::size_t>(x.port)];
    switch (x.what) {
      case Transfer::What::kYLastRow:
        e.y_available = done;
        break;
      case Transfer::What::kBlob:
        e.blob_available = done;
        break;
      case Transfer::What::kVergence:
        if (x.port == 0) record_.vergence_available_tick = done;
        vergence_available_[static_cast<std::size_t>(x.port)] = done;
        break;
      default:
        break;
    }
  }
}

void FpgaVideoPipeline::finish_frame() {
  FpgaFrameRecord& rec = record_;
  rec.frame_index = eyes_[0]->frame_index;
  rec.capture_tick = eyes_[0]->capture_tick;
  std::array<std::int64_t, 2> dma_overflow{};
  for (int p = 0; p < 2; ++p)
    dma_overflow[static_cast<std::size_t>(p)] =
        ports_[static_cast<std::size_t>(p)]->take_new_overflow();
  for (int eye = 0; eye < 2; ++eye) {
    const auto i = static_cast<std::size_t>(eye);
    EyePath& e = *eyes_[i];
    DmaPort& port = *ports_[i];
    const bool good = e.frame_ended && e.frame_good && e.cdc_overflow_frame == 0;
    YFrameMessage y;
    y.header = {eye,
                eye,
                e.frame_index,
                e.capture_tick,
                e.y_available,
                good && dma_overflow[i] == 0,
                static_cast<std::int32_t>(e.y_image.size()) + kDmaHeaderBytes};
    y.width_px = config_.vergence.width_px;
    y.height_px = config_.vergence.height_px;
    y.y = e.y_image;
    port.deliver(y);
    BlobMessage b;
    b.header = {eye,
                eye,
                e.frame_index,
                e.capture_tick,
                e.blob_available,
                good && dma_overflow[i] == 0,
                kDmaHeaderBytes + kBlobClassBytes * e.blobs.num_classes()};
    b.result = e.blob_result;
    port.deliver(b);
    rec.good[i] = good;
    rec.sync_errors[i] = 0;
    for (const std::uint32_t k : e.errors)
      rec.sync_errors[i] += k;
    rec.blobs[i] = e.blob_result;
    rec.blob_available_tick[i] = e.blob_available;
    rec.y_available_tick[i] = e.y_available;
    rec.cdc_high_water_bytes[i] = e.cdc_high_water;
    rec.cdc_overflow_bytes[i] = e.cdc_overflow_frame;
    rec.dma_high_water_bytes[i] = port.high_water_bytes();
    rec.dma_overflow_bytes[i] = dma_overflow[i];
    last_capture_[i] = e.capture_tick;
  }
  rec.vergence.reset();
  if (vergence_done_ && correlator_.result()) {
    const VergenceResult& v = *correlator_.result();
    rec.vergence = v;
    for (int p = 0; p < 2; ++p) {
      VergenceMessage m;
      m.header = {p,
                  1,
                  eyes_[1]->frame_index,
                  eyes_[1]->capture_tick,
                  vergence_available_[static_cast<std::size_t>(p)],
                  v.template_good && v.search_good && correlator_overflow_frame_ == 0 &&
                      dma_overflow[static_cast<std::size_t>(p)] == 0,
                  kDmaHeaderBytes + kVergenceBytes};
      m.template_capture_tick = vergence_template_capture_;
      m.result = v;
      ports_[static_cast<std::size_t>(p)]->deliver(m);
    }
  }
  rec.correlator_high_water_px = correlator_high_water_;
  rec.correlator_overflow_px = correlator_overflow_frame_;
  for (const auto& sink : record_sinks_)
    sink(rec);
  // Per-frame marks start again.
  for (int eye = 0; eye < 2; ++eye) {
    EyePath& e = *eyes_[static_cast<std::size_t>(eye)];
    e.cdc_high_water = 0;
    e.cdc_overflow_frame = 0;
    e.errors = {};
    ports_[static_cast<std::size_t>(eye)]->reset_high_water();
  }
  correlator_high_water_ = 0;
  correlator_overflow_frame_ = 0;
  vergence_done_ = false;
  ++frames_;
}

}  // namespace bunnysim
