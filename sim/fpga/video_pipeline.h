// The skull FPGA's video pipeline as a clocked component (docs/fpga.md, "Timing"): both camera
// ports (sync extraction in each camera's pixel-clock domain, a clock-domain-crossing FIFO into
// the 200 MHz core), the luma sub-samplers and colour-blob trackers, the vergence correlator and
// the two DMA ports to the processors.
//
// Inputs:  each row of both eyes as it leaves the sensors (CameraRig line sink; per-line
//          fidelity) or each completed stereo frame (CameraRig frame sink; per-frame fidelity).
// Outputs: through port(0) and port(1): Y frames, blob results and vergence results at the
//          ticks their last byte reaches the processor; one FpgaFrameRecord per frame (for
//          fpga.csv) at the tick of the frame's last row.
//
// Timing of row r of an eye whose last byte leaves the sensor at t_end (PCLK period P, core
// period T = 5 ns; every stage declares its StageTiming, sim/fpga/burst_timing.h):
//   byte b leaves the sensor at t_end − (1279 − b)·P, is registered by the sync extractor one
//   PCLK later and written into the CDC FIFO; 2 synchroniser cycles later the core reads it (one
//   byte a cycle) into the sub-sampler and the blob tracker (1 cycle, their input register).
//   Sub-sampled pixel X of output row R leaves with byte 4X + 2 of camera row 2R + 1.
//   Correlator: position X − (t−1) of window row R − (t−1) starts with pixel X of right row R,
//   one every t cycles; its result is out result_latency_cycles (35) after the last position of
//   the right frame's last row starts.
//   Blob results: the frame end is seen 1 PCLK (DVP: HREF low) or 4 PCLK (BT.656: EAV) after
//   the last byte, registered, synchronised (2 cycles), then the divider runs 128 cycles.
//   DMA: a port moves one byte a cycle of its own clock (sim/fpga/dma_port.h); a Y frame is its
//   16-byte header and its rows as the sub-sampler emits them; results are queued at once.
// Per-frame fidelity runs the same per-row arithmetic over all rows when the frame is complete,
// so it gives the same ticks; only the beats and the sync extraction are skipped (so stream
// errors cannot occur in it).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/core/clock_domain.h"
#include "sim/core/component.h"
#include "sim/fpga/blob_tracker.h"
#include "sim/fpga/burst_timing.h"
#include "sim/fpga/camera_stream.h"
#include "sim/fpga/dma_port.h"
#include "sim/fpga/fpga_config.h"
#include "sim/fpga/luma_subsampler.h"
#include "sim/fpga/sync_extractor.h"
#include "sim/fpga/vergence_correlator.h"
#include "sim/sensors/camera_rig.h"

namespace bunnysim {

/// What the pipeline did with one frame of both eyes: a row of fpga.csv (docs/outputs.md).
struct FpgaFrameRecord {
  std::int64_t frame_index = 0;
  Tick capture_tick = 0;
  std::array<bool, 2> good{};                  ///< per eye: no sync error, no overflow
  std::array<std::uint32_t, 2> sync_errors{};  ///< per eye, this frame
  std::array<BlobFrameResult, 2> blobs{};
  std::array<Tick, 2> blob_available_tick{};  ///< at the processor (port = eye)
  std::array<Tick, 2> y_available_tick{};     ///< the Y frame at the processor
  /// The vergence result completed during this (right) frame, if any.
  std::optional<VergenceResult> vergence;
  Tick vergence_available_tick = 0;  ///< at port 0
  std::array<std::int64_t, 2> cdc_high_water_bytes{};
  std::int64_t correlator_high_water_px = 0;
  std::array<std::int64_t, 2> dma_high_water_bytes{};
  std::array<std::int64_t, 2> cdc_overflow_bytes{};
  std::int64_t correlator_overflow_px = 0;
  std::array<std::int64_t, 2> dma_overflow_bytes{};
};

class FpgaVideoPipeline : public Component {
 public:
  using FrameRecordSink = std::function<void(const FpgaFrameRecord&)>;

  /// Throws SimError for a configuration a stage rejects (classes, template, ports, a core clock
  /// ≤ 0 or FIFO depths < 1). The resource check is separate (fpga_resources.h).
  FpgaVideoPipeline(Simulator& sim, std::string name, const Ov7670Timing& timing,
                    const FpgaConfig& config, std::optional<RandomStream> jitter_stream = {});
  ~FpgaVideoPipeline() override;

  /// Feeds the pipeline from `rig`: its rows (per-line) or its frames (per-frame).
  void connect(CameraRig& rig);
  /// Per-line input: both eyes' row `line.row`, at its tick (rows in order, frames in order).
  void push_line(const CameraLine& line);
  /// Per-frame input: both eyes' complete frame, at its available tick.
  void push_frame(const StereoFrame& frame);

  DmaPort& port(int index) { return *ports_.at(static_cast<std::size_t>(index)); }
  void add_frame_record_sink(FrameRecordSink sink) { record_sinks_.push_back(std::move(sink)); }

  [[nodiscard]] const FpgaConfig& config() const { return config_; }
  [[nodiscard]] const ClockDomain& core_clock() const { return core_; }
  [[nodiscard]] const VergenceCorrelator& correlator() const { return correlator_; }
  /// Sync errors per eye since the start (per-line fidelity only).
  [[nodiscard]] std::uint64_t sync_errors(int eye) const;
  [[nodiscard]] std::int64_t frames_processed() const { return frames_; }
  /// Bytes lost to a full CDC FIFO, per eye, in all.
  [[nodiscard]] std::int64_t cdc_overflow_bytes(int eye) const;
  [[nodiscard]] std::int64_t correlator_overflow_px() const { return correlator_overflow_total_; }

 private:
  struct EyePath;
  struct Consumer;
  struct Transfer;

  void begin_frame(int eye, std::int64_t frame_index, Tick capture_tick);
  void process_row_functional(int eye, int row, std::span<const std::uint8_t> yuyv);
  void generate_and_extract(int eye, const CameraLine& line);
  void time_row(int row, Tick t_end_left, Tick t_end_right);
  void finish_frame();

  Ov7670Timing timing_;
  FpgaConfig config_;
  ClockDomain core_;
  VergenceCorrelator correlator_;
  std::array<std::unique_ptr<EyePath>, 2> eyes_;
  std::array<std::unique_ptr<DmaPort>, 2> ports_;
  Tick correlator_ready_ = 0;
  std::int64_t correlator_high_water_ = 0;
  std::int64_t correlator_overflow_frame_ = 0;
  std::int64_t correlator_overflow_total_ = 0;
  bool vergence_done_ = false;  // the right frame's search completed (functional)
  std::optional<VergenceResult> vergence_result_;
  Tick vergence_template_capture_ = 0;
  std::array<Tick, 2> vergence_available_{};  // the result at each port
  std::array<Tick, 2> last_capture_{};        // capture tick of each eye's previous frame
  FpgaFrameRecord record_;
  std::vector<FrameRecordSink> record_sinks_;
  std::int64_t frames_ = 0;
};

}  // namespace bunnysim
