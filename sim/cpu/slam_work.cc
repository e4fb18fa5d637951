#include "sim/cpu/slam_work.h"

#include <string>

#include "sim/core/error.h"

namespace bunnysim {
namespace {

// Fitted fixed terms of the EKF stages (docs/processors.md, "Calibration"): the work that does
// not grow with the map, as double flops (it scales like floating-point code between cards) and
// calls (it scales like overhead).
constexpr std::int64_t kPredictionFixedFlops = 2'100'000;
constexpr std::int64_t kPredictionFixedCalls = 2200;
constexpr std::int64_t kUpdateFixedFlops = 4'800'000;
constexpr std::int64_t kUpdateFixedCalls = 3000;
constexpr std::int64_t kUpdateCallsPerMeasured = 340;
constexpr std::int64_t kAddFeatureCallsPerLandmark = 290;
constexpr std::int64_t kMeasurementFixedCalls = 3800;
constexpr std::int64_t kMeasurementCallsPerLandmark = 170;
constexpr std::int64_t kMeasurementFlopsPerLandmark = 60'000;

constexpr int kMaxImageSidePx = 16384;
constexpr std::int64_t kMaxSearchAreaPx = kMaxImageSidePx * std::int64_t{kMaxImageSidePx};
constexpr int kMaxPatchSidePx = 255;

void check_range(const char* what, std::int64_t value, std::int64_t low, std::int64_t high) {
  if (value < low || value > high) {
    throw SimError(std::string(what) + " must be in " + std::to_string(low) + ".." +
                   std::to_string(high) + ", got " + std::to_string(value));
  }
}

void check_image(int width_px, int height_px) {
  check_range("image width (px)", width_px, 1, kMaxImageSidePx);
  check_range("image height (px)", height_px, 1, kMaxImageSidePx);
}

void check_features(const char* what, int n) {
  check_range(what, n, 0, kMaxSlamFeatures);
}

}  // namespace

int ekf_state_size(int n_features) {
  check_features("number of SLAM features", n_features);
  return kCameraStateSize + kInverseDepthLandmarkSize * n_features;
}

Work shi_tomasi_work(int width_px, int height_px) {
  check_image(width_px, height_px);
  const std::int64_t pixels = std::int64_t{width_px} * height_px;
  // Per pixel: Sobel dx and dy, separable (2 × 5); the products dx², dy², dx·dy (3); their
  // 3×3 box sums, separable (3 × 4); the smaller eigenvalue (8); the 3×3 dilation for the local
  // maximum, separable (4); threshold and maximum test (2); uint8 → float (1): 40.
  constexpr std::int64_t kOpsPerPixel = 10 + 3 + 12 + 8 + 4 + 2 + 1;
  // Gradients and products live in row buffers; what reaches memory is the input (1 byte), the
  // eigenvalue image written and read back (8) and its dilation written and read (8): 17.
  constexpr std::int64_t kBytesPerPixel = 1 + 8 + 8;
  constexpr std::int64_t kCalls = 10;
  Work work;
  work.add(WorkKind::kPixelOp, kOpsPerPixel * pixels)
      .add(WorkKind::kMemoryByte, kBytesPerPixel * pixels)
      .add(WorkKind::kCall, kCalls);
  return work;
}

Work patch_match_work(int n_patches, std::int64_t search_area_px, int patch_side_px) {
  check_features("number of patches", n_patches);
  check_range("search area (candidate positions)", search_area_px, 0, kMaxSearchAreaPx);
  check_range("patch side (px)", patch_side_px, 1, kMaxPatchSidePx);
  const std::int64_t positions = search_area_px * n_patches;
  const std::int64_t patch_px = std::int64_t{patch_side_px} * patch_side_px;
  Work work;
  work.add(WorkKind::kCorrelationMac, 2 * patch_px * positions)
      .add(WorkKind::kMemoryByte, 9 * positions)
      .add(WorkKind::kCall, 3 * std::int64_t{n_patches});
  return work;
}

Work ekf_prediction_work(int n_features) {
  const std::int64_t s = ekf_state_size(n_features);
  Work work;
  work.add(WorkKind::kMatrixFlop, 4 * s * s * s + s * s + kPredictionFixedFlops)
      .add(WorkKind::kCall, kPredictionFixedCalls);
  return work;
}

Work ekf_update_work(int n_features, int n_measured) {
  const std::int64_t s = ekf_state_size(n_features);
  check_range("number of measured features", n_measured, 0, n_features);
  const std::int64_t m = 2 * std::int64_t{n_measured};
  // H P (2mN²); S = H P Hᵀ + R (2m²N + m²); S⁻¹ (2m³); K = (H P)ᵀ S⁻¹ (2Nm²); x += K ν (2Nm);
  // K H (2N²m); Joseph form (I − K H) P (I − K H)ᵀ (4N³ + N²) + K R Kᵀ (2Nm² + 2N²m).
  const std::int64_t flops =
      4 * s * s * s + 6 * m * s * s + 6 * m * m * s + 2 * m * m * m + s * s + 2 * s * m + m * m;
  Work work;
  work.add(WorkKind::kMatrixFlop, flops + kUpdateFixedFlops)
      .add(WorkKind::kCall, kUpdateFixedCalls + kUpdateCallsPerMeasured * n_measured);
  return work;
}

Work ekf_update_work(int n_features) {
  return ekf_update_work(n_features, n_features);
}

Work add_feature_work(int n_features_after) {
  check_range("number of SLAM features after the addition", n_features_after, 1, kMaxSlamFeatures);
  const std::int64_t s = ekf_state_size(n_features_after);
  // P̃ = diag(P, R_init) is (N_before + 3)²: the old state plus the pixel (u, v) and the prior
  // inverse depth; J maps it to the new state.
  const std::int64_t before = ekf_state_size(n_features_after - 1) + 3;
  Work work;
  work.add(WorkKind::kMatrixFlop, 2 * s * before * before + 2 * s * s * before)
      .add(WorkKind::kCall, kAddFeatureCallsPerLandmark * n_features_after);
  return work;
}

Work measurement_prediction_work(int n_features, int n_predicted) {
  const std::int64_t s = ekf_state_size(n_features);
  check_range("number of predicted features", n_predicted, 0, n_features);
  const std::int64_t flops_each = 4 * s * s + 8 * s + kMeasurementFlopsPerLandmark;
  Work work;
  work.add(WorkKind::kMatrixFlop, flops_each * n_predicted)
      .add(WorkKind::kCall, kMeasurementFixedCalls + kMeasurementCallsPerLandmark * n_predicted);
  return work;
}

Work measurement_prediction_work(int n_features) {
  return measurement_prediction_work(n_features, n_features);
}

Work display_map_work(int width_px, int height_px) {
  check_image(width_px, height_px);
  const std::int64_t pixels = std::int64_t{width_px} * height_px;
  // grey read 1 + BGR written 3; BGR read 3 + 32-bit image written 4; X server copy 4 + 4.
  constexpr std::int64_t kBytesPerPixel = 1 + 3 + 3 + 4 + 4 + 4;
  constexpr std::int64_t kCalls = 20;
  Work work;
  work.add(WorkKind::kMemoryByte, kBytesPerPixel * pixels).add(WorkKind::kCall, kCalls);
  return work;
}

Work slam_frame_work(const SlamFrameShape& shape) {
  check_features("number of SLAM features", shape.n_features);
  check_range("number of new SLAM features", shape.n_new_features, 0,
              kMaxSlamFeatures - shape.n_features);
  Work work = shi_tomasi_work(shape.width_px, shape.height_px);
  work += patch_match_work(shape.n_features, shape.search_area_px);
  work += ekf_prediction_work(shape.n_features);
  work += measurement_prediction_work(shape.n_features);
  work += ekf_update_work(shape.n_features);
  for (int k = 1; k <= shape.n_new_features; ++k) {
    work += add_feature_work(shape.n_features + k);
  }
  work += display_map_work(shape.width_px, shape.height_px);
  return work;
}

}  // namespace bunnysim
