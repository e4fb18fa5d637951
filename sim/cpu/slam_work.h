// The work of the monocular SLAM stages of the paper (§III.A, Table 1), as functions of their
// sizes, in the kinds of sim/cpu/work.h. The SLAM controller reports these to the card that runs
// it; the cards' cost tables were calibrated so that these functions reproduce Table 1
// (docs/processors.md, "Work functions" and "Calibration").
//
// The filter is Davison's MonoSLAM with Civera's inverse-depth landmarks (the paper's refs [8],
// [9]): a 13-element camera state (position 3, quaternion 4, linear and angular velocity 3 + 3)
// and 6 elements a landmark (camera centre at first sight 3, azimuth, elevation, inverse depth),
// so N = 13 + 6n, with every covariance operation done as dense N×N algebra (the paper's own
// diagnosis: "avoiding the multiplications of large matrices"). A measured landmark gives
// 2 rows (u, v). The n-dependent terms are operation counts; the fixed terms of the EKF stages
// (what one landmark costs) are fitted, because the paper does not break them down.
#pragma once

#include <cstdint>

#include "sim/cpu/work.h"

namespace bunnysim {

inline constexpr int kCameraStateSize = 13;
inline constexpr int kInverseDepthLandmarkSize = 6;
/// The paper's correlation patch: 21 × 21 pixels.
inline constexpr int kPatchSidePx = 21;
/// Largest map the work functions accept (the paper tracks up to 50).
inline constexpr int kMaxSlamFeatures = 10'000;

/// EKF state size for `n_features` inverse-depth landmarks: 13 + 6n.
int ekf_state_size(int n_features);

/// Shi–Tomasi corners on a width × height grey image (OpenCV goodFeaturesToTrack, 3×3 Sobel
/// and block): 40 pixel ops, 17 memory bytes a pixel and 10 calls.
Work shi_tomasi_work(int width_px, int height_px);

/// Normalised correlation of `n_patches` patches of side `patch_side_px`, each over a search
/// window of `search_area_px` candidate positions: 2·patch² MACs a position (Σab and Σb²),
/// 9 bytes a position (window read, float score written and read back), 3 calls a patch.
Work patch_match_work(int n_patches, std::int64_t search_area_px, int patch_side_px = kPatchSidePx);

/// EKF prediction with `n_features` landmarks: P ← F P Fᵀ + Q with dense N×N F (4N³ + N²
/// flops) plus a fixed 2.1 Mflop and 2200 calls.
Work ekf_prediction_work(int n_features);

/// EKF update of a map of `n_features` with `n_measured` landmarks measured (m = 2·n_measured
/// rows), Joseph form: 4N³ + 6mN² + 6m²N + 2m³ + N² + 2Nm + m² flops plus a fixed 4.8 Mflop;
/// 3000 + 340 calls a measured landmark.
Work ekf_update_work(int n_features, int n_measured);
/// ekf_update_work(n_features, n_features): every landmark measured (Table 1's "Update (n-th)").
Work ekf_update_work(int n_features);

/// Adding the `n_features_after`-th landmark (the map grows from n−1 to n): the covariance is
/// augmented as J P̃ Jᵀ with dense J of N × M, M = N(n−1) + 3: 2NM² + 2N²M flops; 290 calls a
/// landmark of the new map (copying and re-linking its blocks). n_features_after >= 1.
Work add_feature_work(int n_features_after);

/// Measurement prediction of `n_predicted` landmarks of a map of `n_features`: for each, its
/// innovation covariance H_i P H_iᵀ with a dense 2×N H_i (4N² + 8N flops), a fixed 60 kflop and
/// 170 calls (projection, Jacobians, search ellipse); 3800 calls a frame.
Work measurement_prediction_work(int n_features, int n_predicted);
/// measurement_prediction_work(n_features, n_features).
Work measurement_prediction_work(int n_features);

/// Drawing the map over a width × height frame and showing it: 19 bytes a pixel (grey → BGR,
/// BGR → 32-bit image, the X server's copy) and 20 calls.
Work display_map_work(int width_px, int height_px);

/// One frame of the SLAM loop. The defaults are the frame that reproduces Table 1's
/// throughput: a VGA frame, 20 landmarks searched in 63 × 63 windows, one landmark added.
struct SlamFrameShape {
  int width_px = 640;
  int height_px = 480;
  int n_features = 20;                                  ///< landmarks in the map and measured
  std::int64_t search_area_px = std::int64_t{63} * 63;  ///< candidate positions a landmark
  int n_new_features = 1;  ///< landmarks added (the k-th makes the map n + k)
};

/// Shi–Tomasi + patch matching + prediction + measurement prediction + update + additions +
/// display, for one frame of `shape`.
Work slam_frame_work(const SlamFrameShape& shape = {});

}  // namespace bunnysim
