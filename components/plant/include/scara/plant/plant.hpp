#pragma once
// The simulated SCARA arm with the paper's disturbances (eq. 14):
//
//   M̃(q, t) q̈ + C̃(q, q̇, t) q̇ + G̃(q, t) + d(q̇) = τ
//   M̃ = (1 + 0.2 sin 2t) M,  C̃ = (1 + 0.1 sin 2t) C,  G̃ = (1 + 0.05 sin 2t) G     (ΔM, ΔC, ΔG)
//   d_i = f_c sgn(q̇_i)(1 − e^{−q̇_i²/s²}) + f_s sgn(q̇_i) e^{−q̇_i²/s²} + f_v q̇_i    (Stribeck)
//
// The friction law is discontinuous at q̇_i = 0; read as a set-valued law there, a joint at rest
// stays at rest while the force it must resist is within ±f_s. The integrator treats it so
// (Moreau–Jean time stepping, implicit in the velocity): on each inner step h
//
//   A v⁺ + F(v⁺) ∋ b,   A = M̃/h + diag(f_v),   b = M̃ v/h + τ − C̃ v − G̃,   q⁺ = q + h v⁺,
//
// where F_i(v) = sgn(v)[f_c + (f_s − f_c) e^{−v²/s²}] and F_i(0) = [−f_s, f_s]. The inclusion
// is solved by projected Gauss–Seidel over the joints with an exact scalar solve per joint, so
// sticking is exact (v = 0, no chatter) and sliding is first-order accurate. The control torque
// is held for the whole period (zero-order hold), split into `substeps` inner steps.

#include <limits>
#include <optional>
#include <string>

#include "scara/common/types.hpp"
#include "scara/model/scara_model.hpp"

namespace scara {

struct FrictionParameters {
  bool enabled = true;
  JointVector coulomb = (JointVector() << 3.1, 2.7, 0.75, 16.0).finished();     // f_c
  JointVector static_ = (JointVector() << 19.0, 19.0, 9.5, 100.0).finished();   // f_s
  JointVector viscous = (JointVector() << 0.9, 0.9, 0.6, 6.0).finished();       // f_v
  JointVector stribeck_velocity = (JointVector() << 0.39, 0.39, 0.15, 0.39).finished();  // s
};

struct UncertaintyParameters {
  bool enabled = true;
  double inertia_fraction = 0.2;    // ΔM = 0.2 sin(ωt) M
  double coriolis_fraction = 0.1;   // ΔC = 0.1 sin(ωt) C
  double gravity_fraction = 0.05;   // ΔG = 0.05 sin(ωt) G
  double angular_frequency = 2.0;   // ω [rad/s]
};

struct PlantParameters {
  ScaraParameters model;
  FrictionParameters friction;
  UncertaintyParameters uncertainty;
  // |τ_i| ≤ torque_limit_i; infinity means no limit.
  JointVector torque_limit = JointVector::Constant(std::numeric_limits<double>::infinity());
  // The drive's slew limit, the last line of defence against a jolt: |τ_i(k) − τ_i(k − 1)| ≤
  // torque_rate_limit_i [N·m, N per period] for the torque the drive holds; infinity means off.
  JointVector torque_rate_limit = JointVector::Constant(std::numeric_limits<double>::infinity());
  // d3 stroke end stops [m]; a joint that reaches one stops there (inelastic).
  double stroke_min = -std::numeric_limits<double>::infinity();
  double stroke_max = std::numeric_limits<double>::infinity();
  int substeps = 10;  // inner integration steps per control period
  // The state counts as diverged when any |q̇_i| exceeds this (or any value is non-finite).
  double divergence_velocity = 1e3;
};

std::optional<std::string> validate(const PlantParameters& parameters);

// Friction torque of the law above at velocity v, with sgn(0) = 0 (for reporting).
JointVector stribeck_friction(const FrictionParameters& friction, const JointVector& velocity);

class ScaraPlant {
 public:
  explicit ScaraPlant(PlantParameters parameters);  // throws std::invalid_argument

  void reset(const JointState& initial);
  // Advance one control period holding `torque` (slew-limited against the last period's, then
  // saturated). Allocation-free.
  void step(const JointVector& torque, double period_s) noexcept;

  // The holding brakes close (the command-loss policy's latched stop, docs/loop-decisions.md):
  // from now on the arm stands still where it is, q̇ = 0, whatever torque is commanded, as a
  // SCARA's axis brakes hold it with the drives off. reset() releases them.
  void engage_brakes() noexcept;
  // Opens the brakes again (the drives are enabled: the first command arrived).
  void release_brakes() noexcept { braked_ = false; }
  bool braked() const noexcept { return braked_; }

  const JointState& state() const noexcept { return state_; }
  const JointVector& applied_torque() const noexcept { return applied_torque_; }
  bool diverged() const noexcept { return diverged_; }
  // Periods in which the drive's slew limit (torque_rate_limit) clipped the command.
  long rate_limited_periods() const noexcept { return rate_limited_periods_; }
  // Inner steps where the active-set solver did not settle and Gauss–Seidel was used instead.
  long fallback_steps() const noexcept { return fallback_steps_; }
  const PlantParameters& parameters() const noexcept { return parameters_; }

 private:
  void inner_step(double h) noexcept;
  PlantParameters parameters_;
  JointState state_;
  JointVector applied_torque_ = JointVector::Zero();
  bool diverged_ = false;
  bool braked_ = false;
  long fallback_steps_ = 0;
  long rate_limited_periods_ = 0;
};

}  // namespace scara
