// Configuration of the skull FPGA model (scene keys `fpga.*`, docs/scenes.md; docs/fpga.md):
// fidelity, the camera stream format, the core clock, FIFO depths, the colour classes, the
// vergence correlator, the two DMA ports and the device the design must fit.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/core/time.h"
#include "sim/fpga/blob_tracker.h"
#include "sim/fpga/camera_stream.h"
#include "sim/fpga/vergence_correlator.h"

namespace bunnysim {

/// How much of the timing the model works out as the video streams.
enum class FpgaFidelity : std::uint8_t {
  /// Default: every camera line's bytes are generated as pixel-clock beats, sync-extracted and
  /// timed through each stage as the line leaves the sensor.
  kPerLine,
  /// For long runs: a whole frame at once, at its last line, straight from the YUYV rows (no
  /// beats, no sync extraction); the same per-line timing arithmetic gives the same output ticks.
  kPerFrame,
};

/// One DMA port to a processor's camera interface (docs/fpga.md, "DMA").
struct DmaPortConfig {
  /// Bytes a second the port moves: 8 bits a cycle of the processor's camera-interface clock
  /// (the PXA270 Quick Capture Interface samples at up to 26 MHz; 24 MHz here, the cameras' own).
  double bandwidth_bytes_per_s = 24e6;
  /// The port's output FIFO (a dual-clock FIFO in M9K), bytes.
  int fifo_bytes = 2048;
};

/// The device's budget (Altera Cyclone III EP3C25, DESIGN.md §5).
struct FpgaDevice {
  std::string name = "EP3C25";
  int logic_elements = 24'624;
  int m9k_blocks = 66;
  int ram_bits = 608'256;
  int multiplier_blocks_18x18 = 66;  ///< each also usable as two 9×9
};

struct FpgaConfig {
  /// The video pipeline runs whenever the eye cameras run (and this is set).
  bool enabled = true;
  FpgaFidelity fidelity = FpgaFidelity::kPerLine;
  StreamFormat stream_format = StreamFormat::kDvp;
  double core_clock_hz = 200e6;
  /// Depth of each camera port's clock-domain-crossing FIFO (bytes, pixel clock → core clock).
  int cdc_fifo_bytes = 16;
  /// Depth of the correlator's input FIFO (sub-sampled pixels), in front of its line buffers.
  int correlator_fifo_px = 32;
  std::vector<BlobClass> blob_classes = default_blob_classes();
  VergenceConfig vergence;
  /// Port 0 carries the left eye's Y frames and centroids, port 1 the right eye's; both carry
  /// the vergence results.
  std::array<DmaPortConfig, 2> dma;
  FpgaDevice device;
};

/// "per_line" / "per_frame".
const char* to_string(FpgaFidelity fidelity);

}  // namespace bunnysim
