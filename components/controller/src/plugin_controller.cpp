#include "plugin_controller.hpp"

#include <stdexcept>
#include <string>

namespace scara {
namespace {

static_assert(SCARA_LAW_JOINTS == kJointCount, "the plugin ABI's joint count is the arm's");

// Owns one law instance inside the plugin. update() and track() pass Eigen's storage as the C
// arrays: no copy, no allocation, nothing but the plugin's own code on the real-time path.
class PluginController final : public TrackingController {
 public:
  PluginController(const ControlLaw& law, void* instance) : law_(law), plugin_(*law.plugin), instance_(instance) {}
  ~PluginController() override { plugin_.destroy(instance_); }
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  void configure(double control_period_s) override {
    if (!(control_period_s > 0.0)) {
      throw std::invalid_argument("control law '" + std::string(law_.name) + "': the control period must be > 0");
    }
    char error[512] = {0};
    if (plugin_.configure(instance_, control_period_s, error, sizeof error) != 0) {
      throw std::invalid_argument("control law '" + std::string(law_.name) + "' (plugin " +
                                  std::string(law_.plugin_file) + "): configure failed: " + error);
    }
  }
  void reset() noexcept override { plugin_.reset(instance_); }
  JointVector update(double time_s, const JointState& state, const JointReference& reference) noexcept override {
    JointVector torque;
    plugin_.update(instance_, time_s, state.position.data(), state.velocity.data(), reference.time_s,
                   reference.position.data(), reference.velocity.data(), reference.acceleration.data(), torque.data());
    return torque;
  }
  void track(const JointVector& applied) noexcept override { plugin_.track(instance_, applied.data()); }
  std::string_view kind() const noexcept override { return law_.name; }
  double adaptive_weight_norm() const noexcept override {
    return plugin_.adaptive_weight_norm != nullptr ? plugin_.adaptive_weight_norm(instance_) : 0.0;
  }

 private:
  const ControlLaw& law_;
  const scara_law_plugin& plugin_;
  void* instance_;
};

}  // namespace

std::unique_ptr<TrackingController> make_plugin_controller(const ControlLaw& law,
                                                           const std::vector<LawParameters::Entry>& section) {
  std::vector<scara_law_parameter> parameters;
  parameters.reserve(section.size());
  for (const LawParameters::Entry& entry : section) {
    parameters.push_back({entry.key.c_str(), entry.values.data(), entry.values.size()});
  }
  char error[512] = {0};
  void* instance = law.plugin->create(parameters.data(), parameters.size(), error, sizeof error);
  if (instance == nullptr) {
    throw std::invalid_argument(std::string(error[0] != 0 ? error : "the plugin refused its parameters") +
                                " (control law '" + std::string(law.name) + "', plugin " +
                                std::string(law.plugin_file) + ")");
  }
  return std::make_unique<PluginController>(law, instance);
}

}  // namespace scara
