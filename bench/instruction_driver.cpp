// scara_bench_instructions WHAT COUNT: runs COUNT repetitions of one real-time operation on the
// same recorded samples as scara_controller_bench, for `valgrind --tool=callgrind`. bench/run
// runs it twice (COUNT = a and b) and reports (Ir(b) − Ir(a)) / (b − a) instructions per
// operation, which cancels the start-up (scenario loading, the recording run) exactly.
//
//   WHAT: dsc | fadsc (default scenario, 81 rules) | fadsc:N (N = 1..8 inputs q1..q4, dq1..dq4)
//         | plant (ScaraPlant::step from the recorded states) | loop:dsc | loop:fadsc (one
//         in-process period; COUNT periods of run_closed_loop, trajectory 1)

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "bench_fixtures.hpp"
#include "scara/controller/fadsc_controller.hpp"
#include "scara/inproc/closed_loop.hpp"
#include "scara/plant/plant.hpp"
#include "scara/scenario/factory.hpp"

namespace {

// Keeps the result observable so the loop is not optimised away.
volatile double g_sink = 0.0;

int usage() {
  std::fprintf(stderr, "usage: scara_bench_instructions dsc|fadsc|fadsc:N|plant|loop:dsc|loop:fadsc COUNT\n");
  return 2;
}

void run_controller(scara::TrackingController& controller, long count) {
  const auto& samples = scara::bench::recorded_samples();
  controller.reset();
  std::size_t i = 0;
  double sum = 0.0;
  for (long k = 0; k < count; ++k) {
    const auto& s = samples[i];
    sum += controller.update(s.state.time_s, s.state, s.reference)(0);
    if (++i == samples.size()) {
      i = 0;
      controller.reset();
    }
  }
  g_sink = sum;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return usage();
  const std::string what = argv[1];
  const long count = std::strtol(argv[2], nullptr, 10);
  if (count < 0) return usage();
  const auto& scenario = scara::bench::default_scenario();
  (void)scara::bench::recorded_samples();  // start-up work, the same for every COUNT

  if (what == "dsc" || what == "fadsc") {
    auto controller = scara::make_controller(what, scenario);
    run_controller(*controller, count);
  } else if (what.rfind("fadsc:", 0) == 0) {
    scara::FadscController controller(scara::bench::fadsc_with_inputs(std::atoi(what.c_str() + 6)));
    controller.configure(scenario.control_period_s);
    run_controller(controller, count);
  } else if (what == "plant") {
    const auto& samples = scara::bench::recorded_samples();
    scara::ScaraPlant plant(scenario.plant);
    std::size_t i = 0;
    double sum = 0.0;
    for (long k = 0; k < count; ++k) {
      plant.reset(samples[i].state);
      plant.step(samples[i].torque, scenario.control_period_s);
      sum += plant.state().position(0);
      if (++i == samples.size()) i = 0;
    }
    g_sink = sum;
  } else if (what == "loop:dsc" || what == "loop:fadsc") {
    scara::ScaraPlant plant(scenario.plant);
    auto controller = scara::make_controller(what.substr(5), scenario);
    const scara::TrajectoryGenerator trajectory = scara::make_trajectory(1, scenario);
    const scara::LoopResult result = scara::run_closed_loop(plant, *controller, trajectory, scenario, count);
    g_sink = result.metrics.mape()(0);
    if (result.diverged) {
      std::fprintf(stderr, "the loop diverged\n");
      return 1;
    }
  } else {
    return usage();
  }
  return 0;
}
