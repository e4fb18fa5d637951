// What the skull FPGA's DMA ports deliver to the processors (docs/fpga.md, "DMA"): the
// sub-sampled Y frames, the colour-blob results and the vergence results, each with the capture
// tick of its camera frame and the tick its last byte reached the processor.
#pragma once

#include <cstdint>
#include <span>

#include "sim/core/time.h"
#include "sim/fpga/blob_tracker.h"
#include "sim/fpga/vergence_correlator.h"

namespace bunnysim {

/// Common to every DMA message.
struct DmaHeader {
  int port = 0;                  ///< 0: the left eye's processor, 1: the right eye's
  int eye = 0;                   ///< 0 left, 1 right (the vergence result: 1, the searched eye)
  std::int64_t frame_index = 0;  ///< camera frame (the searched right frame for vergence)
  Tick capture_tick = 0;         ///< the frame's capture tick (camera clock)
  Tick available_tick = 0;       ///< the message's last byte has reached the processor
  bool good = true;              ///< no sync error and no FIFO overflow touched the data
  std::int32_t bytes = 0;        ///< message length on the port
};

/// A 320×240 Y frame (row-major, one byte a pixel). The span is valid during the call.
struct YFrameMessage {
  DmaHeader header;
  int width_px = 0;
  int height_px = 0;
  std::span<const std::uint8_t> y;
};

/// One eye's colour-blob results for one frame (centroids in Q10.6 of the 640×480 image).
struct BlobMessage {
  DmaHeader header;
  BlobFrameResult result;
};

/// The vergence result: the template of left frame result.template_frame searched in right
/// frame result.search_frame (header.frame_index); header.capture_tick is the right frame's,
/// template_capture_tick the left frame's.
struct VergenceMessage {
  DmaHeader header;
  Tick template_capture_tick = 0;
  VergenceResult result;
};

/// Message lengths on the port: a 16-byte header (kind, frame, capture tick) and the payload.
inline constexpr int kDmaHeaderBytes = 16;
inline constexpr int kBlobClassBytes = 16;  ///< count, cx, cy, bounding box
inline constexpr int kVergenceBytes = 8;    ///< dx, dy, score

}  // namespace bunnysim
