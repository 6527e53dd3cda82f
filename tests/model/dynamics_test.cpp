// Structural properties of the SCARA rigid-body dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G (eq. 10),
// each checked against an independent numerical construction rather than the model's own
// closed forms: finite differences of M, a direct sum of the bodies' kinetic energies, and a
// long free-motion integration.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "model_test_support.hpp"
#include "scara/model/scara_model.hpp"

namespace scara {
namespace {

constexpr int kRandomStates = 200;
// Step of the central finite differences of M: truncation O(h²) ≈ 1e-12, rounding
// O(ε / h) ≈ 1e-10 on entries of order 1.
constexpr double kDifferenceStep = 1e-6;
constexpr double kDifferenceTolerance = 1e-7;

std::string describe(const JointVector& q, const JointVector& qd) {
  std::ostringstream text;
  text.precision(17);
  text << "q = [" << q.transpose() << "], qd = [" << qd.transpose() << "]";
  return text.str();
}

// ∂M/∂q_k by central difference.
JointMatrix mass_matrix_partial(const ScaraParameters& p, const JointVector& q, int k) {
  JointVector step = JointVector::Zero();
  step(k) = kDifferenceStep;
  return (mass_matrix(p, q + step) - mass_matrix(p, q - step)) / (2.0 * kDifferenceStep);
}

// Ṁ = dM/dt along q̇, as the central difference of M along the direction q̇.
JointMatrix mass_matrix_rate(const ScaraParameters& p, const JointVector& q,
                             const JointVector& qd) {
  return (mass_matrix(p, q + kDifferenceStep * qd) - mass_matrix(p, q - kDifferenceStep * qd)) /
         (2.0 * kDifferenceStep);
}

// Christoffel symbols of the first kind from finite differences of M:
// Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i); gamma[k](i, j) holds Γ_ijk.
std::array<JointMatrix, kJointCount> christoffel_symbols(const ScaraParameters& p,
                                                         const JointVector& q) {
  std::array<JointMatrix, kJointCount> partial;
  for (int k = 0; k < kJointCount; ++k) partial[k] = mass_matrix_partial(p, q, k);
  std::array<JointMatrix, kJointCount> gamma;
  for (int k = 0; k < kJointCount; ++k) {
    for (int i = 0; i < kJointCount; ++i) {
      for (int j = 0; j < kJointCount; ++j) {
        gamma[k](i, j) = 0.5 * (partial[k](i, j) + partial[j](i, k) - partial[i](j, k));
      }
    }
  }
  return gamma;
}

TEST(ScaraDynamics, MassMatrixIsSymmetricPositiveDefiniteAtRandomStates) {
  const ScaraParameters p = test::paper_parameters();
  test::StateSampler sampler(1);
  double smallest_eigenvalue = 1e300;
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const JointMatrix m = mass_matrix(p, q);
    EXPECT_EQ((m - m.transpose()).cwiseAbs().maxCoeff(), 0.0) << "M(q) not symmetric at q = ["
                                                               << q.transpose() << "]";
    const Eigen::LLT<JointMatrix> cholesky(m);
    EXPECT_EQ(cholesky.info(), Eigen::Success) << "q = [" << q.transpose() << "]";
    const Eigen::SelfAdjointEigenSolver<JointMatrix> eigen(m);
    ASSERT_EQ(eigen.info(), Eigen::Success);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "q = [" << q.transpose() << "]";
    smallest_eigenvalue = std::min(smallest_eigenvalue, eigen.eigenvalues().minCoeff());
  }
  RecordProperty("smallest_eigenvalue", test::format_number(smallest_eigenvalue));
}

TEST(ScaraDynamics, MassMatrixWithDriveInertiaIsSymmetricPositiveDefiniteAndAddsItsDiagonal) {
  test::StateSampler sampler(2);
  for (int i = 0; i < kRandomStates; ++i) {
    ScaraParameters p = test::paper_parameters();
    const JointVector q = sampler.position();
    const JointMatrix without_drives = mass_matrix(p, q);
    p.drive_inertia = sampler.drive_inertia();
    const JointMatrix m = mass_matrix(p, q);
    EXPECT_EQ((m - m.transpose()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(Eigen::LLT<JointMatrix>(m).info(), Eigen::Success);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<JointMatrix>(m).eigenvalues().minCoeff(), 0.0);
    const JointMatrix expected_difference = p.drive_inertia.asDiagonal();
    EXPECT_LT((m - without_drives - expected_difference).cwiseAbs().maxCoeff(), 1e-15)
        << "drive inertia must enter M only on its diagonal";
  }
}

TEST(ScaraDynamics, MassMatrixRateMinusTwiceCoriolisIsSkewSymmetric) {
  const ScaraParameters p = test::paper_parameters();
  test::StateSampler sampler(3);
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const JointVector qd = sampler.velocity();
    const JointMatrix n = mass_matrix_rate(p, q, qd) - 2.0 * coriolis_matrix(p, q, qd);
    EXPECT_LT((n + n.transpose()).cwiseAbs().maxCoeff(), 1e-6) << describe(q, qd) << "\n"
                                                                << n;
  }
}

TEST(ScaraDynamics, CoriolisMatchesChristoffelSymbolsOfFiniteDifferencedMassMatrix) {
  const ScaraParameters p = test::paper_parameters();
  test::StateSampler sampler(4);
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const JointVector qd = sampler.velocity();
    const auto gamma = christoffel_symbols(p, q);
    JointMatrix c_numeric = JointMatrix::Zero();  // C_ij = Σ_k Γ_ijk q̇_k
    for (int k = 0; k < kJointCount; ++k) c_numeric += gamma[k] * qd(k);
    JointVector coriolis_numeric = JointVector::Zero();  // Σ_jk Γ_ijk q̇_j q̇_k
    for (int k = 0; k < kJointCount; ++k) coriolis_numeric += gamma[k] * qd * qd(k);

    const JointMatrix c = coriolis_matrix(p, q, qd);
    // The torque C q̇ is factorisation-independent: this is the physical check.
    EXPECT_LT((c * qd - coriolis_numeric).cwiseAbs().maxCoeff(), kDifferenceTolerance)
        << describe(q, qd);
    // The header states C is the Christoffel factorisation itself.
    EXPECT_LT((c - c_numeric).cwiseAbs().maxCoeff(), kDifferenceTolerance) << describe(q, qd);
  }
}

// Independent Lagrangian: the bodies' positions written out directly (not from the model),
// differentiated numerically, and their kinetic and potential energies summed.
struct BodyEnergies {
  double kinetic = 0.0;
  double potential = 0.0;
};

BodyEnergies body_energies(const ScaraParameters& p, const JointVector& q,
                           const JointVector& qd) {
  const double a = p.link1_length;
  const double b = p.link2_length;
  // Centres of mass in the base frame; link 3 and 4 sit on the tool axis at height d1 − d3.
  const auto centres = [&](const JointVector& x) {
    std::array<Eigen::Vector3d, 4> c;
    c[0] = {0.5 * a * std::cos(x(0)), 0.5 * a * std::sin(x(0)), p.base_height};
    const Eigen::Vector3d elbow{a * std::cos(x(0)), a * std::sin(x(0)), p.base_height};
    c[1] = elbow + Eigen::Vector3d{0.5 * b * std::cos(x(0) + x(1)),
                                   0.5 * b * std::sin(x(0) + x(1)), 0.0};
    const Eigen::Vector3d axis = elbow + Eigen::Vector3d{b * std::cos(x(0) + x(1)),
                                                         b * std::sin(x(0) + x(1)), -x(2)};
    c[2] = axis;
    c[3] = axis;
    return c;
  };
  const std::array<double, 4> mass = {p.link1_mass, p.link2_mass, p.link3_mass, p.link4_mass};
  // Yaw rates and inertias about the vertical through each centre of mass.
  const std::array<double, 4> yaw_rate = {qd(0), qd(0) + qd(1), qd(0) + qd(1),
                                          qd(0) + qd(1) - qd(3)};
  const std::array<double, 4> inertia = {p.link1_mass * a * a / 12.0, p.link2_mass * b * b / 12.0,
                                         0.0, 0.5 * p.link4_mass * p.tool_radius * p.tool_radius};
  const auto ahead = centres(q + kDifferenceStep * qd);
  const auto behind = centres(q - kDifferenceStep * qd);
  const auto here = centres(q);
  BodyEnergies e;
  for (int body = 0; body < 4; ++body) {
    const Eigen::Vector3d v = (ahead[body] - behind[body]) / (2.0 * kDifferenceStep);
    e.kinetic += 0.5 * mass[body] * v.squaredNorm() +
                 0.5 * inertia[body] * yaw_rate[body] * yaw_rate[body];
    e.potential += mass[body] * p.gravity * here[body].z();
  }
  for (int j = 0; j < kJointCount; ++j) e.kinetic += 0.5 * p.drive_inertia(j) * qd(j) * qd(j);
  return e;
}

TEST(ScaraDynamics, KineticEnergyOfMassMatrixEqualsSumOverBodies) {
  test::StateSampler sampler(5);
  for (int i = 0; i < kRandomStates; ++i) {
    ScaraParameters p = test::paper_parameters();
    if (i % 2 == 1) p.drive_inertia = sampler.drive_inertia();
    const JointVector q = sampler.position();
    const JointVector qd = sampler.velocity();
    const double from_model = 0.5 * qd.dot(mass_matrix(p, q) * qd);
    const double from_bodies = body_energies(p, q, qd).kinetic;
    EXPECT_NEAR(from_model, from_bodies, 1e-8 * std::max(1.0, from_bodies)) << describe(q, qd);
  }
}

TEST(ScaraDynamics, GravityVectorIsTheGradientOfTheBodiesPotentialEnergy) {
  ScaraParameters p = test::paper_parameters();
  p.base_height = 0.4;
  test::StateSampler sampler(6);
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    JointVector gradient;
    for (int k = 0; k < kJointCount; ++k) {
      JointVector step = JointVector::Zero();
      step(k) = kDifferenceStep;
      gradient(k) = (body_energies(p, q + step, JointVector::Zero()).potential -
                     body_energies(p, q - step, JointVector::Zero()).potential) /
                    (2.0 * kDifferenceStep);
    }
    EXPECT_LT((gravity_vector(p) - gradient).cwiseAbs().maxCoeff(), 1e-7) << gradient.transpose();
    // mechanical_energy's potential agrees with the bodies' up to a constant.
    const double offset = mechanical_energy(p, q, JointVector::Zero()) -
                          body_energies(p, q, JointVector::Zero()).potential;
    const double reference_offset = mechanical_energy(p, JointVector::Zero(), JointVector::Zero()) -
                                    body_energies(p, JointVector::Zero(), JointVector::Zero()).potential;
    EXPECT_NEAR(offset, reference_offset, 1e-9);
  }
}

// Free dynamics M q̈ = −C q̇ − G (τ = 0, no friction) as a first-order system.
struct State {
  JointVector q;
  JointVector qd;
};

State derivative(const ScaraParameters& p, const State& s) {
  const JointVector rhs = -coriolis_matrix(p, s.q, s.qd) * s.qd - gravity_vector(p);
  return State{s.qd, mass_matrix(p, s.q).ldlt().solve(rhs)};
}

State rk4_step(const ScaraParameters& p, const State& s, double dt) {
  const auto advance = [](const State& base, const State& slope, double h) {
    return State{base.q + h * slope.q, base.qd + h * slope.qd};
  };
  const State k1 = derivative(p, s);
  const State k2 = derivative(p, advance(s, k1, 0.5 * dt));
  const State k3 = derivative(p, advance(s, k2, 0.5 * dt));
  const State k4 = derivative(p, advance(s, k3, dt));
  return State{s.q + dt / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q),
               s.qd + dt / 6.0 * (k1.qd + 2.0 * k2.qd + 2.0 * k3.qd + k4.qd)};
}

TEST(ScaraDynamics, FreeMotionWithoutTorqueOrFrictionConservesMechanicalEnergy) {
  constexpr double kDuration = 1.0;
  constexpr int kSteps = 10000;  // dt = 0.1 ms: RK4 error far below the tolerance
  constexpr double kDt = kDuration / kSteps;
  test::StateSampler sampler(8);
  double worst_overall = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    ScaraParameters p = test::paper_parameters();
    if (trial % 2 == 1) p.drive_inertia = sampler.drive_inertia();
    State s{sampler.position(), sampler.velocity()};
    const std::string context = describe(s.q, s.qd);
    const double initial = mechanical_energy(p, s.q, s.qd);
    // Relative to the magnitudes of the initial kinetic and potential energies, so that a
    // total energy near zero does not make the check impossible.
    const double kinetic = 0.5 * s.qd.dot(mass_matrix(p, s.q) * s.qd);
    const double scale = kinetic + std::abs(initial - kinetic);
    double worst = 0.0;
    double travelled_elbow = 0.0;
    for (int step = 0; step < kSteps; ++step) {
      const double elbow_before = s.q(1);
      s = rk4_step(p, s, kDt);
      travelled_elbow += std::abs(s.q(1) - elbow_before);
      worst = std::max(worst, std::abs(mechanical_energy(p, s.q, s.qd) - initial) / scale);
    }
    EXPECT_LT(worst, 1e-6) << context;
    // The run must actually exercise the configuration-dependent coupling.
    EXPECT_GT(travelled_elbow, 0.1) << context;
    worst_overall = std::max(worst_overall, worst);
  }
  RecordProperty("worst_relative_energy_drift", test::format_number(worst_overall));
}

}  // namespace
}  // namespace scara
