// ZMP preview control of the linear inverted pendulum (cart-table model), after Kajita et al.,
// "Biped walking pattern generation by using preview control of zero-moment point", ICRA 2003,
// in its servo form with an integrator on the ZMP error (Katayama et al., 1985).
//
// One horizontal axis, sampled at dt: state x = (c, ċ, c̈) of the centre of mass, input the jerk
// u, output the ZMP p = c − (z_c / g)·c̈. The controller minimises
//   Σ Q_e·(Σ e)² + R·Δu²  with e = p − p_ref   (Kajita's eq. 17 with Q_x = 0)
// over an infinite horizon, seeing the reference N samples ahead:
//   u(k) = −G_i Σ_{i≤k} e(i) − G_x x(k) − Σ_{j=1..N} G_d(j) p_ref(k + j).
// The gains come from the discrete Riccati equation, solved once at construction.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace bunnysim {

/// Parameters of the preview controller.
struct ZmpPreviewConfig {
  double dt_s = 0.01;          ///< sample period
  double com_height_m = 0.28;  ///< z_c of the cart-table model
  double gravity_mps2 = 9.81;
  int preview_samples = 160;  ///< N (1.6 s at 100 Hz, as in Kajita 2003)
  double q_error = 1.0;       ///< Q_e
  double r_input = 1e-6;      ///< R
};

/// One axis of the cart-table model with its preview controller. Read-only after construction;
/// the state is the caller's (AxisState), so two axes share one controller.
class ZmpPreviewController {
 public:
  /// Solves the Riccati equation. Throws SimError (component "gait") on invalid parameters.
  explicit ZmpPreviewController(const ZmpPreviewConfig& config);

  /// The state of one axis: CoM position (m), velocity (m/s), acceleration (m/s²) and the sum of
  /// the ZMP errors (m).
  struct AxisState {
    double c_m = 0.0;
    double cd_mps = 0.0;
    double cdd_mps2 = 0.0;
    double error_sum_m = 0.0;
  };

  /// The ZMP of a state: c − (z_c / g)·c̈.
  [[nodiscard]] double zmp(const AxisState& s) const;
  /// A state at rest over `p_m`, with the error sum that makes the input zero there.
  [[nodiscard]] AxisState rest_state(double p_m) const;

  /// Advances one sample. `zmp_ref` holds N + 1 values: p_ref(k) (the current sample) then the
  /// preview p_ref(k+1) … p_ref(k+N). Returns the jerk applied (m/s³). Allocation-free.
  double step(AxisState* s, const double* zmp_ref) const;

  [[nodiscard]] const ZmpPreviewConfig& config() const { return config_; }
  [[nodiscard]] double gain_integral() const { return g_i_; }
  [[nodiscard]] const Eigen::RowVector3d& gain_state() const { return g_x_; }
  /// G_d(1..N), index 0 is G_d(1).
  [[nodiscard]] const std::vector<double>& gain_preview() const { return g_d_; }

 private:
  ZmpPreviewConfig config_;
  Eigen::Matrix3d a_;
  Eigen::Vector3d b_;
  Eigen::RowVector3d c_;
  double g_i_ = 0.0;
  Eigen::RowVector3d g_x_;
  std::vector<double> g_d_;
};

}  // namespace bunnysim
