// The Cyclone controller runs the same controller runner as the Fast DDS one
// (scara/controller/controller_runner.hpp), so `deploy/launch --controller-vendor cyclone` takes
// --fault and --swap-at, and a lockstep run with them gives the joints, rejections and
// command-loss figures of the in-process run with the same options. Domains 216..218.
#include <gtest/gtest.h>

#include "interop_harness.hpp"

namespace scara::interop_test {
namespace {

// Lockstep over DDS with the Cyclone controller (as the active and every --swap-at controller)
// against --inproc, the same options and duration. Returns the DDS run's report.
nlohmann::json expect_cyclone_equals_inproc(const std::string& name, int domain, const std::vector<std::string>& options,
                                            const std::string& duration = "4") {
  const std::string dir = fresh_dir(name);
  Child in(inproc(dir + "/inproc", duration, options), dir + "/inproc.log");
  const int in_code = in.wait(60);
  EXPECT_TRUE(in_code == 0 || in_code == 3) << read_file(dir + "/inproc.log");
  std::vector<std::string> cyclone_options{"--controller-vendor", "cyclone"};
  cyclone_options.insert(cyclone_options.end(), options.begin(), options.end());
  Child dds(launch(dir + "/dds", domain, "lockstep", duration, cyclone_options), dir + "/launch.log");
  EXPECT_NE(dds.wait(180), -1) << read_file(dir + "/launch.log");
  const nlohmann::json a = read_json(dir + "/dds/report.json");
  const nlohmann::json b = read_json(dir + "/inproc/report.json");
  const nlohmann::json pids = read_json(dir + "/dds/pids.json");
  int cyclone_controllers = 0;
  for (const auto& c : pids["controllers"]) {
    if (read_file(c["log"].get<std::string>()).find("scara_cyclone_controller:") != std::string::npos) ++cyclone_controllers;
  }
  EXPECT_EQ(cyclone_controllers, static_cast<int>(pids["controllers"].size())) << "every controller is Cyclone's\n"
                                                                               << pids.dump(1);
  EXPECT_EQ(a["clock"], "lockstep");
  EXPECT_EQ(a["periods"], b["periods"]);
  EXPECT_EQ(a["joints"], b["joints"]) << "report.json joints differ";
  EXPECT_EQ(read_file(dir + "/dds/trace.csv"), read_file(dir + "/inproc/trace.csv")) << "trace.csv differs";
  EXPECT_EQ(a["lost_samples"], 0);
  EXPECT_EQ(a["deadline_misses"], b["deadline_misses"]);
  EXPECT_EQ(a["rejected_commands"], b["rejected_commands"]);
  EXPECT_EQ(a["command_loss"], b["command_loss"]);
  const auto& ea = a["arbitration"]["events"];
  const auto& eb = b["arbitration"]["events"];
  EXPECT_EQ(ea.size(), eb.size()) << a["arbitration"].dump(1);
  for (std::size_t i = 0; i < std::min(ea.size(), eb.size()); ++i) {
    for (const char* key : {"kind", "period", "from", "to", "torque_step"}) EXPECT_EQ(ea[i][key], eb[i][key]) << key;
  }
  return a;
}

TEST(InteropFaults, CycloneControllerNanFaultEqualsInproc) {
  const nlohmann::json r = expect_cyclone_equals_inproc("faults_nan", 216, {"--fault", "nan:1@3000+20"});
  EXPECT_EQ(r["rejected_commands"]["non_finite"], 20) << "every nan answer was sent and rejected";
}

TEST(InteropFaults, CycloneControllerSilentFaultEqualsInproc) {
  const nlohmann::json r = expect_cyclone_equals_inproc("faults_silent", 217, {"--fault", "silent:1@2000+500"});
  EXPECT_GT(r["command_loss"]["stopped_periods"].get<int>(), 0) << "500 silent periods: held, ramped, stopped";
}

// The swap at 3 s: the DSC controller joins at period 3000, the plant promotes it 1000 periods later.
TEST(InteropFaults, CycloneControllerScriptedSwapEqualsInproc) {
  const nlohmann::json r = expect_cyclone_equals_inproc("swap_at", 218, {"--swap-at", "3:dsc"}, "6");
  ASSERT_EQ(r["arbitration"]["events"].size(), 1U) << r["arbitration"].dump(1);
  EXPECT_EQ(r["arbitration"]["events"][0]["kind"], "swap");
  EXPECT_EQ(r["arbitration"]["events"][0]["period"], 4000);
}

}  // namespace
}  // namespace scara::interop_test
