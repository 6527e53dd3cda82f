// scara_controller_bench: CPU cost of the pure cores (Google Benchmark). Not a test: no
// figure here is asserted; bench/run runs it with repetitions and writes docs/benchmarks.md.
//
//   BM_ModelTerms              M(q), C(q, q̇), G: the rigid-body model terms, a fixed reference kernel
//   BM_DscUpdate               DscController::update, default scenario
//   BM_FadscUpdate             FadscController::update, default scenario (x = q, 81 rules, 4 joints)
//   BM_FadscUpdateInputs/n     FADSC update with the first n of q1..q4, dq1..dq4 as inputs (3^n rules)
//   BM_FuzzyBasis/n            FuzzyBasis::evaluate alone, n inputs (3^n rules)
//   BM_PlantStep/<case>        ScaraPlant::step over one 1 ms period (scenario substeps, default 10)
//   BM_ClosedLoopPeriod/<ctl>  run_closed_loop over the scenario's 10 s; bench/run divides by `periods`
//
// Every benchmark also reports `allocs`, heap allocations per iteration inside the timed loop
// (global operator new is counted in allocation_counter.cpp), so an allocating real-time path shows in the numbers.

#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/support/allocation_counter.hpp"
#include "bench_fixtures.hpp"
#include "scara/controller/dsc_controller.hpp"
#include "scara/controller/fadsc_controller.hpp"
#include "scara/controller/fuzzy_basis.hpp"
#include "scara/inproc/closed_loop.hpp"
#include "scara/plant/plant.hpp"

namespace {

using scara::JointVector;
using scara::bench::recorded_samples;

// Allocations counted from construction to report(), reported per iteration.
class AllocationProbe {
 public:
  AllocationProbe() : start_(scara::test::allocation_count()) {}
  void report(benchmark::State& state) const {
    const long count = scara::test::allocation_count() - start_;
    state.counters["allocs"] = benchmark::Counter(static_cast<double>(count), benchmark::Counter::kAvgIterations);
  }

 private:
  long start_;
};

// One controller update per iteration over the recorded samples; reset() when the samples wrap
// (once per 1000 updates), so the filter and the weights see a continuous run.
void run_controller(benchmark::State& state, scara::TrackingController& controller) {
  const auto& samples = recorded_samples();
  controller.reset();
  std::size_t i = 0;
  AllocationProbe probe;
  for (auto _ : state) {
    const auto& s = samples[i];
    JointVector torque = controller.update(s.state.time_s, s.state, s.reference);
    benchmark::DoNotOptimize(torque);
    if (++i == samples.size()) {
      i = 0;
      controller.reset();
    }
  }
  probe.report(state);
}

void BM_ModelTerms(benchmark::State& state) {
  const auto& model = scara::bench::default_scenario().plant.model;
  const auto& samples = recorded_samples();
  std::size_t i = 0;
  AllocationProbe probe;
  for (auto _ : state) {
    const auto& s = samples[i];
    scara::JointMatrix m = scara::mass_matrix(model, s.state.position);
    scara::JointMatrix c = scara::coriolis_matrix(model, s.state.position, s.state.velocity);
    JointVector g = scara::gravity_vector(model);
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(c);
    benchmark::DoNotOptimize(g);
    if (++i == samples.size()) i = 0;
  }
  probe.report(state);
}
BENCHMARK(BM_ModelTerms);

void BM_DscUpdate(benchmark::State& state) {
  const auto& scenario = scara::bench::default_scenario();
  scara::DscController controller(scenario.controllers.dsc);
  controller.configure(scenario.control_period_s);
  run_controller(state, controller);
}
BENCHMARK(BM_DscUpdate);

void BM_FadscUpdate(benchmark::State& state) {
  const auto& scenario = scara::bench::default_scenario();
  scara::FadscController controller(scenario.controllers.fadsc);
  controller.configure(scenario.control_period_s);
  state.counters["rules"] = controller.rule_count();
  run_controller(state, controller);
}
BENCHMARK(BM_FadscUpdate);

void BM_FadscUpdateInputs(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  scara::FadscController controller(scara::bench::fadsc_with_inputs(n));
  controller.configure(scara::bench::default_scenario().control_period_s);
  state.counters["rules"] = controller.rule_count();
  run_controller(state, controller);
}
BENCHMARK(BM_FadscUpdateInputs)->DenseRange(2, 8);

void BM_FuzzyBasis(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  scara::FuzzyBasis basis(scara::bench::default_scenario().controllers.fadsc.sets, n);
  Eigen::VectorXd firing(basis.rule_count());
  const auto& samples = recorded_samples();
  std::vector<double> inputs(static_cast<std::size_t>(n));
  state.counters["rules"] = basis.rule_count();
  std::size_t i = 0;
  AllocationProbe probe;
  for (auto _ : state) {
    const auto& s = samples[i];
    for (int j = 0; j < n; ++j) {
      inputs[static_cast<std::size_t>(j)] = j < scara::kJointCount ? s.state.position(j)
                                                                   : s.state.velocity(j - scara::kJointCount);
    }
    basis.evaluate(inputs.data(), firing);
    benchmark::DoNotOptimize(firing.data());
    benchmark::ClobberMemory();
    if (++i == samples.size()) i = 0;
  }
  probe.report(state);
}
BENCHMARK(BM_FuzzyBasis)->DenseRange(2, 8);

// One ScaraPlant::step per iteration from a fixed state (reset() first: a copy of the state).
// `moving` counts the joints with q̇ ≠ 0 after the step, `fallbacks` the inner steps where the
// active-set solver fell back to Gauss–Seidel: the check that the case is what it says.
void run_plant_case(benchmark::State& state, const scara::bench::PlantCase& c) {
  const auto& scenario = scara::bench::default_scenario();
  scara::ScaraPlant plant(scenario.plant);
  state.counters["substeps"] = scenario.plant.substeps;
  AllocationProbe probe;
  for (auto _ : state) {
    plant.reset(c.state);
    plant.step(c.torque, scenario.control_period_s);
    benchmark::DoNotOptimize(plant.state());
  }
  probe.report(state);
  state.counters["moving"] = static_cast<double>((plant.state().velocity.array() != 0.0).count());
  state.counters["fallbacks"] = static_cast<double>(plant.fallback_steps());
}

void BM_PlantStep_sliding(benchmark::State& state) { run_plant_case(state, scara::bench::sliding_case()); }
BENCHMARK(BM_PlantStep_sliding)->Name("BM_PlantStep/sliding");

void BM_PlantStep_sticking(benchmark::State& state) { run_plant_case(state, scara::bench::sticking_case()); }
BENCHMARK(BM_PlantStep_sticking)->Name("BM_PlantStep/sticking");

// The recorded closed-loop samples: each step starts from a recorded state with its torque.
void BM_PlantStep_replay(benchmark::State& state) {
  const auto& scenario = scara::bench::default_scenario();
  const auto& samples = recorded_samples();
  scara::ScaraPlant plant(scenario.plant);
  state.counters["substeps"] = scenario.plant.substeps;
  std::size_t i = 0;
  AllocationProbe probe;
  for (auto _ : state) {
    const auto& s = samples[i];
    plant.reset(s.state);
    plant.step(s.torque, scenario.control_period_s);
    benchmark::DoNotOptimize(plant.state());
    if (++i == samples.size()) i = 0;
  }
  probe.report(state);
  state.counters["fallbacks"] = static_cast<double>(plant.fallback_steps());
}
BENCHMARK(BM_PlantStep_replay)->Name("BM_PlantStep/replay");

// The whole in-process loop (trajgen + controller + metrics + plant) over the scenario's
// duration; one iteration is `periods` periods. The baseline for the DDS loop.
void run_closed_loop_case(benchmark::State& state, const char* kind) {
  const auto& scenario = scara::bench::default_scenario();
  scara::ScaraPlant plant(scenario.plant);
  auto controller = scara::make_controller(kind, scenario);
  const scara::TrajectoryGenerator trajectory = scara::make_trajectory(1, scenario);
  const auto periods = scara::period_count(scenario.duration_s, scenario.control_period_s);
  bool diverged = false;
  AllocationProbe probe;
  for (auto _ : state) {
    const scara::LoopResult result = scara::run_closed_loop(plant, *controller, trajectory, scenario, periods);
    diverged = diverged || result.diverged;
    benchmark::DoNotOptimize(result);
  }
  probe.report(state);
  state.counters["periods"] = static_cast<double>(periods);
  state.counters["diverged"] = diverged ? 1.0 : 0.0;
}

void BM_ClosedLoopPeriod_dsc(benchmark::State& state) { run_closed_loop_case(state, "dsc"); }
BENCHMARK(BM_ClosedLoopPeriod_dsc)->Name("BM_ClosedLoopPeriod/dsc")->Unit(benchmark::kMillisecond);

void BM_ClosedLoopPeriod_fadsc(benchmark::State& state) { run_closed_loop_case(state, "fadsc"); }
BENCHMARK(BM_ClosedLoopPeriod_fadsc)->Name("BM_ClosedLoopPeriod/fadsc")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
