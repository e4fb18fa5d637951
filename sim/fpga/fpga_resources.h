// The FPGA resource report (docs/fpga.md, "Resources"): per stage the RAM bits and the M9K
// blocks they occupy, the multipliers, and estimates of registers and logic elements; totals
// against the device; a configuration that does not fit is refused, naming the stage that needs
// the most of the resource that runs out. Written to fpga_resources.json in the run folder.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/core/error.h"
#include "sim/fpga/fpga_config.h"

namespace bunnysim {

/// One stage's resources. RAM is counted in M9K blocks as the stage's memories are laid out in
/// them (a block is 8'192 data bits, 9'216 with parity bits, in 8K×1 .. 256×36 modes).
struct StageResources {
  std::string stage;
  int ram_bits = 0;
  int m9k_blocks = 0;
  int multipliers_9x9 = 0;          ///< 9×9 products (two a block)
  int multiplier_blocks_18x18 = 0;  ///< embedded multiplier blocks used
  int registers = 0;                ///< estimate
  int logic_elements = 0;           ///< estimate (a register and a LUT an LE)
  std::string note;                 ///< what the figures consist of
};

struct ResourceReport {
  FpgaDevice device;
  std::vector<StageResources> stages;
  StageResources total;
  [[nodiscard]] bool fits() const;
};

/// Sums `stages` into a report against `device`.
ResourceReport make_resource_report(std::vector<StageResources> stages, const FpgaDevice& device);

/// The stages of the pipeline `config` describes (two camera ports, sub-samplers, blob trackers,
/// the correlator, the DMA ports, the gaze stabiliser and the PWM generator). Throws SimError
/// for configurations the stages themselves reject (e.g. a template larger than the image).
std::vector<StageResources> fpga_stage_resources(const FpgaConfig& config);

/// Throws SimError when the report does not fit: the message names each resource over budget,
/// its total against the device's, and the stage that needs the most of it.
void require_fit(const ResourceReport& report, const ErrorContext& where = {});

/// fpga_resources.json (docs/outputs.md).
nlohmann::ordered_json to_json(const ResourceReport& report);

}  // namespace bunnysim
