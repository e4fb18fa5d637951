// Preview gains from the discrete algebraic Riccati equation of the augmented (servo) system.
#include "controllers/gait/zmp_preview.h"

#include <cmath>
#include <string>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

SimError config_error(const std::string& message) {
  return SimError("ZMP preview control: " + message, ErrorContext{"", 0, 0, std::nullopt, "gait"});
}

}  // namespace

ZmpPreviewController::ZmpPreviewController(const ZmpPreviewConfig& config) : config_(config) {
  if (!(config.dt_s > 0.0) || !(config.com_height_m > 0.0) || !(config.gravity_mps2 > 0.0)) {
    throw config_error("dt, CoM height and gravity must be > 0");
  }
  if (config.preview_samples < 1 || config.preview_samples > 100000) {
    throw config_error("preview_samples must be in 1..100000, got " +
                       std::to_string(config.preview_samples));
  }
  if (!(config.q_error > 0.0) || !(config.r_input > 0.0)) {
    throw config_error("Q_e and R must be > 0");
  }
  const double T = config.dt_s;
  a_ << 1.0, T, T * T / 2.0, 0.0, 1.0, T, 0.0, 0.0, 1.0;
  b_ << T * T * T / 6.0, T * T / 2.0, T;
  c_ << 1.0, 0.0, -config.com_height_m / config.gravity_mps2;

  // Augmented system: state (Σe, x) in increments, Ã = [1 CA; 0 A], B̃ = [CB; B].
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A(0, 0) = 1.0;
  A.block<1, 3>(0, 1) = c_ * a_;
  A.block<3, 3>(1, 1) = a_;
  Eigen::Vector4d B;
  B(0) = c_.dot(b_);
  B.tail<3>() = b_;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = config.q_error;
  const double R = config.r_input;

  // Riccati recursion to its fixed point (deterministic, a few thousand iterations at most).
  Eigen::Matrix4d P = Q;
  for (int it = 0; it < 100000; ++it) {
    const double s = R + B.dot(P * B);
    const Eigen::RowVector4d K = (B.transpose() * P * A) / s;
    const Eigen::Matrix4d P_next = A.transpose() * P * A - A.transpose() * P * B * K + Q;
    const double change = (P_next - P).cwiseAbs().maxCoeff();
    P = 0.5 * (P_next + P_next.transpose());
    if (change <= 1e-13 * std::max(1.0, P.cwiseAbs().maxCoeff())) break;
  }
  const double s = R + B.dot(P * B);
  const Eigen::RowVector4d K = (B.transpose() * P * A) / s;
  g_i_ = K(0);
  g_x_ = K.tail<3>();

  // Preview gains: G_d(1) = −G_i, G_d(j) = s⁻¹ B̃ᵀ X_(j−1), X_1 = −Ãcᵀ P Ĩ, X_j = Ãcᵀ X_(j−1).
  const Eigen::Matrix4d Ac = A - B * K;
  Eigen::Vector4d X = -Ac.transpose() * P * Eigen::Vector4d::UnitX();
  g_d_.assign(static_cast<std::size_t>(config.preview_samples), 0.0);
  g_d_[0] = -g_i_;
  for (std::size_t j = 1; j < g_d_.size(); ++j) {
    g_d_[j] = B.dot(X) / s;
    X = Ac.transpose() * X;
  }
}

double ZmpPreviewController::zmp(const AxisState& s) const {
  return s.c_m + c_(2) * s.cdd_mps2;
}

ZmpPreviewController::AxisState ZmpPreviewController::rest_state(double p_m) const {
  AxisState s;
  s.c_m = p_m;
  // u = −G_i Σe − G_x x − ΣG_d p = 0 at rest with a constant reference p.
  double sum_gd = 0.0;
  for (double g : g_d_)
    sum_gd += g;
  s.error_sum_m = -(g_x_(0) * p_m + sum_gd * p_m) / g_i_;
  return s;
}

double ZmpPreviewController::step(AxisState* s, const double* zmp_ref) const {
  const Eigen::Vector3d x(s->c_m, s->cd_mps, s->cdd_mps2);
  s->error_sum_m += c_.dot(x) - zmp_ref[0];
  double u = -g_i_ * s->error_sum_m - g_x_.dot(x);
  for (std::size_t j = 0; j < g_d_.size(); ++j)
    u -= g_d_[j] * zmp_ref[j + 1];
  const Eigen::Vector3d x_next = a_ * x + b_ * u;
  s->c_m = x_next(0);
  s->cd_mps = x_next(1);
  s->cdd_mps2 = x_next(2);
  return u;
}

}  // namespace bunnysim
