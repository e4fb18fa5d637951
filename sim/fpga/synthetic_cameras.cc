#include "sim/fpga/synthetic_cameras.h"

#include "sim/core/error.h"

namespace bunnysim {

SyntheticCameras::SyntheticCameras(Simulator& sim, std::string name, FpgaVideoPipeline& fpga,
                                   const Ov7670Timing& timing,
                                   std::array<std::vector<std::uint8_t>, 2> yuyv)
    : Component(sim, std::move(name)),
      fpga_(fpga),
      timing_(timing),
      event_(*this, "row", Phase::kRender, [this] { send(); }) {
  const auto bytes = static_cast<std::size_t>(timing_.line_bytes()) *
                     static_cast<std::size_t>(timing_.height_px());
  for (int eye = 0; eye < 2; ++eye) {
    auto& image = yuyv[static_cast<std::size_t>(eye)];
    if (image.size() != bytes)
      fail("a synthetic frame must be " + std::to_string(bytes) + " bytes");
    frame_.eyes[static_cast<std::size_t>(eye)].yuyv = std::move(image);
  }
  event_.schedule(row_tick(0, 0));
}

Tick SyntheticCameras::row_tick(std::int64_t f, int r) const {
  return capture_tick(f) + timing_.row_offset_ticks(r) + timing_.line_readout_ticks();
}

Tick SyntheticCameras::capture_tick(std::int64_t f) const {
  return f * timing_.frame_period_ticks() + timing_.capture_offset_ticks();
}

void SyntheticCameras::send() {
  const int bytes = timing_.line_bytes();
  if (fpga_.config().fidelity == FpgaFidelity::kPerLine) {
    CameraLine line;
    line.frame_index = frame_index_;
    line.row = row_;
    line.capture_tick = capture_tick(frame_index_);
    line.tick = now();
    for (int eye = 0; eye < 2; ++eye) {
      line.yuyv[static_cast<std::size_t>(eye)] = std::span<const std::uint8_t>(
          frame_.eyes[static_cast<std::size_t>(eye)].yuyv.data() + std::ptrdiff_t{row_} * bytes,
          static_cast<std::size_t>(bytes));
    }
    fpga_.push_line(line);
  } else if (row_ == timing_.height_px() - 1) {
    for (CameraFrame& f : frame_.eyes) {
      f.frame_index = frame_index_;
      f.capture_tick = capture_tick(frame_index_);
      f.available_tick = now();
    }
    fpga_.push_frame(frame_);
  }
  if (++row_ == timing_.height_px()) {
    row_ = 0;
    ++frame_index_;
  }
  event_.schedule(row_tick(frame_index_, row_));
}

}  // namespace bunnysim
