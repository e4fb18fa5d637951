#include "sim/app/gaze_outputs.h"

#include <cmath>

#include "controllers/vergence/eye_geometry.h"
#include "sim/record/line_plot.h"

namespace bunnysim {

GazeRunOutputs::GazeRunOutputs(BuiltScene& built) : built_(built) {
  if (!built.scene.metrics.enabled) return;
  recorder_ =
      &built.sim->add<GazeMetricsRecorder>("gaze_metrics", *built.physics, built.scene.metrics);
  p_WBase_start_ = built.physics->X_WBase().translation();
  if (built.gaze != nullptr) {
    // The left tilt's commanded joint angle: its pulse on the line, through the servo's map.
    auto eyes = std::make_shared<EyeGeometry>(built.model);
    const FpgaGazeLoop* gaze = built.gaze;
    recorder_->set_tilt_command_source([eyes, gaze] {
      const int channel = eyes->eye(0).pwm_channel[1];
      return eyes->angle_for_counts(0, 1, gaze->pwm().pulse(channel).counts);
    });
  }
}

void GazeRunOutputs::write(RunFolder& folder, const TrajectoryRecorder& recorder) const {
  if (recorder_ == nullptr) return;
  nlohmann::ordered_json metrics = recorder_->metrics();
  const Eigen::Vector3d p = built_.physics->X_WBase().translation();
  metrics["walk_distance_m"] = std::hypot(p.x() - p_WBase_start_.x(), p.y() - p_WBase_start_.y());
  metrics["fell"] = recorder.fell();
  metrics["vor_enabled"] = built_.gaze != nullptr && built_.gaze->config().enabled;
  metrics["start_s"] = seconds_from_ticks(built_.scene.metrics.start);
  metrics["sim_seconds"] = seconds_from_ticks(built_.sim->now());
  folder.write_json("metrics.json", metrics);

  const auto& samples = recorder_->samples();
  std::vector<double> t;
  std::vector<double> head, tilt, tilt_cmd, error, vertical;
  for (const GazeSample& s : samples) {
    t.push_back(seconds_from_ticks(s.t));
    head.push_back(s.head_pitch_deg);
    tilt.push_back(s.eye_tilt_deg);
    tilt_cmd.push_back(s.eye_tilt_command_deg);
    error.push_back(s.gaze_error_deg);
    vertical.push_back(s.vertical_error_deg);
  }
  write_line_plot(folder, "head_pitch.png", "head pitch (ground truth)", "deg, nose down", t,
                  {{"head pitch", head, {200, 60, 30}}});
  write_line_plot(
      folder, "eye_tilt.png", "left eye tilt", "deg (joint angle)", t,
      {{"command (PWM pulse)", tilt_cmd, {30, 30, 200}}, {"actual", tilt, {30, 150, 30}}});
  write_line_plot(folder, "gaze_error.png", "gaze error on the target (ground truth)", "deg", t,
                  {{"total", error, {30, 30, 200}}, {"vertical", vertical, {200, 60, 30}}});
}

}  // namespace bunnysim
