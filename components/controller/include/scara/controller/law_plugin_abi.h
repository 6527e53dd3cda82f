/* The C ABI between a control-law plugin (a MODULE library) and the processes that load it.
 *
 * Only C types cross it: the plugin and the host may be built by different compilers and standard
 * libraries, and no C++ exception, allocation or Eigen type ever crosses. A plugin author does not
 * write against this header directly: scara/controller/law_plugin.hpp turns a TrackingController
 * class into this table with one macro, and scara_add_control_law() (CMake) builds the library.
 *
 * The host dlopen()s the file, looks up SCARA_LAW_PLUGIN_ENTRY_POINT, calls it once and checks
 * `interface_version` before it reads any other field: a plugin built against another version of
 * this header is refused by name, never called (docs/control-laws.md "The interface"). */
#ifndef SCARA_CONTROLLER_LAW_PLUGIN_ABI_H
#define SCARA_CONTROLLER_LAW_PLUGIN_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever the table below changes shape or meaning. */
#define SCARA_LAW_PLUGIN_INTERFACE_VERSION 1u
/* The one symbol a plugin exports: `const scara_law_plugin* scara_control_law_plugin(void)`. */
#define SCARA_LAW_PLUGIN_ENTRY_POINT "scara_control_law_plugin"
/* Joints of the arm: every vector below has this many entries, joint 1 first. */
#define SCARA_LAW_JOINTS 4

/* One key of the scenario's `controllers.<name>` section: a number is one value, a list several. */
typedef struct scara_law_parameter {
  const char* key;
  const double* values;
  size_t count;
} scara_law_parameter;

typedef struct scara_law_plugin {
  uint32_t interface_version; /* SCARA_LAW_PLUGIN_INTERFACE_VERSION of the header it was built with */
  const char* name;           /* as on command lines, in scenarios and reports: [a-z][a-z0-9_]* */
  const char* title;          /* one line: what the law is */
  /* A new law from its parameters, or NULL with a message naming the key and the rule it broke
   * written into error[0 .. error_size) (NUL-terminated). */
  void* (*create)(const scara_law_parameter* parameters, size_t count, char* error, size_t error_size);
  /* Prepares workspaces for the control period T [s]; 0 on success, else nonzero and a message. */
  int (*configure)(void* law, double control_period_s, char* error, size_t error_size);
  /* Forgets all internal state, as at the start of a run. */
  void (*reset)(void* law);
  /* The real-time path (TrackingController::update): the torque to hold over the next period for
   * the state measured at state_time_s. Allocates nothing, blocks on nothing; a law that fails
   * writes NaN, which the plant's arbiter rejects and counts. */
  void (*update)(void* law, double state_time_s, const double* position, const double* velocity,
                 double reference_time_s, const double* reference_position, const double* reference_velocity,
                 const double* reference_acceleration, double* torque);
  /* Tracking mode (TrackingController::track): the plant applied `applied`, not the last answer. */
  void (*track)(void* law, const double* applied);
  /* ||phi|| of an adaptive law's weights; may be NULL (no weights). */
  double (*adaptive_weight_norm)(const void* law);
  void (*destroy)(void* law);
} scara_law_plugin;

typedef const scara_law_plugin* (*scara_law_plugin_entry_point)(void);

#ifdef __cplusplus
}
#endif

#endif /* SCARA_CONTROLLER_LAW_PLUGIN_ABI_H */
