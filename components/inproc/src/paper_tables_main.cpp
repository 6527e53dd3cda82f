// scara_paper_tables: the paper's Tables 2 and 3, reproduced in-process.
//
// Runs DSC and FADSC on trajectories 1 and 2, with and without disturbance (friction and model
// uncertainty), for each scenario given, and prints markdown tables side by side with the
// paper's numbers and the FADSC/DSC ratios; under each, every registered control law (the
// computed-torque baseline too) on the same run. The ratios compare like with like whichever way the
// paper's IAE column is read (∫|e|dt or its time average differ by the same factor T_run).

#include <array>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "scara/controller/control_laws.hpp"
#include "scara/inproc/closed_loop.hpp"
#include "scara/scenario/factory.hpp"
#include "scara/scenario/scenario.hpp"

namespace {

struct PaperColumns {
  std::array<double, 4> dsc_mape, dsc_iae, fadsc_mape, fadsc_iae;
};

// Table 2 (trajectory 1) and Table 3 (trajectory 2) as printed.
const PaperColumns kPaperTable2{{0.105, 0.11, 0.08, 0.115}, {0.0286, 0.0306, 0.0129, 0.0299},
                                {0.0175, 0.0175, 0.0175, 0.0375}, {0.0024, 0.0024, 0.0011, 0.0032}};
const PaperColumns kPaperTable3{{0.04, 0.04, 0.0085, 0.04}, {0.0584, 0.0491, 0.0293, 0.0558},
                                {0.004, 0.005, 0.002, 0.005}, {0.0069, 0.0067, 0.0066, 0.0088}};

struct Outcome {
  scara::LoopResult result;
};

scara::LoopResult run(const scara::Scenario& scenario, const std::string& controller_kind, int trajectory) {
  scara::ScaraPlant plant(scenario.plant);
  auto controller = scara::make_controller(controller_kind, scenario);
  const auto reference = scara::make_trajectory(trajectory, scenario);
  return scara::run_closed_loop(plant, *controller, reference, scenario,
                                scara::period_count(scenario.duration_s, scenario.control_period_s));
}

std::string cell(const scara::LoopResult& r, double value, const char* format = "%.4f") {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return std::string(text) + (r.diverged ? "†" : "");
}

struct KnownRun {
  std::string_view law;
  const scara::LoopResult* result;
};

using LawRows = std::vector<std::pair<std::string_view, scara::LoopResult>>;
using Cell = std::string (*)(const scara::LoopResult&, int joint);

// One markdown table, a row per law: `first` and `second` per joint (columns "<name> <joint>").
void print_law_table(const LawRows& rows, const char* what, const char* first_name, const char* second_name,
                     Cell first, Cell second) {
  std::printf("\nEvery registered control law on this run (%s):\n\n| law |", what);
  for (int j = 1; j <= scara::kJointCount; ++j) std::printf(" %s %d |", first_name, j);
  for (int j = 1; j <= scara::kJointCount; ++j) std::printf(" %s %d |", second_name, j);
  std::printf("\n|---|");
  for (int j = 0; j < 2 * scara::kJointCount; ++j) std::printf("---|");
  std::printf("\n");
  for (const auto& [name, r] : rows) {
    std::printf("| %.*s |", static_cast<int>(name.size()), name.data());
    for (int j = 0; j < scara::kJointCount; ++j) std::printf(" %s |", first(r, j).c_str());
    for (int j = 0; j < scara::kJointCount; ++j) std::printf(" %s |", second(r, j).c_str());
    std::printf("\n");
  }
}

// Every registered control law (scara/controller/control_laws.hpp) on the same run, MAPE and
// IAE/T per joint: the paper's two and any baseline beside them (ctc). Runs already made for the
// paper's table are reused.
void print_every_law(const scara::Scenario& scenario, int trajectory, const std::vector<KnownRun>& known) {
  LawRows rows;
  for (const scara::ControlLaw& law : scara::control_laws()) {
    const KnownRun* done = nullptr;
    for (const KnownRun& k : known) {
      if (k.law == law.name) done = &k;
    }
    rows.emplace_back(law.name, done != nullptr ? *done->result : run(scenario, std::string(law.name), trajectory));
  }
  print_law_table(rows, "MAPE / IAE/T per joint; † diverged", "MAPE", "IAE/T",
                  [](const scara::LoopResult& r, int j) { return cell(r, r.metrics.mape()(j)); },
                  [](const scara::LoopResult& r, int j) { return cell(r, r.metrics.iae_mean()(j)); });
  // What the tracking costs the drives (the paper scores tracking only): RMS torque and the
  // torque's total variation per second, which is how much the command chatters.
  print_law_table(rows,
                  "control effort: RMS torque / total variation of the torque per second; N·m and N·m/s, N and N/s "
                  "for joint 3; † diverged",
                  "τ RMS", "TV/s", [](const scara::LoopResult& r, int j) { return cell(r, r.effort.rms()(j), "%.2f"); },
                  [](const scara::LoopResult& r, int j) { return cell(r, r.effort.total_variation_per_s()(j), "%.0f"); });
}

void print_table(const scara::Scenario& scenario, int trajectory, bool disturbance) {
  const PaperColumns& paper = trajectory == 1 ? kPaperTable2 : kPaperTable3;
  const scara::LoopResult dsc = run(scenario, "dsc", trajectory);
  const scara::LoopResult fadsc = run(scenario, "fadsc", trajectory);
  std::printf("\n### Table %d: trajectory %d (%s), scenario `%s`, disturbance %s\n\n", trajectory + 1, trajectory,
              trajectory == 1 ? "mixed sine" : "triangle", scenario.name.c_str(), disturbance ? "on" : "off");
  if (dsc.diverged) std::printf("DSC diverged at t = %.3f s (†: metrics up to then).\n\n", dsc.diverged_at_s);
  if (fadsc.diverged) std::printf("FADSC diverged at t = %.3f s (†: metrics up to then).\n\n", fadsc.diverged_at_s);
  std::printf("| joint | DSC MAPE | DSC IAE | DSC IAE/T | paper DSC MAPE | paper DSC IAE | FADSC MAPE | FADSC IAE | "
              "FADSC IAE/T | paper FADSC MAPE | paper FADSC IAE | MAPE ratio F/D | paper | IAE ratio F/D | paper |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const scara::JointVector dsc_mean = dsc.metrics.iae_mean();
  const scara::JointVector fadsc_mean = fadsc.metrics.iae_mean();
  for (int j = 0; j < scara::kJointCount; ++j) {
    const double mape_ratio = fadsc.metrics.mape()(j) / dsc.metrics.mape()(j);
    const double iae_ratio = fadsc.metrics.iae()(j) / dsc.metrics.iae()(j);
    std::printf("| %d | %s | %s | %s | %.4f | %.4f | %s | %s | %s | %.4f | %.4f | %.3f | %.3f | %.3f | %.3f |\n", j + 1,
                cell(dsc, dsc.metrics.mape()(j)).c_str(), cell(dsc, dsc.metrics.iae()(j)).c_str(),
                cell(dsc, dsc_mean(j)).c_str(), paper.dsc_mape[j], paper.dsc_iae[j],
                cell(fadsc, fadsc.metrics.mape()(j)).c_str(), cell(fadsc, fadsc.metrics.iae()(j)).c_str(),
                cell(fadsc, fadsc_mean(j)).c_str(), paper.fadsc_mape[j], paper.fadsc_iae[j], mape_ratio,
                paper.fadsc_mape[j] / paper.dsc_mape[j], iae_ratio, paper.fadsc_iae[j] / paper.dsc_iae[j]);
  }
  print_every_law(scenario, trajectory, {{"dsc", &dsc}, {"fadsc", &fadsc}});
}

// The paper's numbers alone, as JSON (deploy/studies reads them from here, the one place they live):
// {"1": {"dsc": {"mape": [...], "iae": [...]}, "fadsc": {...}}, "2": {...}}.
void print_paper_json() {
  const auto joints = [](const std::array<double, 4>& v) {
    return fmt::format("[{}, {}, {}, {}]", v[0], v[1], v[2], v[3]);
  };
  const auto table = [&](const PaperColumns& t) {
    return fmt::format(R"({{"dsc": {{"mape": {}, "iae": {}}}, "fadsc": {{"mape": {}, "iae": {}}}}})", joints(t.dsc_mape),
                       joints(t.dsc_iae), joints(t.fadsc_mape), joints(t.fadsc_iae));
  };
  std::printf("{\"1\": %s, \"2\": %s}\n", table(kPaperTable2).c_str(), table(kPaperTable3).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    scara::load_law_plugins(scara::law_plugin_arguments(argc, argv));  // a plugin law gets its rows too
  } catch (const std::exception& error) {
    std::fprintf(stderr, "scara_paper_tables: %s\n", error.what());
    return 2;
  }
  CLI::App app{"The paper's Tables 2 and 3, reproduced with the in-process loop"};
  std::vector<std::string> law_plugins;
  app.add_option("--law-plugin", law_plugins,
                 "a control-law plugin (.so) to load, repeatable: its law gets a row in every law table "
                 "(docs/control-laws.md)");
  std::vector<std::string> scenarios{"default", "paper"};
  std::string scenario_dir = "deploy/scenarios";
  app.add_option("--scenario", scenarios, "scenario names or paths (repeatable)");
  app.add_option("--scenario-dir", scenario_dir, "folder of scenario files");
  bool paper_json = false;
  app.add_flag("--paper-json", paper_json, "print the paper's Tables 2 and 3 (keyed by trajectory) as JSON and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help prints its text and is 0; any refused command line is bad input, 2 (docs/exit-codes.md).
    return app.exit(error) == 0 ? 0 : 2;
  }
  if (paper_json) {
    print_paper_json();
    return 0;
  }
  try {
    std::printf("# The paper's Tables 2 and 3, reproduced\n\n");
    std::printf("Generated by `deploy/tables`. MAPE = max|e|, IAE = ∫|e|dt over the run, IAE/T = IAE / run length;\n"
                "the paper's IAE column is printed as given (docs/metrics.md discusses how to read it). Ratios are\n"
                "FADSC / DSC; below 1 means FADSC tracks better.\n");
    for (const std::string& name : scenarios) {
      const scara::Scenario loaded = scara::load_scenario_file(scara::resolve_scenario_path(name, scenario_dir));
      std::printf("\n## Scenario `%s`: %s\n", loaded.name.c_str(), loaded.description.c_str());
      for (const bool disturbance : {true, false}) {
        scara::Scenario scenario = loaded;
        if (!disturbance) scara::disable_disturbance(scenario);
        for (const int trajectory : {1, 2}) print_table(scenario, trajectory, disturbance);
      }
    }
    return 0;
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return 2;
  }
}
