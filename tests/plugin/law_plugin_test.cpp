// Control-law plugins (docs/control-laws.md): a law built as a MODULE library is listed, configured,
// run, swapped and failed over like DSC and FADSC, in-process, in lockstep (equal to the last bit)
// and in realtime (bumpless, beside stress-ng too); a broken or misbehaving plugin is refused by
// name before the run or counted during it while the loop goes on. Domains 163, 164, 168, 188 and 190..196.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bumpless_checks.hpp"
#include "process.hpp"

namespace scara::test {
namespace {

const std::string kPlugins = SCARA_PLUGIN_DIR;
const std::string kPdGravity = kPlugins + "/libpd_gravity.so";
const std::string kMisbehaving = kPlugins + "/libmisbehaving.so";
const std::string kInproc = kBuild + "/components/inproc/scara_inproc";

// Runs argv to completion (60 s at most) with its output in `log`; returns the exit code.
int run_to_end(const std::vector<std::string>& argv, const std::string& log) {
  Child child(argv, log);
  return child.wait(60);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Every test starts from no plugin in the environment; those that want one say so.
class LawPlugin : public ::testing::Test {
 protected:
  void SetUp() override { ::unsetenv("SCARA_LAW_PLUGINS"); }
};

TEST_F(LawPlugin, ThePluginLawIsListedWhereverTheRegistryIs) {
  const std::string dir = fresh_dir("plugin/listed");
  ASSERT_EQ(run_to_end({kInproc, "--law-plugin", kPdGravity, "--list-control-laws"}, dir + "/flag.log"), 0);
  const std::string listed = read_file(dir + "/flag.log");
  EXPECT_TRUE(contains(listed, "ctc\t") && contains(listed, "\npd_gravity\tPD plus gravity compensation")) << listed;
  EXPECT_LT(listed.find("ctc\t"), listed.find("pd_gravity\t")) << "built-in laws first, in registry order";
  // The environment variable a launcher hands to its children loads the same.
  ::setenv("SCARA_LAW_PLUGINS", kPdGravity.c_str(), 1);
  ASSERT_EQ(run_to_end({kInproc, "--list-control-laws"}, dir + "/env.log"), 0);
  EXPECT_EQ(read_file(dir + "/env.log"), listed);
  ::unsetenv("SCARA_LAW_PLUGINS");
  ASSERT_EQ(run_to_end({"python3", kSource + "/deploy/launch", "--build-dir", kBuild, "--law-plugin", kPdGravity,
                        "--help"}, dir + "/launch-help.log"), 0);
  EXPECT_TRUE(contains(read_file(dir + "/launch-help.log"), "pd_gravity")) << read_file(dir + "/launch-help.log");
  ASSERT_EQ(run_to_end({kInproc, "--list-control-laws"}, dir + "/none.log"), 0);
  EXPECT_FALSE(contains(read_file(dir + "/none.log"), "pd_gravity")) << "nothing loaded unless asked for";
#if SCARA_WITH_DDS
  ASSERT_EQ(run_to_end({kBuild + "/components/nodes/controller/scara_controller", "--law-plugin", kPdGravity, "--help"},
                       dir + "/controller-help.log"), 0);
  EXPECT_TRUE(contains(read_file(dir + "/controller-help.log"), "dsc | fadsc | ctc | pd_gravity"))
      << read_file(dir + "/controller-help.log");
#endif
}

TEST_F(LawPlugin, EachBrokenPluginIsRefusedByNameBeforeAnythingRuns) {
  const std::string dir = fresh_dir("plugin/broken");
  const std::string copy = dir + "/libsame_name.so";
  std::filesystem::copy_file(kPdGravity, copy);
  struct Case {
    std::vector<std::string> plugins;
    std::string expected;
  };
  const std::vector<Case> cases{
      {{dir + "/missing.so"}, "does not exist or cannot be read"},
      {{kPlugins + "/libno_entry_point_law.so"}, "has no entry point scara_control_law_plugin"},
      {{kPlugins + "/libwrong_version_law.so"}, "was built for law-plugin interface version 42; this build loads version 1"},
      {{kPdGravity, copy}, "its law name 'pd_gravity' is already registered by " + kPdGravity},
  };
  int n = 0;
  for (const Case& c : cases) {
    std::vector<std::string> argv{kInproc, "--controller", "fadsc", "--duration", "1", "--out", dir + "/run"};
    for (const std::string& plugin : c.plugins) argv.insert(argv.end(), {"--law-plugin", plugin});
    const std::string log = dir + "/case-" + std::to_string(n++) + ".log";
    EXPECT_EQ(run_to_end(argv, log), 2) << read_file(log);
    EXPECT_TRUE(contains(read_file(log), "law plugin " + c.plugins.back() + ": " + c.expected)) << read_file(log);
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/run")) << "nothing ran, nothing was written";
  // The launcher refuses the same way before it starts a process.
  const std::string log = dir + "/launch.log";
  EXPECT_EQ(run_to_end({"python3", kSource + "/deploy/launch", "--build-dir", kBuild, "--law-plugin",
                        kPlugins + "/libwrong_version_law.so", "--clock", "lockstep", "--out", dir + "/launch"}, log), 2);
  EXPECT_TRUE(contains(read_file(log), "deploy/launch: law plugin " + kPlugins + "/libwrong_version_law.so: was built"))
      << read_file(log);
  EXPECT_FALSE(std::filesystem::exists(dir + "/launch/pids.json")) << "no process was started";
#if SCARA_WITH_DDS
  // A node started by hand refuses it too, naming itself (the node skeleton).
  const std::string node_log = dir + "/controller.log";
  EXPECT_EQ(run_to_end({kBuild + "/components/nodes/controller/scara_controller", "--law-plugin",
                        kPlugins + "/libno_entry_point_law.so", "--kind", "fadsc"}, node_log), 2);
  EXPECT_TRUE(contains(read_file(node_log), "scara_controller: law plugin")) << read_file(node_log);
#endif
}

TEST_F(LawPlugin, ItsScenarioSectionIsValidatedByTheLawNamingKeyAndRule) {
  const std::string dir = fresh_dir("plugin/parameters");
  struct Case {
    std::string set;
    std::string expected;
  };
  const std::vector<Case> cases{
      {"controllers.pd_gravity.kp=[1, 2]", "controllers.pd_gravity.kp: must be a list of 4 numbers (one per joint), not 2"},
      {"controllers.pd_gravity.kd=[1, 2, -3, 4]", "controllers.pd_gravity.kd: joint 3 must be finite and > 0"},
      {"controllers.pd_gravity.gain=3", "controllers.pd_gravity.gain: is not a parameter of this law (known: kp, kd"},
      {"controllers.pd_gravity.kp=fast", "key 'controllers.pd_gravity.kp': must be a number, got 'fast'"},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string log = dir + "/check-" + std::to_string(n++) + ".log";
    EXPECT_EQ(run_to_end({kInproc, "--scenario-dir", kSource + "/deploy/scenarios", "--law-plugin", kPdGravity,
                          "--controller", "pd_gravity", "--set", c.set, "--check"}, log), 2) << read_file(log);
    EXPECT_TRUE(contains(read_file(log), c.expected)) << c.set << "\n" << read_file(log);
  }
  // A scenario file that carries the section: its values are the law's (not the defaults).
  std::string scenario = read_file(kSource + "/deploy/scenarios/default.yaml");
  const auto at = scenario.find("\ncontrollers:\n");
  ASSERT_NE(at, std::string::npos);
  scenario.insert(at + 14, "  pd_gravity:\n    kp: [1000.0, 250.0, 3000.0, 2000.0]\n    kd: [50.0, 10.0, 200.0, 1.5]\n");
  write_file(dir + "/with_section.yaml", scenario);
  ASSERT_EQ(run_to_end(inproc(dir + "/section", "2", {"--law-plugin", kPdGravity, "--scenario", dir + "/with_section.yaml",
                                                       "--controller", "pd_gravity"}), dir + "/section.log"), 0)
      << read_file(dir + "/section.log");
  ASSERT_EQ(run_to_end(inproc(dir + "/set", "2", {"--law-plugin", kPdGravity, "--controller", "pd_gravity", "--set",
                                                   "controllers.pd_gravity.kp=[1000.0, 250.0, 3000.0, 2000.0]", "--set",
                                                   "controllers.pd_gravity.kd=[50.0, 10.0, 200.0, 1.5]"}),
                       dir + "/set.log"), 0) << read_file(dir + "/set.log");
  ASSERT_EQ(run_to_end(inproc(dir + "/defaults", "2", {"--law-plugin", kPdGravity, "--controller", "pd_gravity"}),
                       dir + "/defaults.log"), 0) << read_file(dir + "/defaults.log");
  const nlohmann::json section = read_json(dir + "/section/report.json");
  EXPECT_EQ(section["joints"], read_json(dir + "/set/report.json")["joints"]) << "the file's section and --set agree";
  EXPECT_NE(section["joints"], read_json(dir + "/defaults/report.json")["joints"]) << "the section is used";
}

TEST_F(LawPlugin, ALawThatThrowsInConfigureIsRefusedBeforeTheRun) {
  const std::string dir = fresh_dir("plugin/throws");
  const std::string log = dir + "/inproc.log";
  EXPECT_EQ(run_to_end(inproc(dir + "/run", "1", {"--law-plugin", kMisbehaving, "--controller", "misbehaving", "--set",
                                                   "controllers.misbehaving.throw_in_configure=1"}), log), 2);
  EXPECT_TRUE(contains(read_file(log), "control law 'misbehaving' (plugin " + kMisbehaving +
                                           "): configure failed: misbehaving: configure throws as its scenario asked"))
      << read_file(log);
  EXPECT_FALSE(std::filesystem::exists(dir + "/run/report.json"));
#if SCARA_WITH_DDS
  // The launcher's preflight (scara_inproc --check) configures every law of the run first.
  const std::string launch_log = dir + "/launch.log";
  EXPECT_EQ(run_to_end(launch(dir + "/launch", 188, "lockstep", "1", {"--law-plugin", kMisbehaving, "--standby",
                                                                      "misbehaving", "--set",
                                                                      "controllers.misbehaving.throw_in_configure=1"}),
                       launch_log), 2) << read_file(launch_log);
  EXPECT_TRUE(contains(read_file(launch_log), "configure failed")) << read_file(launch_log);
  EXPECT_FALSE(std::filesystem::exists(dir + "/launch/pids.json")) << "no process was started";
#endif
}

// In-process, exact: from t = 1 s every answer of the active plugin is rejected and counted, the
// FADSC standby serves from the first rejected period and takes over after F = 5 of them.
TEST_F(LawPlugin, NonFiniteAndAbsurdAnswersAreCountedRejectionsAndTheStandbyTakesOver) {
  const std::string dir = fresh_dir("plugin/rejected");
  for (const std::string& fault : {std::string("nan_from_s"), std::string("absurd_from_s")}) {
    const std::string log = dir + "/" + fault + ".log";
    ASSERT_EQ(run_to_end(inproc(dir + "/" + fault, "3", {"--law-plugin", kMisbehaving, "--controller", "misbehaving",
                                                         "--standby", "fadsc", "--set",
                                                         "controllers.misbehaving." + fault + "=1"}), log), 0)
        << read_file(log);
    const nlohmann::json r = read_json(dir + "/" + fault + "/report.json");
    EXPECT_EQ(r["periods"], 3000);
    EXPECT_EQ(r["safe_stop"], false);
    EXPECT_EQ(r["rejected_commands"][fault == "nan_from_s" ? "non_finite" : "out_of_range"], 2000) << r["rejected_commands"];
    ASSERT_EQ(r["arbitration"]["events"].size(), 1U) << r["arbitration"].dump(1);
    EXPECT_EQ(r["arbitration"]["events"][0]["kind"], "failover");
    EXPECT_EQ(r["arbitration"]["events"][0]["period"], 1005);
    EXPECT_EQ(r["arbitration"]["events"][0]["to"], 2);
  }
}

// deploy/sweep loads the plugin into every run's scara_inproc: a plugin law is a sweep's controller,
// and its own parameter a grid key (the command).
TEST_F(LawPlugin, DeploySweepGridsAPluginLawsParameter) {
  const std::string dir = fresh_dir("plugin/sweep");
  const std::string log = dir + "/sweep.log";
  ASSERT_EQ(run_to_end({"python3", kSource + "/deploy/sweep", "--build-dir", kBuild, "--law-plugin", kPdGravity,
                        "--controller", "pd_gravity", "--grid", "controllers.pd_gravity.shaft_and_tool_mass=5.5,6,6.5",
                        "--duration", "1", "--no-plots", "--jobs", "2", "--out", dir + "/out"}, log), 0) << read_file(log);
  const std::string runs = read_file(dir + "/out/runs.csv");
  std::size_t rows = 0;
  for (std::size_t at = runs.find(",pd_gravity,1,False,"); at != std::string::npos; at = runs.find(",pd_gravity,1,False,", at + 1)) ++rows;
  EXPECT_EQ(rows, 3U) << runs;
  ASSERT_EQ(run_to_end(inproc(dir + "/alone", "1", {"--law-plugin", kPdGravity, "--controller", "pd_gravity", "--set",
                                                   "controllers.pd_gravity.shaft_and_tool_mass=6"}),
                       dir + "/alone.log"), 0);
  const double mape = read_json(dir + "/alone/report.json")["joints"][0]["mape"].get<double>();
  char text[64];
  std::snprintf(text, sizeof text, ",pd_gravity,1,False,,%.17g,", mape);
  EXPECT_TRUE(contains(runs, text)) << "the sweep's run is scara_inproc's: " << text << "\n" << runs;
}

#if SCARA_WITH_DDS
// Lockstep over DDS computes the in-process run to the last bit: report and trace.
void expect_lockstep_equals_inproc(const std::string& dir, int domain, const std::string& duration,
                                   const std::vector<std::string>& options, int launch_exit = 0,
                                   std::vector<std::string> lockstep_only = {}) {
  ASSERT_EQ(run_to_end(inproc(dir + "/inproc", duration, options), dir + "/inproc.log"), 0) << read_file(dir + "/inproc.log");
  lockstep_only.insert(lockstep_only.begin(), options.begin(), options.end());
  Child run(launch(dir + "/lockstep", domain, "lockstep", duration, lockstep_only), dir + "/launch.log");
  ASSERT_EQ(run.wait(240), launch_exit) << read_file(dir + "/launch.log");
  const nlohmann::json a = read_json(dir + "/inproc/report.json");
  const nlohmann::json b = read_json(dir + "/lockstep/report.json");
  EXPECT_EQ(a["joints"], b["joints"]) << "lockstep equals in-process to the last bit";
  if (launch_exit == 0) EXPECT_EQ(a["rejected_commands"], b["rejected_commands"]);
  EXPECT_EQ(a["arbitration"]["events"].size(), b["arbitration"]["events"].size());
  EXPECT_TRUE(read_file(dir + "/inproc/trace.csv") == read_file(dir + "/lockstep/trace.csv")) << "trace.csv differs";
}

TEST_F(LawPlugin, PdGravityInProcessAndInLockstepAreEqualToTheLastBit) {
  const std::string dir = fresh_dir("plugin/equal");
  expect_lockstep_equals_inproc(dir, 191, "2", {"--law-plugin", kPdGravity, "--controller", "pd_gravity"});
}

// A rejected answer closes a lockstep period only in a `nan` period of the fault schedule (a rogue
// writer may carry any id: scara/loop/lockstep_wait.hpp). A law that answers NaN on its own therefore
// holds period 1000 until the 5 s watchdog declares it dead; from there the run is the in-process one
// to the last bit, and the plant says what happened (exit 5, so the launcher exits 1).
#if SCARA_WITH_CYCLONE
// The Cyclone DDS controller (docs/interop.md) loads the plugin the launcher hands it and runs the
// law against the Fast DDS plant, in lockstep equal to in-process.
TEST_F(LawPlugin, TheCycloneControllerRunsAPluginLawEqualToInProcess) {
  const std::string dir = fresh_dir("plugin/cyclone");
  expect_lockstep_equals_inproc(dir, 190, "1", {"--law-plugin", kPdGravity, "--controller", "pd_gravity"}, 0,
                                {"--controller-vendor", "cyclone"});
  EXPECT_TRUE(contains(read_file(dir + "/lockstep/controller.log"), "scara_cyclone_controller: pd_gravity id 1"))
      << read_file(dir + "/lockstep/controller.log");
}
#endif

TEST_F(LawPlugin, ARejectedPluginAnswerGivesTheSameRunInLockstepAsInProcess) {
  const std::string dir = fresh_dir("plugin/rejected_lockstep");
  expect_lockstep_equals_inproc(dir, 192, "2", {"--law-plugin", kMisbehaving, "--controller", "misbehaving", "--standby",
                                                "fadsc", "--set", "controllers.misbehaving.nan_from_s=1"}, 1);
  // Once declared dead the law is not waited for: the plant counts those of its rejected answers
  // that arrive before the run ends (in-process counts every one, 1000).
  const nlohmann::json b = read_json(dir + "/lockstep/report.json");
  EXPECT_GT(b["rejected_commands"]["non_finite"].get<int>(), 0);
  EXPECT_LE(b["rejected_commands"]["non_finite"].get<int>(), 1000);
  EXPECT_TRUE(contains(read_file(dir + "/lockstep/plant.log"), "1 time(s) a launched controller left a period "
                                                               "unanswered for 5 s (lockstep watchdog)"))
      << read_file(dir + "/lockstep/plant.log");
}

// FADSC -> pd_gravity -> FADSC, scripted (join at 1 s and at 3 s, each takes over once settled):
// lockstep equals in-process, and both switches are within the bumpless bound.
TEST_F(LawPlugin, FadscToPdGravityAndBackInLockstepEqualsInProcessAndIsBumpless) {
  const std::string dir = fresh_dir("plugin/swap_lockstep");
  expect_lockstep_equals_inproc(dir, 193, "5", {"--law-plugin", kPdGravity, "--controller", "fadsc", "--swap-at",
                                                "1:pd_gravity", "--swap-at", "3:fadsc"});
  for (const char* mode : {"inproc", "lockstep"}) {
    const nlohmann::json r = read_json(dir + "/" + mode + "/report.json");
    const nlohmann::json& events = r["arbitration"]["events"];
    ASSERT_EQ(events.size(), 2U) << events.dump(1);
    EXPECT_EQ(events[0]["to_kind"], "pd_gravity") << events[0].dump(1);
    EXPECT_EQ(events[1]["to_kind"], "fadsc") << events[1].dump(1);
    for (const auto& e : events) expect_bumpless(e, std::string(mode) + " swap at period " + e["period"].dump());
  }
}

// The command, as written (with the test's build, domain and folder): exactly one swap.
TEST_F(LawPlugin, ALockstepLaunchWithAScriptedSwapToThePluginLawSwapsOnce) {
  const std::string dir = fresh_dir("plugin/launch_swap");
  Child run({"python3", kSource + "/deploy/launch", "--build-dir", kBuild, "--domain", "164", "--out", dir + "/run",
             "--clock", "lockstep", "--law-plugin", kPdGravity, "--controller", "fadsc", "--swap-at", "1:pd_gravity"},
            dir + "/launch.log");
  ASSERT_EQ(run.wait(240), 0) << read_file(dir + "/launch.log");
  const nlohmann::json r = read_json(dir + "/run/report.json");
  const nlohmann::json& events = r["arbitration"]["events"];
  ASSERT_EQ(events.size(), 1U) << events.dump(1);
  EXPECT_EQ(events[0]["kind"], "swap");
  EXPECT_EQ(events[0]["to_kind"], "pd_gravity");
  EXPECT_EQ(events[0]["period"], 2000) << "joins at 1 s, takes over after --settle 1000 periods";
  expect_bumpless(events[0], "lockstep swap to pd_gravity");
}

// The trajectory's velocity reversals (periods 2094, 2744, 3539, ... 5885, 6681: every joint
// reverses together). A joint that reverses stops against its static friction, and the laws' answer
// to that stick-slip event is a torque step of its own, which pd_gravity makes up to 2.65 N m a
// period on joint 2 (a fresh-clone CI: a switch at 2000, joint 2 stuck at 2017, ratio 1.14) against
// 1.5 for either law alone. Joint 2 stays stuck from about 90 periods before a reversal to 270
// after it (e.g. 2018..2288 around 2094). The realtime switches are therefore scripted (the plant
// switches at an exact period, deploy/swap at one the launcher's polling sets) and placed where no
// joint sticks for the 500 periods after them, at 2890 (free 2855..3453) and 6030 (free
// 5992..6589), so that the ratio measures the switch (docs/control-laws.md "Testing and
// hot-swapping a law"); joint 4 keeps the Bumpless allowance.
void realtime_swaps(const std::string& name, int domain, bool beside_stress) {
  const std::string dir = fresh_dir(name);
  std::unique_ptr<Child> stress;
  if (beside_stress) {
    stress = std::make_unique<Child>(std::vector<std::string>{"stress-ng", "--cpu", "2", "--timeout", "120s", "--quiet"},
                                     dir + "/stress-ng.log", false);
  }
  Child run(launch(dir + "/run", domain, "realtime", "8", {"--law-plugin", kPdGravity, "--controller", "fadsc",
                                                           "--swap-at", "1.89:pd_gravity", "--swap-at", "5.03:fadsc"}),
            dir + "/launch.log");
  ASSERT_EQ(run.wait(120), 0) << read_file(dir + "/launch.log");
  stress.reset();
  const nlohmann::json report = read_json(dir + "/run/report.json");
  EXPECT_EQ(report["periods"], 8000);
  const nlohmann::json& events = report["arbitration"]["events"];
  const double joint4_bound = joint4_stick_slip_bound();
  std::vector<std::int64_t> swaps;
  for (const auto& e : events) {
    // A failover back (a host stall of F periods on the new active's CPU) is an event like a swap.
    if (e["kind"] == "swap") {
      swaps.push_back(e["period"].get<std::int64_t>());
      EXPECT_EQ(e["to_kind"], swaps.size() == 1 ? "pd_gravity" : "fadsc") << e.dump(1);
    }
    expect_bumpless(e, name + " " + e["kind"].get<std::string>() + " at period " + e["period"].dump(), joint4_bound);
  }
  EXPECT_EQ(swaps, (std::vector<std::int64_t>{2890, 6030})) << report["arbitration"].dump(1);
  std::printf("[ plugin ] %s: misses %s, events %zu\n", name.c_str(), report["deadline_misses"].dump().c_str(),
              events.size());
}

TEST_F(LawPlugin, RealtimeSwapsFadscToPdGravityAndBackAreBumpless) { realtime_swaps("plugin/swap_realtime", 194, false); }

TEST_F(LawPlugin, RealtimeSwapsBesideStressNgAreBumpless) { realtime_swaps("plugin/swap_realtime_stress", 195, true); }

// deploy/swap --to KIND with a plugin law, as a user would: the launcher starts a pd_gravity
// process (the deployment's plugins travel through pids.json), it settles and takes over, the old
// process is stopped; then --to fadsc brings a new FADSC. In lockstep the plant stops waiting for a
// controller whose writer left (loop::LockstepWait::left): no watchdog wait, exit 0. The bound of a
// switch at a period the launcher's polling sets is the scripted tests' business (a velocity
// reversal may fall into its window, above).
// Lockstep runs several times faster than real time, so its run is longer: both swaps (a process
// start and 1000 settling periods each) fit in it.
void swap_to_kind(const std::string& name, int domain, const std::string& clock, int duration_s,
                  std::int64_t second_request) {
  const std::string dir = fresh_dir(name);
  Child run(launch(dir + "/run", domain, clock, std::to_string(duration_s),
                   {"--law-plugin", kPdGravity, "--controller", "fadsc"}),
            dir + "/launch.log");
  int n = 0;
  for (const auto& [at, to] :
       std::vector<std::pair<std::int64_t, std::string>>{{500, "pd_gravity"}, {second_request, "fadsc"}}) {
    ASSERT_TRUE(wait_for_periods(dir + "/run", at, 90, run)) << read_file(dir + "/launch.log");
    const std::string log = dir + "/swap-" + std::to_string(n++) + ".log";
    Child swap({"python3", kSource + "/deploy/swap", "--out", dir + "/run", "--to", to}, log);
    ASSERT_EQ(swap.wait(90), 0) << read_file(log);
    EXPECT_TRUE(contains(read_file(log), "(" + to + ") at period")) << read_file(log);
  }
  ASSERT_EQ(run.wait(120), 0) << read_file(dir + "/launch.log");
  EXPECT_FALSE(contains(read_file(dir + "/run/plant.log"), "lockstep watchdog")) << read_file(dir + "/run/plant.log");
  const nlohmann::json report = read_json(dir + "/run/report.json");
  const nlohmann::json& events = report["arbitration"]["events"];
  ASSERT_EQ(events.size(), 2U) << report["arbitration"].dump(1);
  EXPECT_EQ(events[0]["to_kind"], "pd_gravity");
  EXPECT_EQ(events[1]["to_kind"], "fadsc");
  EXPECT_EQ(report["arbitration"]["active_kind_final"], "fadsc");
  EXPECT_EQ(report["periods"], duration_s * 1000);
}

TEST_F(LawPlugin, DeploySwapToThePluginLawStartsItAndSwaps) {
  swap_to_kind("plugin/swap_to_kind", 163, "realtime", 8, 4500);
}

TEST_F(LawPlugin, DeploySwapToThePluginLawInLockstepStopsTheOldProcessWithoutAWatchdogWait) {
  swap_to_kind("plugin/swap_to_kind_lockstep", 168, "lockstep", 60, 30000);
}

// Realtime: from t = 2 s the active plugin law blocks 50 ms in every update. The plant's periods go
// on without it: the FADSC standby serves and takes over, the run ends complete, not stopped.
TEST_F(LawPlugin, ARealtimeActiveThatBlocksMissesAndTheStandbyTakesOver) {
  const std::string dir = fresh_dir("plugin/blocks");
  Child run(launch(dir + "/run", 196, "realtime", "5", {"--law-plugin", kMisbehaving, "--controller", "misbehaving",
                                                        "--standby", "fadsc", "--set",
                                                        "controllers.misbehaving.block_from_s=2"}),
            dir + "/launch.log");
  ASSERT_EQ(run.wait(120), 0) << read_file(dir + "/launch.log");
  const nlohmann::json r = read_json(dir + "/run/report.json");
  EXPECT_EQ(r["periods"], 5000);
  EXPECT_EQ(r["safe_stop"], false) << r.dump(1);
  const nlohmann::json* failover = nullptr;
  for (const auto& e : r["arbitration"]["events"]) {
    if (e["kind"] == "failover") failover = &e;
  }
  ASSERT_NE(failover, nullptr) << r["arbitration"].dump(1);
  EXPECT_EQ((*failover)["to"], 2);
  EXPECT_GE((*failover)["period"].get<std::int64_t>(), 2000) << "not before the law blocks";
  std::printf("[ plugin ] blocking active: failover at period %s, misses %s\n", (*failover)["period"].dump().c_str(),
              r["deadline_misses"].dump().c_str());
}
#endif

}  // namespace
}  // namespace scara::test
