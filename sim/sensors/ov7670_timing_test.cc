// The OV7670 VGA timing against the datasheet's figures (OmniVision OV7670/OV7171 preliminary
// datasheet, "VGA Frame Timing": tLINE = 784 tP, tP = 2 tPCLK for YUV/RGB, VSYNC 3 tLINE, 17 tLINE
// to the first HREF, 480 active lines, 10 tLINE after, 510 tLINE a frame; 24 MHz for 30 fps
// VGA) and the rounding rule of sim/core/clock_domain.h (period rounded once to the nearest ps).
#include "sim/sensors/ov7670_timing.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/core/error.h"
#include "sim/model/robot_model.h"
#include "sim/sensors/camera_rig.h"

namespace bunnysim {
namespace {

TEST(Ov7670Timing, DefaultFiguresInTicks) {
  const Ov7670Timing t;
  EXPECT_EQ(t.pclk_period_ticks(), 41'667);  // 1e12 / 24e6 = 41'666.67 -> 41'667
  EXPECT_EQ(t.width_px(), 640);
  EXPECT_EQ(t.height_px(), 480);
  EXPECT_EQ(t.bytes_per_pixel(), 2);
  EXPECT_EQ(t.line_bytes(), 1280);
  EXPECT_EQ(t.line_cycles().count(), 1568);  // 784 tP × 2 PCLK
  EXPECT_EQ(t.first_active_line(), 20);      // 3 VSYNC + 17 back porch
  EXPECT_EQ(t.front_porch_lines(), 10);
  EXPECT_EQ(t.line_period_ticks(), 1568 * 41'667);
  EXPECT_EQ(t.line_period_ticks(), 65'333'856);
  EXPECT_EQ(t.line_readout_ticks(), 53'333'760);
  EXPECT_EQ(t.vsync_ticks(), 3 * 65'333'856);
  EXPECT_EQ(t.capture_offset_ticks(), 20 * 65'333'856);
  EXPECT_EQ(t.frame_lines_ticks(), 33'320'266'560);
  EXPECT_EQ(t.readout_ticks(), (479 * 1568 + 1280) * Tick{41'667});
  EXPECT_EQ(t.readout_ticks(), 31'348'250'784);
  EXPECT_EQ(t.frame_start_to_available_ticks(), t.capture_offset_ticks() + t.readout_ticks());
}

TEST(Ov7670Timing, FramePeriodIsTheThirtyHertzClockAndFitsTheFrame) {
  const Ov7670Timing t;
  EXPECT_EQ(t.frame_period_ticks(), ClockDomain::from_frequency("frame", 30.0).period());
  EXPECT_GE(t.frame_period_ticks(), t.frame_lines_ticks());
  EXPECT_EQ(t.idle_ticks(), 13'066'773);                 // 0.2 tLINE of stretch at 30 fps
  EXPECT_LT(t.idle_ticks(), t.line_period_ticks() / 4);  // datasheet: 24 MHz is 30 fps
  // The frame ends (available) before the next frame starts.
  EXPECT_LT(t.frame_start_to_available_ticks(), t.frame_period_ticks());
}

// Against the exact rational times of a 24 MHz clock: rounding the period once (8 ppm) keeps
// every instant within n × 0.5 ps of the exact value for the n-th PCLK period.
TEST(Ov7670Timing, WithinHalfAPicosecondPerPeriodOfTheExactClock) {
  const Ov7670Timing t;
  const std::int64_t n = 479 * 1568 + 1280;  // PCLK periods to availability
  const Tick exact = 31'348'000'000;         // 752'352 / 24 MHz = 31.348 ms exactly
  EXPECT_EQ(n * 1'000'000'000'000 / 24'000'000, exact);
  EXPECT_LE(std::llabs(t.readout_ticks() - exact), n / 2);
}

TEST(Ov7670Timing, ByteTimesStepOnePclkInALineAndOneLineBetweenRows) {
  const Ov7670Timing t;
  const Tick p = t.pclk_period_ticks();
  EXPECT_EQ(t.byte_offset_ticks(0, 0), 0);
  EXPECT_EQ(t.byte_offset_ticks(0, 1), p);
  EXPECT_EQ(t.byte_offset_ticks(0, 1279), 1279 * p);
  EXPECT_EQ(t.byte_offset_ticks(1, 0), t.line_period_ticks());
  EXPECT_EQ(t.byte_offset_ticks(479, 1279) + p, t.readout_ticks());
  for (int row = 0; row < t.height_px(); row += 37) {
    EXPECT_EQ(t.row_offset_ticks(row), row * t.line_period_ticks());
    EXPECT_EQ(t.row_start_from_frame_start_ticks(row), (20 + row) * t.line_period_ticks());
    EXPECT_EQ(t.byte_cycle(row, 5).count(), row * 1568 + 5);
    // The HREF-low gap between the last byte of a row and the first of the next: 288 PCLK.
    if (row + 1 < t.height_px()) {
      EXPECT_EQ(t.byte_offset_ticks(row + 1, 0) - t.byte_offset_ticks(row, 1279), 289 * p);
    }
  }
}

// A pixel clock built by ClockDomain with its offset at the capture tick has an edge at every
// byte, so the FPGA model's camera port can run on it.
TEST(Ov7670Timing, ByteTimesAreEdgesOfTheSamePixelClockDomain) {
  const Ov7670Timing t;
  const Tick capture = 5 * t.frame_period_ticks() + t.capture_offset_ticks();
  const ClockDomain pclk = ClockDomain::from_frequency("pclk", 24e6, capture);
  for (int row : {0, 1, 239, 479}) {
    for (int byte : {0, 1, 2, 3, 640, 1279}) {
      const Tick tick = capture + t.byte_offset_ticks(row, byte);
      EXPECT_EQ(pclk.first_edge_at_or_after(tick), tick);
    }
  }
}

// Raw Bayer output: tP = tPCLK, one byte a pixel, so the 510-line frame takes 16.66 ms.
TEST(Ov7670Timing, RawModeHasOnePclkPerPixel) {
  Ov7670TimingConfig c;
  c.pclk_per_pixel = 1;
  const Ov7670Timing t(c);
  EXPECT_EQ(t.line_cycles().count(), 784);
  EXPECT_EQ(t.line_bytes(), 640);
  EXPECT_EQ(t.frame_lines_ticks(), 510 * 784 * Tick{41'667});
}

TEST(Ov7670Timing, BadConfigurationIsAnError) {
  Ov7670TimingConfig c;
  c.pclk_hz = 0.0;
  EXPECT_THROW(Ov7670Timing{c}, SimError);
  c = {};
  c.active_pixels = 641;
  EXPECT_THROW(Ov7670Timing{c}, SimError);
  c = {};
  c.line_pixels = 600;
  EXPECT_THROW(Ov7670Timing{c}, SimError);
  c = {};
  c.back_porch_lines = 40;  // 3 + 40 + 480 > 510
  EXPECT_THROW(Ov7670Timing{c}, SimError);
  c = {};
  c.frame_period_ticks = 16'666'666'667;  // 60 fps: shorter than the 510-line frame
  EXPECT_THROW(Ov7670Timing{c}, SimError);
  const Ov7670Timing t;
  EXPECT_THROW((void)t.row_offset_ticks(480), std::out_of_range);
  EXPECT_THROW((void)t.row_offset_ticks(-1), std::out_of_range);
  EXPECT_THROW((void)t.byte_cycle(0, 1280), std::out_of_range);
}

/// A one-link robot with a `width` x `height` camera at `fps`.
std::string camera_urdf(int width, int height, double fps) {
  char fps_text[32];
  std::snprintf(fps_text, sizeof fps_text, "%.17g", fps);
  return R"(<robot name="r"><link name="head"/>
  <bunny:camera name="eye" link="head" width=")" +
         std::to_string(width) + "\" height=\"" + std::to_string(height) +
         "\" hfov_deg=\"60\" fps=\"" + fps_text + "\"/></robot>";
}

/// Whether the camera rig's timing takes a camera of this size and rate.
bool rig_can_time(int width, int height, double fps) {
  SensorMount mount;
  mount.type = SensorMount::Type::kCamera;
  mount.width_px = width;
  mount.height_px = height;
  mount.frame_rate_hz = fps;
  try {
    const Ov7670Timing timing(camera_timing_config(mount));
    return true;
  } catch (const SimError&) {
    return false;
  }
}

// The model loader checks cameras against its own copy of this timing (so that `check` refuses
// what `run` would): both must agree on every size, right at the highest rate and beyond it.
TEST(Ov7670Timing, ModelLoaderAcceptsExactlyTheCamerasTheRigCanTime) {
  for (const auto& [width, height] :
       {std::pair{2, 1}, std::pair{640, 480}, std::pair{642, 482}, std::pair{800, 600},
        std::pair{1280, 960}, std::pair{2048, 2048}}) {
    SensorMount mount;
    mount.width_px = width;
    mount.height_px = height;
    mount.frame_rate_hz = 0.1;
    const double max_fps =
        static_cast<double>(kTicksPerSecond) /
        static_cast<double>(Ov7670Timing(camera_timing_config(mount)).frame_lines_ticks());
    for (const double fps : {0.01, 1.0, 30.0, 60.0, max_fps * (1 - 1e-9), max_fps * (1 + 1e-6)}) {
      SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height) + " at " +
                   std::to_string(fps) + " fps");
      bool loads = true;
      try {
        (void)RobotModel::parse(camera_urdf(width, height, fps), "inline.urdf", "/tmp");
      } catch (const SimError&) {
        loads = false;
      }
      EXPECT_EQ(loads, rig_can_time(width, height, fps));
    }
  }
}

}  // namespace
}  // namespace bunnysim
