// The gaze metrics of a run (scene section `metrics`; docs/outputs.md, docs/vor.md):
// metrics.json and the plots head_pitch.png, eye_tilt.png and gaze_error.png, written at the end
// of the run (also after Ctrl-C or an error: over what was simulated).
#pragma once

#include <memory>

#include "sim/record/gaze_metrics.h"
#include "sim/record/run_folder.h"
#include "sim/record/trajectory_recorder.h"
#include "sim/scene/scene_builder.h"

namespace bunnysim {

class GazeRunOutputs {
 public:
  /// Starts the recorder when the scene asks for metrics (else does nothing).
  explicit GazeRunOutputs(BuiltScene& built);
  /// Writes metrics.json and the plots. Throws SimError when a file cannot be written.
  void write(RunFolder& folder, const TrajectoryRecorder& recorder) const;

 private:
  BuiltScene& built_;
  GazeMetricsRecorder* recorder_ = nullptr;
  Eigen::Vector3d p_WBase_start_ = Eigen::Vector3d::Zero();
};

}  // namespace bunnysim
