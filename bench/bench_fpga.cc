// The skull FPGA's whole video pipeline (sim/fpga/video_pipeline.h) on two 30 fps camera
// streams of the football scene's first frame pair (rendered once, not timed): sync extraction
// (per-line only), both sub-samplers and blob trackers, the vergence correlator (eq. 2) and the DMA
// ports, for one simulated second per iteration. Issue 5's goal: at least 5x real time per-line,
// 20x per-frame, on one core. Reported as ms of host time per simulated second and the real-time
// factor.
#include <benchmark/benchmark.h>

#include "sim/core/simulator.h"
#include "sim/fpga/synthetic_cameras.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_loader.h"

namespace bunnysim {
namespace {

/// Both eyes of the football scene at its start (rendered once, YUYV): the content the blob
/// trackers see in a run (their cost depends on how many pixels fall into a class; the
/// correlator's and the sub-samplers' do not).
std::array<std::vector<std::uint8_t>, 2> football_frames() {
  auto built =
      build_scene(load_scene(std::string(BUNNYSIM_SOURCE_DIR) + "/scenes/football.yaml", {}));
  attach_cameras(*built);
  StereoFrame frame;
  built->cameras->render_now(frame);
  return {frame.eyes[0].yuyv, frame.eyes[1].yuyv};
}

void run_pipeline(benchmark::State& state, FpgaFidelity fidelity) {
  const Ov7670Timing timing;
  FpgaConfig config;
  config.fidelity = fidelity;
  Simulator sim(1);
  auto& fpga = sim.add<FpgaVideoPipeline>("fpga", timing, config);
  static const std::array<std::vector<std::uint8_t>, 2> frames = football_frames();
  sim.add<SyntheticCameras>("cameras", fpga, timing, frames);
  std::int64_t results = 0;
  fpga.port(0).add_vergence_sink([&](const VergenceMessage&) { ++results; });
  sim.run_until(kTicksPerSecond / 2);  // warm-up: buffers, first template
  Tick end = sim.now();
  for (auto _ : state) {
    end += kTicksPerSecond;
    sim.run_until(end);
  }
  const double sim_s = static_cast<double>(state.iterations());
  state.counters["frames_per_sim_s"] = static_cast<double>(fpga.frames_processed()) / (0.5 + sim_s);
  state.counters["vergence_results"] = static_cast<double>(results);
  state.counters["real_time_factor"] =
      benchmark::Counter(sim_s, benchmark::Counter::kIsRate);  // simulated seconds per host second
}

void BM_FpgaPipelinePerLine(benchmark::State& state) {
  run_pipeline(state, FpgaFidelity::kPerLine);
}
BENCHMARK(BM_FpgaPipelinePerLine)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_FpgaPipelinePerFrame(benchmark::State& state) {
  run_pipeline(state, FpgaFidelity::kPerFrame);
}
BENCHMARK(BM_FpgaPipelinePerFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace
}  // namespace bunnysim

BENCHMARK_MAIN();
