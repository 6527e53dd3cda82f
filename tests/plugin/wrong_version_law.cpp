// A plugin built for another interface version: the host must refuse it without reading further.
#include <scara/controller/law_plugin_abi.h>

extern "C" __attribute__((visibility("default"))) const scara_law_plugin* scara_control_law_plugin(void) {
  static const scara_law_plugin plugin{SCARA_LAW_PLUGIN_INTERFACE_VERSION + 41u, "future_law", "from the future",
                                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
  return &plugin;
}
