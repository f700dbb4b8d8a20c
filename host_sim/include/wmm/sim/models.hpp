#pragma once
// Sensor and actuator models of `wmm-scenario/2` (Scenario::Models): they sit between the plant
// and whatever controller backend runs (double, SIL, PIL), so every backend receives the same
// measured inputs and drives the same actuators.
//
// - WheelMotor: ω̇ = (gain·duty − ω)/τ with gain = max_speed / kDutyFull, integrated exactly over
//   each inner period (duty held); the wheel angle integrates ω exactly.
// - Encoder: floor(angle · cpr / 2π) counts.
// - WheelDrive: one wheel: the firmware's fw::WheelSpeedPi (the same header the board runs) on
//   the encoder counts, driving a WheelMotor, one update per inner period.
// - Servo: position set-point = ∫ θ̇_d (clamped to the limits); the joint follows it with a
//   first-order lag τ (exact per step), rate-limited and position-clamped; feedback quantised.
// - SeamSensor: quantised, noisy (seeded mt19937_64), delayed by whole ticks, with dropouts
//   (the previous delivered reading is held).
// - Slip: ground speed of each wheel = scale × r × ω inside the time window.
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "wmm/fw/wheel_pi.hpp"
#include "wmm/sim/kinematics.hpp"
#include "wmm/sim/plant.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

class WheelMotor {
 public:
  WheelMotor(double time_constant, double max_speed) : tau_(time_constant), max_speed_(max_speed) {}
  // Holds `duty` for h seconds; returns the mean speed over the step (angle increment / h).
  double step(hal::Duty duty, double h);
  [[nodiscard]] double speed() const { return omega_; }
  [[nodiscard]] double angle() const { return angle_; }
  [[nodiscard]] double steady_speed(hal::Duty duty) const { return max_speed_ * duty / hal::kDutyFull; }

 private:
  double tau_, max_speed_;
  double omega_ = 0, angle_ = 0;
};

class Encoder {
 public:
  explicit Encoder(std::uint32_t counts_per_rev) : cpr_(counts_per_rev) {}
  [[nodiscard]] std::int32_t counts(double angle) const;
  [[nodiscard]] double counts_per_rad() const;

 private:
  std::uint32_t cpr_;
};

// The firmware PI config for a wheel model (gains and limits as the board's, rate and encoder
// from the scenario).
[[nodiscard]] fw::WheelPiConfig wheel_pi_config(const Models::Wheels& w);

class WheelDrive {
 public:
  explicit WheelDrive(const Models::Wheels& w);
  // One inner period with set-point `setpoint` (rad/s), or braked (the PI reset, the bridge
  // shorted: duty 0); returns the wheel's mean speed over it. The encoder reads `offset` more
  // counts than the wheel turned, and nothing new while `stuck`.
  double step(double setpoint, bool brake = false, std::int32_t offset = 0, bool stuck = false);
  // The firmware's encoder health (fw::WheelSpeedPi::encoder_fault).
  [[nodiscard]] bool feedback_valid() const { return !pi_.encoder_fault(); }
  [[nodiscard]] const WheelMotor& motor() const { return motor_; }
  [[nodiscard]] const fw::WheelSpeedPi& pi() const { return pi_; }

 private:
  double h_;
  WheelMotor motor_;
  Encoder encoder_;
  fw::WheelSpeedPi pi_;
  std::int32_t read_ = 0;
};

class Servo {
 public:
  Servo(const Models::Servos& s, std::size_t joint, double initial);
  // Rate set-point held for h seconds; returns the joint's mean rate over the step.
  double step(double rate_setpoint, double h);
  [[nodiscard]] double position() const { return theta_; }
  [[nodiscard]] double setpoint() const { return sp_; }
  [[nodiscard]] double feedback(double theta) const;

 private:
  Models::Servos c_;
  double lo_, hi_;
  double sp_, theta_;
};

class SeamSensor {
 public:
  explicit SeamSensor(const Models::SeamSensor& c) : c_(c), rng_(c.seed) {}
  // The true error at this tick in, the reading the controller gets this tick out.
  SeamError measure(const SeamError& truth);
  [[nodiscard]] std::uint32_t dropped() const { return dropped_; }

 private:
  Models::SeamSensor c_;
  std::mt19937_64 rng_;
  std::deque<SeamError> pipe_;
  SeamError held_{};
  bool have_ = false;
  std::uint32_t dropped_ = 0;
};

// models.slip as the wheel_slip faults it amounts to (one per wheel whose scale is not 1):
// PlantModels applies both kinds of slip as these faults.
[[nodiscard]] std::vector<Fault> slip_faults(const Models::Slip& s);
// Ground-speed scale of wheel 0 (right) or 1 (left) at t: the product of the scales of the
// wheel_slip faults active on it (1 without any).
[[nodiscard]] double slip_scale(const std::vector<Fault>& faults, std::size_t wheel, double t);
// The scale models.slip alone gives the right or left wheel at t.
[[nodiscard]] double slip_scale(const Models::Slip& s, bool right, double t);

// All models of a scenario around one Plant: measurement at t_k, actuation over [t_k, t_k+T).
class PlantModels {
 public:
  // The scenario's faults that act on the plant and its sensors (servo, wheel, encoder) are
  // applied here; the others by the runner.
  PlantModels(const Scenario& sc, const PlantState& initial, int substeps);
  // wire::kValidEncoders when both wheels' encoders are healthy (always without a wheel model).
  [[nodiscard]] std::uint8_t encoder_valid() const;
  [[nodiscard]] std::array<double, 3> joint_feedback(const Joints& theta) const;
  [[nodiscard]] SeamError seam_reading(const SeamError& truth) { return sensor_.measure(truth); }
  // Integrates the plant over one control period from t with the controller's set-points.
  void advance(Plant& plant, const ActuatorCommand& cmd, double t, double T);
  // Sub-steps the Plant should be built with when models are on (one RK4 step per inner step).
  [[nodiscard]] static int plant_substeps() { return 1; }

 private:
  const Models& m_;
  std::vector<Fault> faults_;  // the scenario's, after models.slip's (slip_faults)
  int steps_per_tick_;
  std::array<Servo, 3> servos_;
  WheelDrive right_, left_;
  SeamSensor sensor_;
};

}  // namespace wmm::sim
