// The FPGA's files in a run folder (docs/outputs.md): fpga_resources.json (the design's resources
// against the device, written at the start of every run) and fpga.csv (one row per camera frame
// the video pipeline processed, when it runs).
#pragma once

#include "sim/record/csv_writer.h"
#include "sim/record/run_folder.h"
#include "sim/scene/scene_builder.h"

namespace bunnysim {

class FpgaRunOutputs {
 public:
  /// Writes fpga_resources.json and, when the video pipeline runs, opens fpga.csv and feeds it
  /// from the pipeline's frame records. Throws SimError when a file cannot be written.
  FpgaRunOutputs(BuiltScene& built, RunFolder& folder);

 private:
  CsvWriter* csv_ = nullptr;  // owned by the run folder
  std::vector<double> row_;
};

}  // namespace bunnysim
