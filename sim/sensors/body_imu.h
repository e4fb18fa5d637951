// The body IMU in the card cage (docs/sensors.md, "Body IMU"; docs/model.md: "HUVrobotics
// 5-axis"): a 5-axis analog breakout of its time, modelled as an InvenSense IDG-500 dual-axis
// rate gyro (pitch and roll) and an Analog Devices ADXL335 3-axis accelerometer, each output read
// by a 10-bit ADC on the motion card.
//
// Inputs:  once per physics step, with the step's length (update): the angular velocity at the
//          mount and the specific force at the mount (f = a − g, +1 g up at rest), both in the
//          sensor frame S. The sensor knows nothing of physics.
// Outputs: per channel (gyro X, gyro Y, accel X, Y, Z) the value its output pin encodes
//          (filtered, noisy, biased, clamped to the range) in physical units, the pin voltage,
//          and the ADC conversions the software reads (counts, sampled every adc_period).
//
// Model, per channel (figures and sources in docs/sensors.md):
//   - a first-order low pass of bandwidth B (−3 dB): the gyro's internal output filter, the
//     accelerometer's 32 kΩ output resistor with the board's filter capacitor; the input is taken
//     as linear between two updates and the filter integrated exactly over each step;
//   - white noise of one-sided density N through the same filter: an Ornstein–Uhlenbeck process
//     sampled exactly, rms N·√(π/2·B), one draw per channel and update from the sensor's own
//     RandomStream;
//   - a constant offset (zero-rate / zero-g error, including its temperature drift in a run at
//     a steady temperature), drawn once per sensor from N(0, σ) with the same stream;
//   - the output clamps at ±range; the pin voltage is zero_V + sensitivity·value;
//   - ADC: counts = clamp(floor(V / V_ref · 2^bits), 0, 2^bits − 1), a conversion of every
//     channel at the first update at or after each sample instant time_origin + k·adc_period.
// The first update initialises the filters settled on their input (the IMU has been powered
// long before the run starts) and the noise from its stationary distribution.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "sim/core/component.h"
#include "sim/core/event.h"
#include "sim/core/rng.h"
#include "sim/core/time.h"
#include "sim/model/robot_model.h"
#include "sim/sensors/inertial_mount.h"

namespace bunnysim {

/// The five outputs, in the order of a BodyImuSample's counts. Gyro X/Y: the rates about the
/// sensor frame's x (roll) and y (pitch) axes; accel X/Y/Z: the specific force along them.
enum class BodyImuChannel : std::uint8_t { kGyroX = 0, kGyroY, kAccelX, kAccelY, kAccelZ };
inline constexpr int kBodyImuChannelCount = 5;

/// One ADC conversion of all five outputs, as the motion card's software reads it.
struct BodyImuSample {
  Tick time = 0;                                             ///< when the conversion was taken
  std::array<std::uint16_t, kBodyImuChannelCount> counts{};  ///< BodyImuChannel order
};

/// Every constant of the model; sources in docs/sensors.md.
struct BodyImuParameters {
  // IDG-500, X-OUT / Y-OUT pins (the ±500 °/s outputs).
  double gyro_range_deg_s = 500.0;                      ///< full scale ±500 °/s (datasheet)
  double gyro_sensitivity_V_per_deg_s = 2.0e-3;         ///< 2.0 mV/°/s (datasheet)
  double gyro_zero_rate_V = 1.35;                       ///< zero-rate output (tutorial's figure)
  double gyro_bandwidth_hz = 140.0;                     ///< output low pass −3 dB (estimate)
  double gyro_noise_density_deg_s_per_sqrt_hz = 0.014;  ///< estimate; 0 = no noise
  double gyro_bias_sigma_deg_s = 1.0;                   ///< σ of the constant offset (estimate)
  // ADXL335 at 3 V.
  double accel_range_g = 3.0;                ///< ±3 g minimum full scale (datasheet)
  double accel_sensitivity_V_per_g = 0.300;  ///< 300 mV/g at 3 V (datasheet)
  double accel_zero_g_V = 1.5;               ///< Vs/2 at 3 V (datasheet)
  double accel_bandwidth_hz = 50.0;          ///< 32 kΩ with 0.1 µF (datasheet formula, board)
  double accel_noise_density_g_per_sqrt_hz = 150e-6;    ///< X, Y (datasheet, 3 V); 0 = no noise
  double accel_z_noise_density_g_per_sqrt_hz = 300e-6;  ///< Z (estimate); 0 = no noise
  double accel_bias_sigma_g = 0.02;                     ///< σ of the constant offset (estimate)
  double standard_gravity_m_s2 = 9.80665;               ///< 1 g, to convert the input to g
  // The motion card's ADC.
  int adc_bits = 10;                           ///< resolution (estimate)
  double adc_reference_V = 3.3;                ///< full-scale reference (estimate)
  Tick adc_period = 5 * kTicksPerMillisecond;  ///< 200 Hz conversions (estimate)
  Tick time_origin = 0;  ///< tick at which the first update's step begins; conversion 0
};

class BodyImu {
 public:
  /// Throws SimError when a parameter is out of range (the message names it). `rng` is the
  /// sensor's own stream (scene seed, component name); the offsets are drawn from it here.
  BodyImu(const BodyImuParameters& params, RandomStream rng);

  /// Advances the sensor by `dt` to time() + dt with the angular velocity (rad/s) and specific
  /// force (m/s²) at the end of the step, in the sensor frame; between updates the inputs are
  /// taken as linear. Throws SimError when dt <= 0 or an input is not finite.
  void update(const Eigen::Vector3d& w_S_rad_s, const Eigen::Vector3d& specific_force_S_m_s2,
              Tick dt);

  /// The sensor's time: time_origin plus the sum of the steps so far.
  [[nodiscard]] Tick time() const { return time_; }
  /// False until the first update.
  [[nodiscard]] bool started() const { return started_; }

  /// What the output pin encodes at time(): filtered, noisy, with the offset, clamped. Gyro
  /// channels in rad/s, accelerometer channels in g.
  [[nodiscard]] double output(BodyImuChannel channel) const;
  /// The noise-free, offset-free filter output at time(), not clamped (units as output()).
  [[nodiscard]] double signal(BodyImuChannel channel) const {
    return channels_[index(channel)].signal;
  }
  /// The channel's constant offset (units as output()); ground truth.
  [[nodiscard]] double offset(BodyImuChannel channel) const {
    return channels_[index(channel)].offset;
  }
  /// True when output() is clamped at the range.
  [[nodiscard]] bool saturated(BodyImuChannel channel) const;
  /// The output pin's voltage at time().
  [[nodiscard]] double voltage_V(BodyImuChannel channel) const;
  /// The ADC's conversion of the pin at time() (what a conversion now would give).
  [[nodiscard]] std::uint16_t counts(BodyImuChannel channel) const {
    return counts_for_voltage(params_, voltage_V(channel));
  }
  /// The latest conversion, taken at or before time(); nullopt before the first.
  [[nodiscard]] const std::optional<BodyImuSample>& last_sample() const { return last_sample_; }
  /// Conversions taken so far.
  [[nodiscard]] std::int64_t samples_taken() const { return samples_taken_; }

  [[nodiscard]] const BodyImuParameters& parameters() const { return params_; }
  /// τ = 1 / (2π · bandwidth) of the channel, s.
  [[nodiscard]] double time_constant_s(BodyImuChannel channel) const {
    return channels_[index(channel)].tau_s;
  }
  /// Stationary rms of the channel's output noise: density · √(π/2 · bandwidth) (units as
  /// output()).
  [[nodiscard]] double noise_rms(BodyImuChannel channel) const {
    return channels_[index(channel)].noise_rms;
  }
  /// ADC counts for a pin voltage: floor(V / V_ref · 2^bits), clamped to [0, 2^bits − 1].
  [[nodiscard]] static std::uint16_t counts_for_voltage(const BodyImuParameters& params,
                                                        double voltage_V);

 private:
  struct Channel {
    double tau_s = 0.0;
    double noise_rms = 0.0;   // stationary σ of the filtered noise
    double range = 0.0;       // clamp, units as output()
    double zero_V = 0.0;      // pin voltage at zero
    double V_per_unit = 0.0;  // sensitivity in V per unit of output()
    double offset = 0.0;
    double signal = 0.0;  // filter state, noise-free
    double noise = 0.0;   // filtered noise (Ornstein–Uhlenbeck state)
    double input = 0.0;   // input at the last update (first-order hold start)
    // Exact step coefficients for the cached step length.
    Tick h = -1;
    double a = 0.0;
    double c0 = 0.0;
    double c1 = 0.0;
    double q = 0.0;
  };

  static int index(BodyImuChannel channel) { return static_cast<int>(channel); }
  void convert();

  BodyImuParameters params_;
  RandomStream rng_;
  std::array<Channel, kBodyImuChannelCount> channels_{};
  Tick time_ = 0;
  Tick next_sample_ = 0;
  std::int64_t samples_taken_ = 0;
  std::optional<BodyImuSample> last_sample_;
  bool started_ = false;
};

// ------------------------------------------------------------------------------------------------
// BodyImuSensor: the body IMU in the card cage, fed by physics: after every physics step it takes
// the angular velocity and the specific force at its mount (in the sensor frame) and advances the
// sensor model (sim/sensors/body_imu.h). The motion card's software reads its ADC conversions.
//
// Inputs:  the physics state at each step (pose and velocity of the mount's link).
// Outputs: the sensor's ADC samples (last_sample()); ground truth w_S_rad_s() and
//          specific_force_S().
//
// The mount's motion comes from sim/sensors/inertial_mount.h, as for the skull accelerometer.
class PhysicsWorld;

class BodyImuSensor : public Component {
 public:
  /// The IMU `sensor_name` of `model` (a <bunny:imu> element). Throws SimError when the model
  /// has no IMU of that name.
  BodyImuSensor(Simulator& sim, std::string name, const PhysicsWorld& physics,
                const RobotModel& model, const BodyImuParameters& params = {},
                const std::string& sensor_name = "body_imu");

  /// Takes the initial state now and updates the sensor after every following physics step.
  void start();

  [[nodiscard]] const BodyImu& sensor() const { return sensor_; }
  /// The angular velocity of the mount at the end of the last step, in the sensor frame (rad/s).
  [[nodiscard]] const Eigen::Vector3d& w_S_rad_s() const { return mount_.w_S_rad_s(); }
  /// The specific force at the mount over the last step, in the sensor frame (m/s²).
  [[nodiscard]] const Eigen::Vector3d& specific_force_S() const {
    return mount_.specific_force_S();
  }
  /// The sensor frame in the world now.
  [[nodiscard]] Eigen::Isometry3d X_WS() const { return mount_.X_WS(); }

 private:
  InertialMount mount_;
  BodyImu sensor_;
  PeriodicEvent step_;
};

}  // namespace bunnysim
