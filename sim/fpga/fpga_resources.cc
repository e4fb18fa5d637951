#include "sim/fpga/fpga_resources.h"

#include <algorithm>
#include <bit>
#include <sstream>

#include "sim/fpga/gaze_stabiliser.h"
#include "sim/fpga/luma_subsampler.h"
#include "sim/fpga/pwm_generator.h"
#include "sim/fpga/sync_extractor.h"

namespace bunnysim {

namespace {

constexpr int kM9kBits = 9'216;  // 8'192 data + 1'024 parity bits

/// M9K blocks of a memory `depth` words of `width` bits, in the widest mode that holds the depth
/// (8K×1, 4K×2, 2K×4, 1K×9, 512×18, 256×36), the blocks side by side for the width.
int m9k_for(int depth, int width) {
  struct Mode {
    int depth;
    int width;
  };
  constexpr Mode kModes[] = {{256, 36}, {512, 18}, {1024, 9}, {2048, 4}, {4096, 2}, {8192, 1}};
  for (const Mode& m : kModes) {
    if (depth <= m.depth) return (width + m.width - 1) / m.width;
  }
  return ((depth + 8191) / 8192) * width;
}

int bits_of(int max_value) {
  return static_cast<int>(std::bit_width(static_cast<unsigned>(max_value)));
}

/// A dual-clock FIFO of `depth` words of `width` bits: the storage in M9K, two Gray-coded pointers
/// with their two-flop synchronisers, the full/empty comparators.
StageResources dual_clock_fifo(std::string stage, int depth, int width, std::string what) {
  StageResources r;
  r.stage = std::move(stage);
  r.ram_bits = depth * width;
  r.m9k_blocks = m9k_for(depth, width);
  const int pointer = bits_of(depth) + 1;
  r.registers = 2 * pointer * 3;  // binary, Gray and two synchroniser stages per side
  r.logic_elements = r.registers + 2 * pointer + 10;
  r.note = std::move(what);
  return r;
}

}  // namespace

bool ResourceReport::fits() const {
  return total.logic_elements <= device.logic_elements && total.m9k_blocks <= device.m9k_blocks &&
         total.ram_bits <= device.ram_bits &&
         total.multiplier_blocks_18x18 <= device.multiplier_blocks_18x18;
}

ResourceReport make_resource_report(std::vector<StageResources> stages, const FpgaDevice& device) {
  ResourceReport report;
  report.device = device;
  report.stages = std::move(stages);
  report.total.stage = "total";
  for (const StageResources& s : report.stages) {
    report.total.ram_bits += s.ram_bits;
    report.total.m9k_blocks += s.m9k_blocks;
    report.total.multipliers_9x9 += s.multipliers_9x9;
    report.total.multiplier_blocks_18x18 += s.multiplier_blocks_18x18;
    report.total.registers += s.registers;
    report.total.logic_elements += s.logic_elements;
  }
  return report;
}

std::vector<StageResources> fpga_stage_resources(const FpgaConfig& config) {
  const Ov7670Timing timing;
  std::vector<StageResources> stages;
  const char* const kEyes[] = {"left", "right"};
  for (const char* eye : kEyes) {
    // Camera port: sync extraction in the pixel-clock domain, then the crossing FIFO of bytes
    // (8 data bits + the row-start flag).
    const SyncExtractor extractor(timing, config.stream_format);
    StageResources sync;
    sync.stage = std::string("sync_extractor_") + eye;
    sync.registers = extractor.storage_bits();
    sync.logic_elements = sync.registers + 60;  // counters' adders, code and limit comparators
    sync.note = "frame/row/byte counters and code detection in the 24 MHz pixel-clock domain";
    stages.push_back(sync);
    stages.push_back(dual_clock_fifo(std::string("cdc_fifo_") + eye, config.cdc_fifo_bytes, 9,
                                     "pixel clock to core clock, bytes and a row-start flag"));

    const LumaSubsampler luma(timing);
    StageResources sub;
    sub.stage = std::string("luma_subsampler_") + eye;
    sub.ram_bits = luma.line_buffer_bits();
    sub.m9k_blocks = m9k_for(luma.line_buffer_bits() / 9, 9);
    sub.registers = luma.storage_bits() - luma.line_buffer_bits() + 10;  // + the column counter
    sub.logic_elements = sub.registers + 2 * 10;                         // two 9/10-bit adders
    sub.note = "one line of 9-bit partial sums (Fig. 3: 2x2 mean)";
    stages.push_back(sub);

    const BlobTracker blobs(timing, config.blob_classes);
    StageResources blob;
    blob.stage = std::string("blob_tracker_") + eye;
    blob.registers = blobs.storage_bits();
    // Per class: 6 comparators of 8 bits, the count and sum adders, 4 bbox comparators of
    // 10 bits; shared: the sequential divider (34-bit subtractor and 16-bit quotient).
    const int per_class =
        6 * 8 + blobs.count_bits() + blobs.sum_x_bits() + blobs.sum_y_bits() + 4 * 10;
    blob.logic_elements = blobs.num_classes() * per_class + 34 + 16 + 30 + blob.registers / 2;
    blob.note = std::to_string(blobs.num_classes()) +
                " YUV classes: count, sums, bounding box, sequential divider for the centroids";
    stages.push_back(blob);
  }

  const VergenceCosts v = vergence_costs(config.vergence.width_px, config.vergence.height_px,
                                         config.vergence.template_px);
  StageResources verg;
  verg.stage = "vergence_correlator";
  verg.ram_bits = v.ram_bits;
  verg.m9k_blocks = v.m9k_blocks;
  verg.multipliers_9x9 = v.multipliers_9x9;
  verg.multiplier_blocks_18x18 = v.multiplier_blocks_18x18;
  verg.registers = v.registers_estimate;
  verg.logic_elements = v.les_estimate;
  verg.note = std::to_string(v.line_buffers) + " line buffers, a double-buffered " +
              std::to_string(config.vergence.template_px) + "x" +
              std::to_string(config.vergence.template_px) + " template, " +
              std::to_string(v.multipliers_9x9) + " 9x9 multipliers and an adder tree (eq. 2)";
  stages.push_back(verg);
  stages.push_back(dual_clock_fifo("correlator_fifo", config.correlator_fifo_px, 9,
                                   "sub-sampled right-eye pixels in front of the line buffers"));

  for (int port = 0; port < 2; ++port) {
    StageResources dma = dual_clock_fifo("dma_port_" + std::to_string(port),
                                         config.dma[static_cast<std::size_t>(port)].fifo_bytes, 9,
                                         "output FIFO to the processor's camera interface");
    dma.registers += 60;  // message framing: kind, frame, ticks, length counter
    dma.logic_elements += 120;
    stages.push_back(dma);
  }

  StageResources gaze;
  gaze.stage = "gaze_stabiliser";
  gaze.ram_bits = GazeStabiliser::kRamBits;
  gaze.m9k_blocks = GazeStabiliser::kM9kBlocks;
  gaze.multiplier_blocks_18x18 = GazeStabiliser::kMultipliers18x18;
  gaze.registers = GazeStabiliser::kRegistersEstimate;
  gaze.logic_elements = GazeStabiliser::kLogicElementsEstimate;
  gaze.note = "duty counters, divider, asin table (512x18), one shared 18x18 multiplier";
  stages.push_back(gaze);

  StageResources pwm;
  pwm.stage = "pwm_generator";
  pwm.registers = PwmGenerator::kRegistersEstimate;
  pwm.logic_elements = PwmGenerator::kLogicElementsEstimate;
  pwm.note = "8 channels, 20 ms frame, 1/540 ms counts";
  stages.push_back(pwm);
  return stages;
}

void require_fit(const ResourceReport& report, const ErrorContext& where) {
  if (report.fits()) return;
  struct Budget {
    const char* what;
    int StageResources::*field;
    int limit;
  };
  const Budget budgets[] = {
      {"M9K blocks", &StageResources::m9k_blocks, report.device.m9k_blocks},
      {"RAM bits", &StageResources::ram_bits, report.device.ram_bits},
      {"18x18 multiplier blocks", &StageResources::multiplier_blocks_18x18,
       report.device.multiplier_blocks_18x18},
      {"logic elements", &StageResources::logic_elements, report.device.logic_elements},
  };
  std::ostringstream message;
  message << "the FPGA design does not fit the " << report.device.name << ":";
  for (const Budget& b : budgets) {
    const int used = report.total.*b.field;
    if (used <= b.limit) continue;
    const auto largest = std::max_element(
        report.stages.begin(), report.stages.end(),
        [&](const StageResources& x, const StageResources& y) { return x.*b.field < y.*b.field; });
    message << " " << b.what << " " << used << " > " << b.limit << " (stage '" << largest->stage
            << "' needs " << (*largest).*b.field << ");";
  }
  message << " reduce that stage's configuration (docs/fpga.md, \"Resources\")";
  throw SimError(message.str(), where);
}

nlohmann::ordered_json to_json(const ResourceReport& report) {
  const auto stage_json = [](const StageResources& s) {
    nlohmann::ordered_json j;
    j["stage"] = s.stage;
    j["ram_bits"] = s.ram_bits;
    j["m9k_blocks"] = s.m9k_blocks;
    j["multipliers_9x9"] = s.multipliers_9x9;
    j["multiplier_blocks_18x18"] = s.multiplier_blocks_18x18;
    j["registers_estimate"] = s.registers;
    j["logic_elements_estimate"] = s.logic_elements;
    if (!s.note.empty()) j["note"] = s.note;
    return j;
  };
  nlohmann::ordered_json j;
  j["device"] = {{"name", report.device.name},
                 {"logic_elements", report.device.logic_elements},
                 {"m9k_blocks", report.device.m9k_blocks},
                 {"ram_bits", report.device.ram_bits},
                 {"multiplier_blocks_18x18", report.device.multiplier_blocks_18x18}};
  j["fits"] = report.fits();
  nlohmann::ordered_json total = stage_json(report.total);
  total.erase("stage");
  j["total"] = total;
  const auto percent = [](int used, int limit) {
    return static_cast<double>(std::lround(1000.0 * used / limit)) / 10.0;
  };
  j["utilisation_percent"] = {
      {"logic_elements", percent(report.total.logic_elements, report.device.logic_elements)},
      {"m9k_blocks", percent(report.total.m9k_blocks, report.device.m9k_blocks)},
      {"ram_bits", percent(report.total.ram_bits, report.device.ram_bits)},
      {"multiplier_blocks_18x18",
       percent(report.total.multiplier_blocks_18x18, report.device.multiplier_blocks_18x18)}};
  nlohmann::ordered_json stages = nlohmann::ordered_json::array();
  for (const StageResources& s : report.stages)
    stages.push_back(stage_json(s));
  j["stages"] = stages;
  return j;
}

const char* to_string(FpgaFidelity fidelity) {
  return fidelity == FpgaFidelity::kPerLine ? "per_line" : "per_frame";
}

}  // namespace bunnysim
