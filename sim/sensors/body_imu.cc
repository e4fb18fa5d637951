#include "sim/sensors/body_imu.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "sim/core/error.h"
#include "sim/physics/physics_world.h"

namespace bunnysim {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& message) {
  ErrorContext context;
  context.component = "body_imu";
  throw SimError(message, context);
}

void require(bool ok, const char* name, double value, const char* expected) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream out;
  out << "BodyImuParameters." << name << " must be " << expected << " (got " << value << ")";
  fail(out.str());
}

bool is_gyro(int channel) {
  return channel <= static_cast<int>(BodyImuChannel::kGyroY);
}

}  // namespace

BodyImu::BodyImu(const BodyImuParameters& params, RandomStream rng)
    : params_(params), rng_(std::move(rng)) {
  const BodyImuParameters& p = params_;
  require(p.gyro_range_deg_s > 0.0, "gyro_range_deg_s", p.gyro_range_deg_s, "> 0");
  require(p.gyro_sensitivity_V_per_deg_s > 0.0, "gyro_sensitivity_V_per_deg_s",
          p.gyro_sensitivity_V_per_deg_s, "> 0");
  require(p.gyro_zero_rate_V >= 0.0, "gyro_zero_rate_V", p.gyro_zero_rate_V, ">= 0");
  require(p.gyro_bandwidth_hz > 0.0, "gyro_bandwidth_hz", p.gyro_bandwidth_hz, "> 0");
  require(p.gyro_noise_density_deg_s_per_sqrt_hz >= 0.0, "gyro_noise_density_deg_s_per_sqrt_hz",
          p.gyro_noise_density_deg_s_per_sqrt_hz, ">= 0");
  require(p.gyro_bias_sigma_deg_s >= 0.0, "gyro_bias_sigma_deg_s", p.gyro_bias_sigma_deg_s, ">= 0");
  require(p.accel_range_g > 0.0, "accel_range_g", p.accel_range_g, "> 0");
  require(p.accel_sensitivity_V_per_g > 0.0, "accel_sensitivity_V_per_g",
          p.accel_sensitivity_V_per_g, "> 0");
  require(p.accel_zero_g_V >= 0.0, "accel_zero_g_V", p.accel_zero_g_V, ">= 0");
  require(p.accel_bandwidth_hz > 0.0, "accel_bandwidth_hz", p.accel_bandwidth_hz, "> 0");
  require(p.accel_noise_density_g_per_sqrt_hz >= 0.0, "accel_noise_density_g_per_sqrt_hz",
          p.accel_noise_density_g_per_sqrt_hz, ">= 0");
  require(p.accel_z_noise_density_g_per_sqrt_hz >= 0.0, "accel_z_noise_density_g_per_sqrt_hz",
          p.accel_z_noise_density_g_per_sqrt_hz, ">= 0");
  require(p.accel_bias_sigma_g >= 0.0, "accel_bias_sigma_g", p.accel_bias_sigma_g, ">= 0");
  require(p.standard_gravity_m_s2 > 0.0, "standard_gravity_m_s2", p.standard_gravity_m_s2, "> 0");
  require(p.adc_bits >= 1 && p.adc_bits <= 16, "adc_bits", p.adc_bits, "in [1, 16]");
  require(p.adc_reference_V > 0.0, "adc_reference_V", p.adc_reference_V, "> 0");
  require(p.adc_period > 0, "adc_period (ps)", static_cast<double>(p.adc_period), "> 0");

  // Per channel: gyro in rad/s, accelerometer in g. Equivalent noise bandwidth of a first-order
  // low pass: π/2 · f_c.
  for (int i = 0; i < kBodyImuChannelCount; ++i) {
    Channel& c = channels_[static_cast<std::size_t>(i)];
    double bandwidth_hz = 0.0;
    double density = 0.0;
    double sigma = 0.0;
    if (is_gyro(i)) {
      bandwidth_hz = p.gyro_bandwidth_hz;
      density = p.gyro_noise_density_deg_s_per_sqrt_hz * kRadPerDeg;
      sigma = p.gyro_bias_sigma_deg_s * kRadPerDeg;
      c.range = p.gyro_range_deg_s * kRadPerDeg;
      c.zero_V = p.gyro_zero_rate_V;
      c.V_per_unit = p.gyro_sensitivity_V_per_deg_s / kRadPerDeg;
    } else {
      bandwidth_hz = p.accel_bandwidth_hz;
      density = i == static_cast<int>(BodyImuChannel::kAccelZ)
                    ? p.accel_z_noise_density_g_per_sqrt_hz
                    : p.accel_noise_density_g_per_sqrt_hz;
      sigma = p.accel_bias_sigma_g;
      c.range = p.accel_range_g;
      c.zero_V = p.accel_zero_g_V;
      c.V_per_unit = p.accel_sensitivity_V_per_g;
    }
    c.tau_s = 1.0 / (2.0 * std::numbers::pi * bandwidth_hz);
    c.noise_rms = density * std::sqrt(0.5 * std::numbers::pi * bandwidth_hz);
    // The constant offsets, drawn once in channel order (so the noise sequence that follows does
    // not depend on σ being zero or not).
    c.offset = sigma * rng_.normal();
  }
  time_ = p.time_origin;
  next_sample_ = p.time_origin;
}

std::uint16_t BodyImu::counts_for_voltage(const BodyImuParameters& params, double voltage_V) {
  const double full = std::ldexp(1.0, params.adc_bits);
  const double code = std::floor(voltage_V / params.adc_reference_V * full);
  return static_cast<std::uint16_t>(std::clamp(code, 0.0, full - 1.0));
}

double BodyImu::output(BodyImuChannel channel) const {
  const Channel& c = channels_[index(channel)];
  return std::clamp(c.signal + c.noise + c.offset, -c.range, c.range);
}

bool BodyImu::saturated(BodyImuChannel channel) const {
  const Channel& c = channels_[index(channel)];
  return std::abs(c.signal + c.noise + c.offset) >= c.range;
}

double BodyImu::voltage_V(BodyImuChannel channel) const {
  const Channel& c = channels_[index(channel)];
  return c.zero_V + c.V_per_unit * output(channel);
}

void BodyImu::convert() {
  BodyImuSample sample;
  sample.time = time_;
  for (int i = 0; i < kBodyImuChannelCount; ++i) {
    sample.counts[static_cast<std::size_t>(i)] = counts(static_cast<BodyImuChannel>(i));
  }
  last_sample_ = sample;
  ++samples_taken_;
  next_sample_ += params_.adc_period;
}

void BodyImu::update(const Eigen::Vector3d& w_S_rad_s, const Eigen::Vector3d& specific_force_S_m_s2,
                     Tick dt) {
  if (dt <= 0) fail("BodyImu::update: the step must be > 0 ps (got " + std::to_string(dt) + ")");
  if (!w_S_rad_s.allFinite() || !specific_force_S_m_s2.allFinite()) {
    fail("BodyImu::update: the angular velocity and the specific force must be finite");
  }
  const double g = params_.standard_gravity_m_s2;
  const std::array<double, kBodyImuChannelCount> u1 = {
      w_S_rad_s.x(), w_S_rad_s.y(), specific_force_S_m_s2.x() / g, specific_force_S_m_s2.y() / g,
      specific_force_S_m_s2.z() / g};

  // First update: settled on the input, noise from its stationary distribution, conversion 0.
  if (!started_) {
    for (int i = 0; i < kBodyImuChannelCount; ++i) {
      Channel& c = channels_[static_cast<std::size_t>(i)];
      c.signal = u1[static_cast<std::size_t>(i)];
      c.input = c.signal;
      if (c.noise_rms > 0.0) c.noise = c.noise_rms * rng_.normal();
    }
    started_ = true;
    convert();
  }

  // Exact step of x' = (u − x)/τ over h with u linear from u0 to u1 (first-order hold):
  //   x1 = a·x0 + (1 − a − b)·u0 + b·u1,  a = e^(−h/τ),  b = 1 − (1 − a)/(h/τ);
  // the filtered noise n1 = a·n0 + σ·√(1 − a²)·w, w ~ N(0, 1) (exact for an OU process).
  const auto advance = [this](Tick h, double f0, double f1, const auto& u_end) {
    for (int i = 0; i < kBodyImuChannelCount; ++i) {
      Channel& c = channels_[static_cast<std::size_t>(i)];
      if (c.h != h) {
        const double x = seconds_from_ticks(h) / c.tau_s;
        const double one_minus_a = -std::expm1(-x);
        const double b =
            (x < 1e-4) ? x / 2.0 - x * x / 6.0 + x * x * x / 24.0 : 1.0 - one_minus_a / x;
        c.h = h;
        c.a = 1.0 - one_minus_a;
        c.c1 = b;
        c.c0 = one_minus_a - b;
        c.q = c.noise_rms * std::sqrt(-std::expm1(-2.0 * x));
      }
      const double u_a = c.input + (u_end[static_cast<std::size_t>(i)] - c.input) * f0;
      const double u_b = c.input + (u_end[static_cast<std::size_t>(i)] - c.input) * f1;
      c.signal = c.a * c.signal + c.c0 * u_a + c.c1 * u_b;
      if (c.noise_rms > 0.0) c.noise = c.a * c.noise + c.q * rng_.normal();
    }
  };

  // Conversion instants inside (t0, t1]: integrate up to each one exactly and convert there.
  const Tick t0 = time_;
  const Tick t1 = t0 + dt;
  Tick ts = t0;
  while (next_sample_ <= t1) {
    const Tick instant = next_sample_;
    if (instant > ts) {
      advance(instant - ts, static_cast<double>(ts - t0) / static_cast<double>(dt),
              static_cast<double>(instant - t0) / static_cast<double>(dt), u1);
    }
    time_ = instant;
    ts = instant;
    convert();
  }
  if (t1 > ts) advance(t1 - ts, static_cast<double>(ts - t0) / static_cast<double>(dt), 1.0, u1);
  time_ = t1;
  for (int i = 0; i < kBodyImuChannelCount; ++i) {
    channels_[static_cast<std::size_t>(i)].input = u1[static_cast<std::size_t>(i)];
  }
}

BodyImuSensor::BodyImuSensor(Simulator& sim, std::string name, const PhysicsWorld& physics,
                             const RobotModel& model, const BodyImuParameters& params,
                             const std::string& sensor_name)
    : Component(sim, std::move(name)),
      mount_(physics,
             find_sensor_mount(model, sensor_name, SensorMount::Type::kImu, "IMU", "bunny:imu")),
      sensor_(params, RandomStream(rng())),
      step_(*this, this->name() + ".step", Phase::kSense,
            ClockDomain("physics", physics.step_period()),
            [this, dt = physics.step_period()](std::int64_t) {
              if (mount_.sample(dt)) {
                sensor_.update(mount_.w_S_rad_s(), mount_.specific_force_S(), dt);
              }
            }) {}

void BodyImuSensor::start() {
  step_.start();
}

}  // namespace bunnysim
