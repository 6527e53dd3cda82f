#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "scara/controller/control_laws.hpp"
#include "scara/controller/ctc_controller.hpp"
#include "scara/controller/dsc_controller.hpp"
#include "scara/controller/fadsc_controller.hpp"
#include "scara/controller/fuzzy_basis.hpp"
#include "test_support.hpp"

#include "../support/allocation_counter.hpp"

namespace scara {
namespace {

constexpr double kPeriod = 0.001;

JointState some_state() {
  JointState s;
  s.position << 0.1, -0.2, 0.05, 0.3;
  s.velocity << 0.5, 0.2, -0.1, 1.0;
  return s;
}

JointReference some_reference() {
  JointReference r;
  r.position << 0.12, -0.15, 0.04, 0.2;
  r.velocity << 0.4, 0.3, 0.0, 0.8;
  return r;
}

TEST(Dsc, FirstUpdateIsEquation23WithTheFilterInitialisedToItsInput) {
  const DscParameters parameters{1.0, 50.0, 0.01, ScaraParameters{}};
  DscController dsc(parameters);
  dsc.configure(kPeriod);
  const JointState state = some_state();
  const JointReference reference = some_reference();
  const JointVector torque = dsc.update(0.0, state, reference);
  // α1(0) = x̄2(0) ⇒ ξ = 0, α̇1 = 0: τ = −c2 (q̇ − x̄2) − S1 + G + C x̄2.
  const JointVector s1 = state.position - reference.position;
  const JointVector x2_bar = -s1 + reference.velocity;
  const ScaraParameters& m = parameters.nominal_model;
  const JointVector expected = -50.0 * (state.velocity - x2_bar) - s1 + gravity_vector(m) +
                               coriolis_matrix(m, state.position, state.velocity) * x2_bar;
  EXPECT_LT((torque - expected).norm(), 1e-12);
}

TEST(Dsc, TracksBothTrajectoriesWithTheExactModelAndNoDisturbance) {
  Scenario scenario = test::shipped_scenario("default");
  disable_disturbance(scenario);
  for (int trajectory : {1, 2}) {
    // Over the last 5 s of a 10 s run, the error is far below the signal (0.5 rad).
    ScaraPlant plant(scenario.plant);
    auto controller = make_controller("dsc", scenario);
    const TrajectoryGenerator reference = make_trajectory(trajectory, scenario);
    TrackingMetrics late;
    run_closed_loop(plant, *controller, reference, scenario, 10000, [&](const LoopSample& s) {
      if (s.time_s >= 5.0) late.add(s.state->position - s.reference->position, scenario.control_period_s);
    });
    EXPECT_LT(late.mape().maxCoeff(), 0.02) << "trajectory " << trajectory;
  }
}

TEST(Dsc, RejectsParametersOutsideThePapersConditions) {
  DscParameters p;
  p.filter_time_constant = 2.0 / 3.0;
  EXPECT_THROW(DscController{p}, std::invalid_argument);
  p = DscParameters{};
  p.second_surface_gain = -1.0;
  EXPECT_THROW(DscController{p}, std::invalid_argument);
  DscController ok{DscParameters{}};
  EXPECT_THROW(ok.configure(0.0), std::invalid_argument);
  EXPECT_THROW(ok.configure(-0.001), std::invalid_argument);
}

TEST(Ctc, OnTheReferenceTheTorqueIsTheInverseDynamicsOfTheDesiredMotion) {
  // e = ė = 0 ⇒ v = q̈_d and τ = M(q) q̈_d + C(q, q̇) q̇ + G: the model's inverse dynamics.
  CtcController ctc(CtcParameters{});
  ctc.configure(kPeriod);
  JointReference reference = some_reference();
  reference.acceleration << 1.0, -2.0, 0.5, 3.0;
  JointState state;
  state.position = reference.position;
  state.velocity = reference.velocity;
  const ScaraParameters model{};
  const JointVector expected = mass_matrix(model, state.position) * reference.acceleration +
                               coriolis_matrix(model, state.position, state.velocity) * state.velocity +
                               gravity_vector(model);
  EXPECT_LT((ctc.update(0.0, state, reference) - expected).norm(), 1e-9 * expected.norm());
}

TEST(Ctc, WithTheExactModelTheErrorDecaysAsTheCriticallyDampedSecondOrderLoop) {
  // Against the analytic solution of ë + 2ω ė + ω² e = 0 from e(0) = e0, ė(0) = 0:
  // e(t) = e0 (1 + ω t) e^{−ω t}. The plant holds each torque over 1 ms (zero-order hold) while
  // the analytic loop is continuous, so they agree to a few per cent of e0 at ω T = 0.05.
  Scenario scenario = test::shipped_scenario("default");
  disable_disturbance(scenario);
  const double omega = 50.0;
  scenario.controllers.ctc.proportional_gain = JointVector::Constant(omega * omega);
  scenario.controllers.ctc.derivative_gain = JointVector::Constant(2.0 * omega);
  auto controller = make_controller("ctc", scenario);
  ScaraPlant plant(scenario.plant);
  JointState start;
  start.position << 0.05, -0.04, 0.02, 0.06;  // the reference is q_d = 0: e = −q
  plant.reset(start);
  const JointReference still{};
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double t = k * kPeriod;
    const JointVector analytic = start.position * (1.0 + omega * t) * std::exp(-omega * t);
    worst = std::max(worst, (plant.state().position - analytic).cwiseAbs().maxCoeff());
    plant.step(controller->update(t, plant.state(), still), kPeriod);
  }
  EXPECT_LT(worst, 0.03 * start.position.cwiseAbs().maxCoeff());
  EXPECT_LT(plant.state().position.cwiseAbs().maxCoeff(), 0.01 * start.position.cwiseAbs().maxCoeff())
      << "after 0.2 s = 10/omega the error is below 1 % of e0 (analytic: 0.05 %)";
}

TEST(Ctc, RejectsGainsTheSampledLoopCannotHold) {
  CtcParameters p;
  p.proportional_gain(2) = 0.0;
  EXPECT_THROW(CtcController{p}, std::invalid_argument);
  p = CtcParameters{};
  p.derivative_gain(0) = std::nan("");
  EXPECT_THROW(CtcController{p}, std::invalid_argument);
  p = CtcParameters{};
  p.derivative_gain(3) = 2000.0;  // K_d T = 2 at T = 1 ms
  CtcController at_limit{p};
  EXPECT_THROW(at_limit.configure(kPeriod), std::invalid_argument);
  EXPECT_NO_THROW(at_limit.configure(kPeriod / 2.0));
}

TEST(ControlLaws, EveryRegisteredLawHasOneNameAndOneWireCodeAndIsBuiltFromTheScenario) {
  const Scenario scenario = test::shipped_scenario("default");
  std::set<std::string> names;
  std::set<std::int32_t> codes;
  for (const ControlLaw& law : control_laws()) {
    EXPECT_TRUE(names.emplace(law.name).second) << law.name;
    EXPECT_TRUE(codes.emplace(law.wire_kind).second) << law.name;
    EXPECT_GT(law.wire_kind, 0) << "0 means unknown on the wire";
    EXPECT_EQ(find_control_law(law.name), &law);
    EXPECT_EQ(find_control_law(law.wire_kind), &law);
    const auto controller = make_controller(std::string(law.name), scenario);
    EXPECT_EQ(controller->kind(), law.name);
  }
  EXPECT_EQ(names, (std::set<std::string>{"dsc", "fadsc", "ctc"}));
  EXPECT_EQ(find_control_law("pid"), nullptr);
  try {
    (void)make_controller("pid", scenario);
    ADD_FAILURE() << "an unknown law was built";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'pid' is unknown (known: dsc, fadsc, ctc)"), std::string::npos)
        << error.what();
  }
}

TEST(FuzzyBasis, IsANonNegativePartitionOfUnityWithThreeToTheNRules) {
  FuzzyBasis basis(FuzzySetParameters{}, 4);
  ASSERT_EQ(basis.rule_count(), 81);
  Eigen::VectorXd gamma(81);
  for (const double x : {-3.0, -1.0, 0.0, 0.4, 2.0}) {
    const double inputs[4] = {x, 0.5 * x, -x, 0.1};
    basis.evaluate(inputs, gamma);
    EXPECT_NEAR(gamma.sum(), 1.0, 1e-14);
    EXPECT_GE(gamma.minCoeff(), 0.0);
  }
}

TEST(FuzzyBasis, EqualsTheCentreAverageFormulaOfEquation30) {
  const FuzzySetParameters sets;
  FuzzyBasis basis(sets, 2);
  Eigen::VectorXd gamma(9);
  const double inputs[2] = {0.3, -0.9};
  basis.evaluate(inputs, gamma);
  const auto mu = [&](int l, double x) { return std::exp(-0.5 * std::pow((x - sets.centres[l]) / sets.width, 2)); };
  double total = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) total += mu(a, inputs[0]) * mu(b, inputs[1]);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(gamma(3 * a + b), mu(a, inputs[0]) * mu(b, inputs[1]) / total, 1e-15);
}

TEST(FuzzyBasis, StaysFiniteFarOutsideTheSets) {
  FuzzyBasis basis(FuzzySetParameters{}, 3);
  Eigen::VectorXd gamma(27);
  const double inputs[3] = {1e3, -1e4, 50.0};
  basis.evaluate(inputs, gamma);
  EXPECT_TRUE(gamma.allFinite());
  EXPECT_NEAR(gamma.sum(), 1.0, 1e-12);
}

TEST(Fadsc, AdaptiveLawMovesTheWeightsByEquation36) {
  FadscParameters p;
  p.adaptation_gain = 3e4;
  p.leakage = 0.1;
  FadscController fadsc(p);
  fadsc.configure(kPeriod);
  SurfaceFilter filter;  // the same surface signals, computed alongside
  filter.configure(p.first_surface_gain, p.filter_time_constant, kPeriod);
  FuzzyBasis basis(p.sets, 4);
  Eigen::VectorXd gamma(81);
  JointState state = some_state();
  const JointReference reference = some_reference();
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(81, 4);
  for (int k = 0; k < 3; ++k) {
    state.position(0) += 0.01;
    const JointVector torque = fadsc.update(k * kPeriod, state, reference);
    const SurfaceSignals s = filter.evaluate_and_advance(state, reference);
    basis.evaluate(state.position.data(), gamma);
    JointVector fuzzy;
    for (int j = 0; j < 4; ++j) fuzzy(j) = gamma.dot(expected.col(j));
    const JointVector expected_torque = -p.second_surface_gain * s.second_surface - s.first_surface - s.filter_error - fuzzy;
    EXPECT_LT((torque - expected_torque).norm(), 1e-9) << "period " << k;  // eq. 33
    for (int j = 0; j < 4; ++j) {
      expected.col(j) = (1.0 - 2.0 * p.leakage * kPeriod) * expected.col(j) + kPeriod * p.adaptation_gain * s.second_surface(j) * gamma;
    }
    EXPECT_LT((fadsc.weights() - expected).norm(), 1e-9) << "period " << k;
  }
  EXPECT_GT(fadsc.adaptive_weight_norm(), 0.0);
  fadsc.reset();
  EXPECT_EQ(fadsc.adaptive_weight_norm(), 0.0);
}

TEST(Fadsc, UpdateAllocatesNothing) {
  for (const std::string& kind : control_law_names()) {
    const Scenario scenario = test::shipped_scenario("default");
    auto controller = make_controller(kind, scenario);
    const JointState state = some_state();
    const JointReference reference = some_reference();
    controller->update(0.0, state, reference);  // first call initialises the filter
    const long before = scara::test::allocation_count();
    JointVector sum = JointVector::Zero();
    for (int k = 1; k < 1000; ++k) sum += controller->update(k * kPeriod, state, reference);
    EXPECT_EQ(scara::test::allocation_count() - before, 0) << kind;
    EXPECT_TRUE(sum.allFinite());
  }
}

TEST(Fadsc, ParsesAndNamesItsFuzzyInputs) {
  const auto velocity = parse_fuzzy_input("dq3");
  ASSERT_TRUE(velocity.has_value());
  EXPECT_EQ(velocity->signal, FuzzyInput::Signal::kVelocity);
  EXPECT_EQ(velocity->joint, 2);
  EXPECT_EQ(fuzzy_input_name(*parse_fuzzy_input("dqd1")), "dqd1");
  EXPECT_EQ(fuzzy_input_name(*parse_fuzzy_input("e4")), "e4");
  EXPECT_FALSE(parse_fuzzy_input("q5").has_value());
  EXPECT_FALSE(parse_fuzzy_input("x1").has_value());
}

TEST(Fadsc, RejectsParametersOutsideThePapersConditions) {
  FadscParameters p;
  p.filter_time_constant = 0.7;
  EXPECT_THROW(FadscController{p}, std::invalid_argument);
  p = FadscParameters{};
  p.adaptation_gain = 0.0;
  EXPECT_THROW(FadscController{p}, std::invalid_argument);
  p = FadscParameters{};
  p.leakage = -1.0;
  EXPECT_THROW(FadscController{p}, std::invalid_argument);
  FadscController ok{FadscParameters{}};
  EXPECT_THROW(ok.configure(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace scara
