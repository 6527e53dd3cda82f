#include "scara/plant/plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace scara {
namespace {

constexpr int kMaxActiveSetRounds = 16;
constexpr int kMaxNewtonIterations = 40;
constexpr int kMaxGaussSeidelSweeps = 2000;
constexpr double kVelocityTolerance = 1e-13;  // [rad/s, m/s]

double sign(double value) { return value > 0.0 ? 1.0 : (value < 0.0 ? -1.0 : 0.0); }

// Magnitude g(w) = f_c + (f_s − f_c) e^{−w²/s²} of the sliding friction and its slope g'(w).
struct Stribeck {
  double coulomb, static_force, inv_s2;
  double magnitude(double w) const { return coulomb + (static_force - coulomb) * std::exp(-w * w * inv_s2); }
  double slope(double w) const {
    return -2.0 * (static_force - coulomb) * w * inv_s2 * std::exp(-w * w * inv_s2);
  }
};

// Solves a w + F(w) ∋ r for one joint, F the Stribeck law (set-valued at 0), a > 0.
// `guess` is the previous iterate, used to start Newton on the same branch.
double solve_joint_velocity(double a, double r, const Stribeck& law, double guess) {
  const double magnitude = std::abs(r);
  if (magnitude <= law.static_force) return 0.0;  // sticks: the friction can hold the joint
  const double sigma = sign(r);
  // residual(w) = a w + g(w) − |r| for w ≥ 0; residual(0) < 0 and residual(|r|/a) ≥ 0, so
  // [0, |r|/a] brackets a root. Newton, kept inside the bracket.
  double low = 0.0;
  double high = magnitude / a;
  double w = std::clamp(sigma * guess, low, high);
  if (w <= 0.0) w = std::max(0.0, (magnitude - law.coulomb) / a);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double residual = a * w + law.magnitude(w) - magnitude;
    if (residual > 0.0) {
      high = w;
    } else {
      low = w;
    }
    const double slope = a + law.slope(w);
    double next = slope > 0.0 ? w - residual / slope : 0.5 * (low + high);
    if (!(next > low && next < high)) next = 0.5 * (low + high);
    if (std::abs(next - w) <= 1e-15 * (1.0 + w)) {
      w = next;
      break;
    }
    w = next;
  }
  return sigma * w;
}

// Slow but always convergent for monotone laws: projected Gauss–Seidel over the joints.
JointVector solve_gauss_seidel(const JointMatrix& a, const JointVector& b, const std::array<Stribeck, kJointCount>& law,
                               JointVector v) {
  for (int sweep = 0; sweep < kMaxGaussSeidelSweeps; ++sweep) {
    double largest_change = 0.0;
    for (int j = 0; j < kJointCount; ++j) {
      const double r = b(j) - a.row(j).dot(v) + a(j, j) * v(j);
      const double updated = solve_joint_velocity(a(j, j), r, law[j], v(j));
      largest_change = std::max(largest_change, std::abs(updated - v(j)));
      v(j) = updated;
    }
    if (largest_change <= kVelocityTolerance) break;
  }
  return v;
}

// One inner step's velocity problem. With A0 = M̃/h and b0 = M̃ v/h + τ − C̃ v − G̃ it reads
//   A0 v⁺ + θ (f_v v⁺ + F(v⁺)) + (1 − θ)(f_v v + F(v)) ∋ b0,
// per joint θ = ½ (trapezoidal, second order) while the joint slides the same way at both ends
// of the step, θ = 1 (implicit Euler, which makes sticking exact) when it starts at rest, stops
// or reverses within the step.
struct VelocityProblem {
  JointMatrix inertia_over_step;             // A0
  JointVector rhs;                           // b0
  JointVector viscous;                       // f_v
  JointVector start;                         // v
  std::array<Stribeck, kJointCount> law;
};

// Newton on one active-set guess: the sliding joints' smooth equations (A v − b plus their
// weighted friction), v_j = 0 for the sticking ones. True once a step is within tolerance.
bool newton(const VelocityProblem& problem, const JointMatrix& a, const JointVector& b, const JointVector& weight,
            const std::array<double, kJointCount>& direction, JointVector& v) {
  for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
    JointVector residual = a * v - b;
    JointMatrix jacobian = a;
    for (int j = 0; j < kJointCount; ++j) {
      if (direction[j] == 0.0) {
        // Sticking joint: v_j = 0 is its equation.
        jacobian.row(j).setZero();
        jacobian(j, j) = 1.0;
        residual(j) = v(j);
      } else {
        const double w = std::abs(v(j));
        residual(j) += weight(j) * direction[j] * problem.law[j].magnitude(w);
        jacobian(j, j) += weight(j) * problem.law[j].slope(w);
      }
    }
    const JointVector delta = jacobian.partialPivLu().solve(residual);
    if (!delta.allFinite()) return false;
    v -= delta;
    if (delta.cwiseAbs().maxCoeff() <= kVelocityTolerance) return true;
  }
  return false;
}

// Active-set Newton: guess which joints stick (v_j = 0) and which slide with which sign, solve
// the smooth equations of the sliding ones by Newton, then check that each sticking joint's
// friction lies within ±f_s and each sliding joint kept its sign; move the joints that violate
// this and repeat. Warm-started from the step's initial velocity it usually settles in one
// round. Returns false if it did not settle (the caller falls back to Gauss–Seidel).
bool solve_active_set(const VelocityProblem& problem, JointVector& v) {
  std::array<double, kJointCount> direction{};  // 0: sticks, ±1: slides that way
  for (int j = 0; j < kJointCount; ++j) direction[j] = sign(problem.start(j));
  for (int round = 0; round < kMaxActiveSetRounds; ++round) {
    // Assemble A and b for this guess.
    JointMatrix a = problem.inertia_over_step;
    JointVector b = problem.rhs;
    JointVector weight;
    for (int j = 0; j < kJointCount; ++j) {
      const double start = problem.start(j);
      weight(j) = (direction[j] != 0.0 && sign(start) == direction[j]) ? 0.5 : 1.0;
      a(j, j) += weight(j) * problem.viscous(j);
      b(j) -= (1.0 - weight(j)) * (problem.viscous(j) * start + sign(start) * problem.law[j].magnitude(std::abs(start)));
      if (direction[j] == 0.0) {
        v(j) = 0.0;
      } else if (direction[j] * v(j) <= 0.0) {
        v(j) = direction[j] * 1e-9;
      }
    }
    if (!newton(problem, a, b, weight, direction, v)) return false;
    bool consistent = true;
    const JointVector friction = b - a * v;  // the friction each sticking joint must supply
    for (int j = 0; j < kJointCount; ++j) {
      if (direction[j] == 0.0) {
        if (std::abs(friction(j)) > problem.law[j].static_force) {
          direction[j] = sign(friction(j));
          consistent = false;
        }
      } else if (direction[j] * v(j) <= 0.0) {
        direction[j] = 0.0;
        consistent = false;
      }
    }
    if (consistent) return true;
  }
  return false;
}

}  // namespace

std::optional<std::string> validate(const PlantParameters& p) {
  if (auto error = validate(p.model)) return "model: " + *error;
  const FrictionParameters& f = p.friction;
  for (int j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(f.coulomb(j)) || f.coulomb(j) < 0.0) return "friction coulomb must be >= 0";
    if (!std::isfinite(f.static_(j)) || f.static_(j) < 0.0) return "friction static must be >= 0";
    if (!std::isfinite(f.viscous(j)) || f.viscous(j) < 0.0) return "friction viscous must be >= 0";
    if (!std::isfinite(f.stribeck_velocity(j)) || f.stribeck_velocity(j) <= 0.0) {
      return "friction stribeck velocity must be > 0";
    }
    if (std::isnan(p.torque_limit(j)) || p.torque_limit(j) <= 0.0) {
      return "torque limit must be > 0 (infinity for none)";
    }
    if (std::isnan(p.torque_rate_limit(j)) || p.torque_rate_limit(j) <= 0.0) {
      return "torque rate limit must be > 0 (infinity for none)";
    }
  }
  const UncertaintyParameters& u = p.uncertainty;
  if (!std::isfinite(u.inertia_fraction) || std::abs(u.inertia_fraction) >= 1.0) {
    return "uncertainty inertia fraction must satisfy |fraction| < 1 so that M stays positive definite";
  }
  if (!std::isfinite(u.coriolis_fraction) || !std::isfinite(u.gravity_fraction) ||
      !std::isfinite(u.angular_frequency)) {
    return "uncertainty fractions and frequency must be finite";
  }
  if (std::isnan(p.stroke_min) || std::isnan(p.stroke_max) || p.stroke_min >= p.stroke_max) {
    return "stroke limits must satisfy stroke_min < stroke_max";
  }
  if (p.substeps < 1) return "substeps must be >= 1";
  if (!(p.divergence_velocity > 0.0)) return "divergence velocity must be > 0";
  return std::nullopt;
}

JointVector stribeck_friction(const FrictionParameters& f, const JointVector& v) {
  JointVector d;
  for (int j = 0; j < kJointCount; ++j) {
    const double e = std::exp(-v(j) * v(j) / (f.stribeck_velocity(j) * f.stribeck_velocity(j)));
    d(j) = sign(v(j)) * (f.coulomb(j) * (1.0 - e) + f.static_(j) * e) + f.viscous(j) * v(j);
  }
  return d;
}

ScaraPlant::ScaraPlant(PlantParameters parameters) : parameters_(std::move(parameters)) {
  if (auto error = validate(parameters_)) throw std::invalid_argument("plant: " + *error);
}

void ScaraPlant::reset(const JointState& initial) {
  state_ = initial;
  applied_torque_.setZero();
  diverged_ = false;
  braked_ = false;
  rate_limited_periods_ = 0;
}

void ScaraPlant::engage_brakes() noexcept {
  braked_ = true;
  state_.velocity.setZero();
}

void ScaraPlant::step(const JointVector& torque, double period_s) noexcept {
  bool rate_limited = false;
  for (int j = 0; j < kJointCount; ++j) {
    const double limit = parameters_.torque_limit(j);
    // A non-finite command never reaches the arm (the nodes reject it before; this is the floor).
    double held = std::isfinite(torque(j)) ? torque(j) : 0.0;
    const double rate = parameters_.torque_rate_limit(j);
    if (std::isfinite(rate)) {  // off (infinity) leaves the command untouched, bit for bit
      const double previous = applied_torque_(j);
      if (std::abs(held - previous) > rate) {
        held = previous + std::copysign(rate, held - previous);
        rate_limited = true;
      }
    }
    applied_torque_(j) = std::clamp(held, -limit, limit);
  }
  if (rate_limited) ++rate_limited_periods_;
  if (diverged_) return;  // a diverged state is held, not integrated further
  if (braked_) {           // brakes closed: the arm stands still, only time goes on
    applied_torque_.setZero();
    state_.time_s += period_s;
    return;
  }
  const int substeps = parameters_.substeps;
  const double h = period_s / substeps;
  const double start = state_.time_s;
  for (int i = 0; i < substeps; ++i) {
    inner_step(h);
    state_.time_s = start + (i + 1) * h;
    if (!state_.position.allFinite() || !state_.velocity.allFinite() ||
        state_.velocity.cwiseAbs().maxCoeff() > parameters_.divergence_velocity) {
      diverged_ = true;
      return;
    }
  }
  state_.time_s = start + period_s;  // exact period boundary, free of accumulated rounding
}

void ScaraPlant::inner_step(double h) noexcept {
  const PlantParameters& p = parameters_;
  const JointVector q = state_.position;
  const JointVector v = state_.velocity;
  // Configuration-dependent terms at the step's midpoint (second order in h).
  const JointVector midpoint = q + 0.5 * h * v;
  double inertia_scale = 1.0;
  double coriolis_scale = 1.0;
  double gravity_scale = 1.0;
  if (p.uncertainty.enabled) {
    const double wave = std::sin(p.uncertainty.angular_frequency * (state_.time_s + 0.5 * h));
    inertia_scale += p.uncertainty.inertia_fraction * wave;
    coriolis_scale += p.uncertainty.coriolis_fraction * wave;
    gravity_scale += p.uncertainty.gravity_fraction * wave;
  }
  // The drive inertia is a property of the motor, not of the uncertain link model.
  JointMatrix inertia = mass_matrix(p.model, midpoint);
  inertia.diagonal() -= p.model.drive_inertia;
  inertia *= inertia_scale;
  inertia.diagonal() += p.model.drive_inertia;
  const JointVector gravity = gravity_scale * gravity_vector(p.model);
  // The velocity-product term C(q, q̇) q̇ at a predicted midpoint velocity (friction left out of
  // the predictor): keeps the smooth dynamics second order, and so energy drift small.
  const Eigen::LLT<JointMatrix> inertia_factor(inertia);
  const JointVector start_bias = coriolis_scale * (coriolis_matrix(p.model, midpoint, v) * v) + gravity;
  const JointVector half_velocity = v + 0.5 * h * inertia_factor.solve(applied_torque_ - start_bias);
  const JointVector bias =
      coriolis_scale * (coriolis_matrix(p.model, midpoint, half_velocity) * half_velocity) + gravity;

  VelocityProblem problem;
  problem.inertia_over_step = inertia / h;
  problem.rhs = problem.inertia_over_step * v + applied_torque_ - bias;
  JointVector next = v;
  if (!p.friction.enabled) {
    next = v + h * inertia_factor.solve(applied_torque_ - bias);
  } else {
    problem.viscous = p.friction.viscous;
    problem.start = v;
    for (int j = 0; j < kJointCount; ++j) {
      const double s = p.friction.stribeck_velocity(j);
      problem.law[j] = Stribeck{p.friction.coulomb(j), p.friction.static_(j), 1.0 / (s * s)};
    }
    if (!solve_active_set(problem, next)) {
      ++fallback_steps_;
      JointMatrix a = problem.inertia_over_step;
      a.diagonal() += problem.viscous;
      next = solve_gauss_seidel(a, problem.rhs, problem.law, v);
    }
  }
  state_.velocity = next;
  state_.position = q + 0.5 * h * (v + next);
  // d3 end stops: the shaft stops dead at the limit.
  if (state_.position(2) < p.stroke_min) {
    state_.position(2) = p.stroke_min;
    state_.velocity(2) = std::max(0.0, state_.velocity(2));
  } else if (state_.position(2) > p.stroke_max) {
    state_.position(2) = p.stroke_max;
    state_.velocity(2) = std::min(0.0, state_.velocity(2));
  }
}

}  // namespace scara
