// `bunnysim snapshot SCENE --at SECONDS --out DIR`: runs the scene headless to the given time and
// writes what both eyes see then, with its ground truth and calibration (docs/cli.md,
// docs/cameras.md). Every file is written atomically; the folder is usable as soon as the command
// returns 0.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "sim/app/commands.h"
#include "sim/app/version.h"
#include "sim/core/error.h"
#include "sim/record/atomic_file.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_loader.h"
#include "sim/sensors/observer_camera.h"

namespace bunnysim {
namespace {

namespace fs = std::filesystem;

std::string encode_png(const cv::Mat& image, const std::string& what) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) throw SimError("could not encode " + what + " as PNG");
  return {bytes.begin(), bytes.end()};
}

std::string rgb_png(const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return encode_png(bgr, "an RGB image");
}

/// Depth in millimetres, 16 bits, rounded; 0 where nothing was drawn, 65535 beyond 65.535 m.
std::string depth_mm_png(const cv::Mat& depth_m) {
  cv::Mat mm(depth_m.size(), CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* d = depth_m.ptr<float>(r);
    auto* out = mm.ptr<std::uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const double value = std::round(static_cast<double>(d[c]) * 1000.0);
      out[c] = static_cast<std::uint16_t>(std::clamp(value, 0.0, 65535.0));
    }
  }
  return encode_png(mm, "a depth image");
}

/// Portable float map (greyscale "Pf", little-endian: scale −1), rows bottom to top as the
/// format requires; values are metres, 0 where nothing was drawn.
std::string depth_pfm(const cv::Mat& depth_m) {
  std::ostringstream header;
  header << "Pf\n" << depth_m.cols << " " << depth_m.rows << "\n-1\n";
  std::string out = header.str();
  const std::size_t row_bytes = static_cast<std::size_t>(depth_m.cols) * sizeof(float);
  for (int r = depth_m.rows - 1; r >= 0; --r)
    out.append(reinterpret_cast<const char*>(depth_m.ptr<float>(r)), row_bytes);
  return out;
}

cv::Mat to_cv(const Eigen::Isometry3d& X) {
  cv::Mat m(4, 4, CV_64F);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c)
      m.at<double>(r, c) = X.matrix()(r, c);
  }
  return m;
}

cv::Mat camera_matrix(const PinholeIntrinsics& k) {
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = k.fx_px;
  K.at<double>(1, 1) = k.fy_px;
  K.at<double>(0, 2) = k.cx_px;
  K.at<double>(1, 2) = k.cy_px;
  return K;
}

/// OpenCV-YAML calibration: intrinsics, extrinsics of each eye in the head frame and in the
/// world, the eye joint angles, and the right eye's pose in the left eye's frame (R, T as
/// cv::stereoCalibrate gives them: x_right = R·x_left + T).
std::string calibration_yaml(const BuiltScene& built, const StereoFrame& frame) {
  const RobotModel& model = built.model;
  const int head = model.find_link("head");
  const Eigen::Isometry3d X_WH = built.physics->X_WL(head >= 0 ? head : model.root_link());
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const PinholeIntrinsics& k = built.cameras->eyes()[0].intrinsics;
  fs << "image_width" << k.width_px << "image_height" << k.height_px;
  fs << "head_frame" << (head >= 0 ? "head" : model.links()[model.root_link()].name);
  for (int e = 0; e < 2; ++e) {
    const CameraRig::Eye& eye = built.cameras->eyes()[static_cast<std::size_t>(e)];
    const CameraFrame& f = frame.eyes[static_cast<std::size_t>(e)];
    fs << eye.name << "{";
    fs << "camera_matrix" << camera_matrix(eye.intrinsics);
    fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
    fs << "T_head_camera" << to_cv(X_WH.inverse() * f.X_WC);
    fs << "T_world_camera" << to_cv(f.X_WC);
    fs << "eye_pan_rad" << f.eye_pan_rad << "eye_tilt_rad" << f.eye_tilt_rad;
    fs << "}";
  }
  const Eigen::Isometry3d X_RL = frame.eyes[1].X_WC.inverse() * frame.eyes[0].X_WC;
  cv::Mat R(3, 3, CV_64F);
  cv::Mat T(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    T.at<double>(r) = X_RL.translation()(r);
    for (int c = 0; c < 3; ++c)
      R.at<double>(r, c) = X_RL.linear()(r, c);
  }
  fs << "R" << R << "T" << T;
  fs << "baseline_m" << cv::norm(T);
  return fs.releaseAndGetString();
}

}  // namespace

int snapshot_command(const SnapshotOptions& options) {
  std::vector<std::string> overrides = options.overrides;
  if (options.seed) overrides.push_back("seed=" + std::to_string(*options.seed));
  // A snapshot renders once at --at: no videos on the way there, and no eye frame clock unless
  // the robot's software needs the FPGA's outputs (ball tracking, vergence): then the eyes run as
  // in `bunnysim run`, so that the robot is where the run would have it at --at.
  bool loops_on_the_eyes = false;
  try {
    const Scene scene = load_scene(options.scene_path, overrides);
    loops_on_the_eyes = scene.tracking.enabled || scene.vergence.enabled;
  } catch (const SimError&) {
    // Reported below, where the scene is loaded for the snapshot.
  }
  overrides.insert(overrides.end(), {"record.video.eyes=none", "record.video.observer=false"});
  if (!loops_on_the_eyes) overrides.emplace_back("cameras.enabled=false");
  if (!(options.at_s >= 0.0) || options.at_s > 1e6) {
    std::cerr << "bunnysim: error: --at: expected a time in seconds in [0, 1e6], got "
              << options.at_s << "\n";
    return kExitUsage;
  }
  try {
    auto built = build_scene(load_scene(options.scene_path, overrides));
    attach_cameras(*built);
    const Tick at = ticks_from_seconds(options.at_s);
    if (at > 0) built->sim->run_until(at);
    StereoFrame frame;
    built->cameras->render_now(frame);

    const fs::path dir(options.out_dir);
    fs::create_directories(dir);
    for (const CameraFrame& eye : frame.eyes) {
      const std::string side = eye.eye == "left_eye"    ? "left"
                               : eye.eye == "right_eye" ? "right"
                                                        : eye.eye;
      write_file_atomically(dir / (side + ".png"), rgb_png(eye.rgb));
      write_file_atomically(
          dir / (side + ".yuyv"),
          std::string_view(reinterpret_cast<const char*>(eye.yuyv.data()), eye.yuyv.size()));
      write_file_atomically(dir / (side + "_depth_mm.png"), depth_mm_png(eye.depth_m));
      write_file_atomically(dir / (side + "_depth.pfm"), depth_pfm(eye.depth_m));
      write_file_atomically(dir / (side + "_labels.png"), encode_png(eye.labels, "labels"));
    }
    // The scene's observer camera, when it has one: a third-person view of the same instant.
    if (built->scene.observer.enabled) {
      auto& observer = built->sim->add<ObserverCamera>("snapshot_observer", *built->physics,
                                                        *built->visuals, built->scene.observer);
      observer.render_now();
      write_file_atomically(dir / "observer.png", rgb_png(observer.output().rgb));
    }
    write_file_atomically(dir / "labels.json", built->visuals->legend_json());
    write_file_atomically(dir / "calibration.yaml", calibration_yaml(*built, frame));
    nlohmann::ordered_json info;
    info["scene"] = options.scene_path;
    info["seed"] = built->scene.seed;
    info["time_s"] = seconds_from_ticks(built->sim->now());
    info["time_ticks_ps"] = built->sim->now();
    info["width_px"] = frame.eyes[0].rgb.cols;
    info["height_px"] = frame.eyes[0].rgb.rows;
    info["yuyv"] = "Y0 U0 Y1 V0, BT.601 studio range (16-235 / 16-240)";
    info["renderer"] = built->renderer->gl_renderer();
    info["version"] = std::string(git_describe());
    write_file_atomically(dir / "snapshot.json", info.dump(2) + "\n");
    std::cout << "snapshot at t=" << format_seconds(built->sim->now()) << " s written to "
              << dir.string() << "\n";
  } catch (const SimError& error) {
    std::cerr << "bunnysim: error: " << error.what() << "\n";
    return kExitError;
  } catch (const std::exception& error) {
    std::cerr << "bunnysim: error: " << error.what() << "\n";
    return kExitError;
  }
  return kExitOk;
}

}  // namespace bunnysim
