#include "sim/app/fpga_outputs.h"

#include "sim/fpga/fpga_resources.h"

namespace bunnysim {

namespace {

double seconds_or_nan(Tick t) {
  return t > 0 ? seconds_from_ticks(t) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

FpgaRunOutputs::FpgaRunOutputs(BuiltScene& built, RunFolder& folder) {
  const FpgaConfig& config = built.scene.fpga;
  folder.write_json("fpga_resources.json",
                    to_json(make_resource_report(fpga_stage_resources(config), config.device)));
  if (built.fpga == nullptr) return;
  std::vector<std::string> columns = {"frame", "left_good", "right_good", "left_sync_errors",
                                      "right_sync_errors"};
  const char* const kEyes[] = {"left", "right"};
  for (const char* eye : kEyes) {
    for (const BlobClass& c : config.blob_classes) {
      const std::string stem = std::string(eye) + "_" + c.name;
      columns.push_back(stem + "_count");
      columns.push_back(stem + "_cx_px");
      columns.push_back(stem + "_cy_px");
    }
  }
  for (const char* name :
       {"left_centroids_available_s", "right_centroids_available_s", "left_y_available_s",
        "right_y_available_s", "vergence_valid", "vergence_template_frame", "vergence_dx_px",
        "vergence_dy_px", "vergence_score", "vergence_available_s", "left_cdc_high_water_bytes",
        "right_cdc_high_water_bytes", "correlator_high_water_px", "dma0_high_water_bytes",
        "dma1_high_water_bytes", "left_cdc_overflow_bytes", "right_cdc_overflow_bytes",
        "correlator_overflow_px", "dma0_overflow_bytes", "dma1_overflow_bytes"}) {
    columns.emplace_back(name);
  }
  csv_ = &folder.open_csv("fpga.csv", columns);
  row_.reserve(columns.size());
  built.fpga->add_frame_record_sink([this, classes = config.blob_classes.size()](
                                        const FpgaFrameRecord& r) {
    row_.clear();
    row_.push_back(static_cast<double>(r.frame_index));
    row_.push_back(r.good[0] ? 1 : 0);
    row_.push_back(r.good[1] ? 1 : 0);
    row_.push_back(r.sync_errors[0]);
    row_.push_back(r.sync_errors[1]);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const BlobFrameResult& blobs : r.blobs) {
      for (std::size_t c = 0; c < classes; ++c) {
        const BlobClassResult& b = blobs.classes[c];
        row_.push_back(b.count);
        row_.push_back(b.has_centroid ? b.cx_q6 / 64.0 : nan);
        row_.push_back(b.has_centroid ? b.cy_q6 / 64.0 : nan);
      }
    }
    row_.push_back(seconds_or_nan(r.blob_available_tick[0]));
    row_.push_back(seconds_or_nan(r.blob_available_tick[1]));
    row_.push_back(seconds_or_nan(r.y_available_tick[0]));
    row_.push_back(seconds_or_nan(r.y_available_tick[1]));
    row_.push_back(r.vergence ? 1 : 0);
    row_.push_back(r.vergence ? static_cast<double>(r.vergence->template_frame) : nan);
    row_.push_back(r.vergence ? r.vergence->dx : nan);
    row_.push_back(r.vergence ? r.vergence->dy : nan);
    row_.push_back(r.vergence ? r.vergence->score : nan);
    row_.push_back(r.vergence ? seconds_or_nan(r.vergence_available_tick) : nan);
    row_.push_back(static_cast<double>(r.cdc_high_water_bytes[0]));
    row_.push_back(static_cast<double>(r.cdc_high_water_bytes[1]));
    row_.push_back(static_cast<double>(r.correlator_high_water_px));
    row_.push_back(static_cast<double>(r.dma_high_water_bytes[0]));
    row_.push_back(static_cast<double>(r.dma_high_water_bytes[1]));
    row_.push_back(static_cast<double>(r.cdc_overflow_bytes[0]));
    row_.push_back(static_cast<double>(r.cdc_overflow_bytes[1]));
    row_.push_back(static_cast<double>(r.correlator_overflow_px));
    row_.push_back(static_cast<double>(r.dma_overflow_bytes[0]));
    row_.push_back(static_cast<double>(r.dma_overflow_bytes[1]));
    csv_->write_row(r.capture_tick, row_);
  });
}

}  // namespace bunnysim
