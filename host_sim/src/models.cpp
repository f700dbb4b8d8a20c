#include "wmm/sim/models.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace wmm::sim {
namespace {

double quantise(double v, double q) { return q > 0 ? q * std::round(v / q) : v; }

}  // namespace

double WheelMotor::step(hal::Duty duty, double h) {
  const double target = steady_speed(duty);
  const double a = std::exp(-h / tau_);
  // Exact solution of ω̇ = (target − ω)/τ with the duty held; the mean follows from the integral.
  const double mean = target + (omega_ - target) * tau_ / h * (1 - a);
  omega_ = target + (omega_ - target) * a;
  angle_ += mean * h;
  return mean;
}

std::int32_t Encoder::counts(double angle) const {
  return static_cast<std::int32_t>(std::floor(angle / (2 * std::numbers::pi) * cpr_));
}

double Encoder::counts_per_rad() const { return cpr_ / (2 * std::numbers::pi); }

fw::WheelPiConfig wheel_pi_config(const Models::Wheels& w) {
  fw::WheelPiConfig c;  // kp, ki, duty_max: the firmware's
  c.dt = static_cast<float>(w.inner_period);
  c.counts_per_rad = static_cast<float>(Encoder(w.counts_per_rev).counts_per_rad());
  return c;
}

WheelDrive::WheelDrive(const Models::Wheels& w)
    : h_(w.inner_period), motor_(w.time_constant, w.max_speed), encoder_(w.counts_per_rev), pi_(wheel_pi_config(w)) {}

double WheelDrive::step(double setpoint, bool brake, std::int32_t offset, bool stuck) {
  // As in the SysTick ISR: read the encoder, update the PI, apply the duty for one period.
  if (!stuck) read_ = encoder_.counts(motor_.angle()) + offset;
  if (brake) {
    pi_.reset();
    return motor_.step(0, h_);
  }
  const hal::Duty duty = pi_.update(static_cast<float>(setpoint), read_);
  return motor_.step(duty, h_);
}

Servo::Servo(const Models::Servos& s, std::size_t joint, double initial)
    : c_(s), lo_(s.limits[joint][0]), hi_(s.limits[joint][1]), sp_(std::clamp(initial, lo_, hi_)), theta_(initial) {}

double Servo::step(double rate_setpoint, double h) {
  sp_ = std::clamp(sp_ + rate_setpoint * h, lo_, hi_);
  double delta = c_.time_constant > 0 ? (sp_ - theta_) * (1 - std::exp(-h / c_.time_constant)) : sp_ - theta_;
  if (std::isfinite(c_.max_rate)) delta = std::clamp(delta, -c_.max_rate * h, c_.max_rate * h);
  const double next = std::clamp(theta_ + delta, std::min(lo_, theta_), std::max(hi_, theta_));
  const double mean = (next - theta_) / h;
  theta_ = next;
  return mean;
}

double Servo::feedback(double theta) const { return quantise(theta, c_.resolution); }

SeamError SeamSensor::measure(const SeamError& truth) {
  // What the sensor reads now (quantised after the noise, as an ADC would).
  SeamError r = truth;
  if (c_.noise > 0) {
    std::normal_distribution<double> n(0.0, c_.noise);
    r.e1 += n(rng_);
    r.e2 += n(rng_);
  }
  if (c_.heading_noise > 0) {
    std::normal_distribution<double> n(0.0, c_.heading_noise);
    r.e3 = wrap_angle(r.e3 + n(rng_));
  }
  r.e1 = quantise(r.e1, c_.resolution);
  r.e2 = quantise(r.e2, c_.resolution);
  r.e3 = wrap_angle(quantise(r.e3, c_.heading_resolution));
  // Latency: the reading taken `latency_ticks` ago arrives now (the first reading until then).
  pipe_.push_back(r);
  if (pipe_.size() > c_.latency_ticks + 1) pipe_.pop_front();
  const SeamError arriving = pipe_.front();
  // Dropout: nothing arrives this tick; the controller keeps the last delivered reading.
  bool lost = false;
  if (c_.dropout > 0) lost = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < c_.dropout;
  if (lost && have_) {
    ++dropped_;
    return held_;
  }
  held_ = arriving;
  have_ = true;
  return held_;
}

std::vector<Fault> slip_faults(const Models::Slip& s) {
  std::vector<Fault> faults;
  for (const auto& [wheel, scale] : {std::pair{0, s.right}, std::pair{1, s.left}}) {
    if (scale == 1.0) continue;
    Fault f;
    f.kind = Fault::Kind::wheel_slip;
    f.start = s.start;
    f.end = s.end;
    f.wheel = wheel;
    f.value = scale;
    faults.push_back(f);
  }
  return faults;
}

double slip_scale(const std::vector<Fault>& faults, std::size_t wheel, double t) {
  double scale = 1.0;
  for (const Fault& f : faults) {
    if (f.kind == Fault::Kind::wheel_slip && f.on_wheel(wheel) && f.active(t)) scale *= f.value;
  }
  return scale;
}

double slip_scale(const Models::Slip& s, bool right, double t) { return slip_scale(slip_faults(s), right ? 0 : 1, t); }

namespace {

// The scenario's faults, after the wheel_slip faults its models.slip amounts to.
std::vector<Fault> plant_faults(const Scenario& sc) {
  std::vector<Fault> faults = slip_faults(sc.models.slip);
  faults.insert(faults.end(), sc.faults.begin(), sc.faults.end());
  return faults;
}

}  // namespace

PlantModels::PlantModels(const Scenario& sc, const PlantState& initial, int substeps)
    : m_(sc.models),
      faults_(plant_faults(sc)),
      steps_per_tick_(sc.models.wheels_on() ? static_cast<int>(std::llround(sc.period / sc.models.wheels.inner_period))
                                            : substeps),
      servos_{Servo(sc.models.servos, 0, initial.theta[0]), Servo(sc.models.servos, 1, initial.theta[1]),
              Servo(sc.models.servos, 2, initial.theta[2])},
      right_(sc.models.wheels),
      left_(sc.models.wheels),
      sensor_(sc.models.seam_sensor) {}

std::array<double, 3> PlantModels::joint_feedback(const Joints& theta) const {
  return {servos_[0].feedback(theta[0]), servos_[1].feedback(theta[1]), servos_[2].feedback(theta[2])};
}

std::uint8_t PlantModels::encoder_valid() const {
  if (!m_.wheels_on()) return 0x04;
  return right_.feedback_valid() && left_.feedback_valid() ? 0x04 : 0x00;  // wire::kValidEncoders
}

void PlantModels::advance(Plant& plant, const ActuatorCommand& cmd, double t, double T) {
  using K = Fault::Kind;
  const double h = T / steps_per_tick_;
  const bool servos = m_.servos_on();
  for (int i = 0; i < steps_per_tick_; ++i) {
    const double ti = t + i * h;
    // Faults: per wheel a slip scale, an encoder offset (a glitch stays in the count), stuck.
    std::array<std::int32_t, 2> offset{};
    std::array<bool, 2> stuck{};
    const std::array<double, 2> scale{slip_scale(faults_, 0, ti), slip_scale(faults_, 1, ti)};
    std::array<bool, 3> joint_stuck{};
    std::array<double, 3> joint_rate_max{};
    joint_rate_max.fill(std::numeric_limits<double>::infinity());
    for (const Fault& f : faults_) {
      for (std::size_t w = 0; w < 2; ++w) {
        if (!f.on_wheel(w)) continue;
        if (f.kind == K::encoder_glitch && ti >= f.start) offset[w] += static_cast<std::int32_t>(f.value);
        if (f.kind == K::encoder_stuck && f.active(ti)) stuck[w] = true;
      }
      if (f.kind == K::servo_stuck && f.active(ti)) joint_stuck[f.joint] = true;
      if (f.kind == K::servo_rate_limit && f.active(ti)) joint_rate_max[f.joint] = std::min(joint_rate_max[f.joint], f.value);
    }
    ActuatorCommand actual;
    for (std::size_t j = 0; j < 3; ++j) {
      // A stuck or rate-limited joint: its set-point still integrates in the servo, the joint lags.
      const double rate = servos ? servos_[j].step(cmd.theta_dot[j], h) : cmd.theta_dot[j];
      actual.theta_dot[j] = joint_stuck[j] ? 0.0 : std::clamp(rate, -joint_rate_max[j], joint_rate_max[j]);
    }
    const double wr = m_.wheels_on() ? right_.step(cmd.omega_rw, cmd.brake, offset[0], stuck[0]) : (cmd.brake ? 0 : cmd.omega_rw);
    const double wl = m_.wheels_on() ? left_.step(cmd.omega_lw, cmd.brake, offset[1], stuck[1]) : (cmd.brake ? 0 : cmd.omega_lw);
    actual.omega_rw = wr * scale[0];
    actual.omega_lw = wl * scale[1];
    plant.advance(actual, h);
  }
}

}  // namespace wmm::sim
