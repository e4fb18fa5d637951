// Reading and writing scene files (the format is documented in docs/scenes.md). The loader checks
// every key, type, range and sequence length and reports the first problem as a SimError naming
// the file, the line and column, and the full key path ("physics.step_ms: 0 is out of range
// (0, 10]"). It does not open the robot's model: joint names and the model file itself are
// checked when the model is loaded (RobotConfig keeps the lines needed to report them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace bunnysim {

/// The largest scene file load_scene reads (docs/scenes.md, "Limits"); scenes are a few KiB.
inline constexpr std::size_t kMaxSceneFileBytes = std::size_t{16} << 20;

/// Loads a scene file and applies overrides ("key.path=value", in order). Throws SimError naming
/// the file, line and column and the key on any problem, and for a file that is not a regular
/// file or is larger than kMaxSceneFileBytes.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses scene text. `source_name` names it in errors and gives Scene::source_path and
/// Scene::name (its stem); `base_dir` is the folder that relative paths in the file (robot.model)
/// are resolved against ("" = the current directory). Relative paths given by an override are
/// resolved against the current directory.
Scene parse_scene(const std::string& yaml_text, const std::string& source_name,
                  const std::string& base_dir, const std::vector<std::string>& overrides = {});

/// Reads a seed given as text (`--seed N`) exactly as the override `seed=N` is read: as a YAML
/// value that must be an integer in [0, 2^64 - 1]. Throws SimError whose message() starts with
/// "--seed: " and says what was wrong.
std::uint64_t parse_seed(const std::string& text);

/// The fully resolved scene (every value, defaults included) as YAML that load_scene reads back
/// to an equal Scene. Not written: source_path, name and overrides (named in a header comment),
/// RobotConfig::joint_position_lines and model_line (lines of the original file), and
/// RobotPlacement::joint_positions_rad (filled by the scene builder from the model). Of an
/// object, only the keys of its type are written.
std::string resolved_scene_yaml(const Scene& scene);

}  // namespace bunnysim
