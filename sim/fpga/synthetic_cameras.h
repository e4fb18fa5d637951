// A stand-in for the eye cameras that sends fixed YUYV frames to the FPGA pipeline with the
// OV7670's timing (global shutter, no exposure time): row r of frame f leaves at
// f·T_frame + capture offset + r·tLINE + 1280 PCLK, as CameraRig sends rendered rows. For tests
// and benchmarks of the pipeline without rendering.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/fpga/video_pipeline.h"

namespace bunnysim {

class SyntheticCameras : public Component {
 public:
  /// Sends `yuyv[eye]` (each timing.line_bytes() × height bytes) every frame, from frame 0.
  SyntheticCameras(Simulator& sim, std::string name, FpgaVideoPipeline& fpga,
                   const Ov7670Timing& timing, std::array<std::vector<std::uint8_t>, 2> yuyv);

  /// The tick row `r` of frame `f` leaves the sensor.
  [[nodiscard]] Tick row_tick(std::int64_t f, int r) const;
  /// Frame f's capture tick.
  [[nodiscard]] Tick capture_tick(std::int64_t f) const;

 private:
  void send();

  FpgaVideoPipeline& fpga_;
  Ov7670Timing timing_;
  StereoFrame frame_;
  std::int64_t frame_index_ = 0;
  int row_ = 0;
  Event event_;
};

}  // namespace bunnysim
