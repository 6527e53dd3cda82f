#pragma once
/// Writing a control law as a plugin (docs/control-laws.md). A law is a TrackingController class
/// with a constructor from its scenario parameters; one macro exports it through the C ABI of
/// scara/controller/law_plugin_abi.h:
///
///   class PdGravityLaw final : public scara::TrackingController {
///    public:
///     explicit PdGravityLaw(const scara::LawParameters& p);   // throws std::invalid_argument
///     ...                                                     // configure, reset, update, track, kind
///   };
///   SCARA_CONTROL_LAW_PLUGIN(PdGravityLaw, "pd_gravity", "PD plus gravity compensation")
///
/// and `scara_add_control_law(pd_gravity SOURCES pd_gravity_law.cpp)` in CMake builds the MODULE.
/// Everything here is header-only: it compiles into the plugin, and only C types cross to the host.
/// An exception thrown by the constructor or configure() becomes the host's error message; update()
/// and track() are noexcept, as in TrackingController (a law that cannot answer returns NaN, which
/// the plant's arbiter rejects and counts).

#include <cmath>
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "scara/common/types.hpp"
#include "scara/controller/law_plugin_abi.h"
#include "scara/controller/tracking_controller.hpp"

namespace scara {

/// The scenario's `controllers.<law>` section as the loader hands it to a plugin law: each key
/// with its numbers (a scalar is one number, a list several). Every accessor's error names the
/// key as `controllers.<law>.<key>` and the rule it broke.
class LawParameters {
 public:
  struct Entry {
    std::string key;
    std::vector<double> values;
  };
  using Rule = bool (*)(double);
  static bool finite(double v) { return std::isfinite(v); }
  static bool positive(double v) { return std::isfinite(v) && v > 0.0; }
  static bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

  LawParameters(std::string law, std::vector<Entry> entries) : law_(std::move(law)), entries_(std::move(entries)) {}

  const std::string& law() const noexcept { return law_; }
  const std::vector<Entry>& entries() const noexcept { return entries_; }

  /// Refuses a key that is not one of `known`, naming it and the known ones.
  void expect_keys(std::initializer_list<std::string_view> known) const {
    for (const Entry& entry : entries_) {
      bool found = false;
      for (std::string_view k : known) found = found || entry.key == k;
      if (!found) {
        std::string list;
        for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        fail(entry.key, "is not a parameter of this law (known: " + list + ")");
      }
    }
  }
  bool has(std::string_view key) const noexcept { return find(key) != nullptr; }
  /// One number that satisfies `rule`; `rule_text` says the rule ("must be finite and > 0 [1/s]").
  double number(std::string_view key, Rule rule, std::string_view rule_text) const {
    const Entry* entry = find(key);
    if (entry == nullptr) fail(key, "is missing; it " + std::string(rule_text));
    if (entry->values.size() != 1) fail(key, "must be one number; it " + std::string(rule_text));
    if (!rule(entry->values[0])) fail(key, std::string(rule_text));
    return entry->values[0];
  }
  double number_or(std::string_view key, double otherwise, Rule rule, std::string_view rule_text) const {
    return has(key) ? number(key, rule, rule_text) : otherwise;
  }
  /// A list of exactly four numbers, joint 1 first, each satisfying `rule`.
  JointVector joints(std::string_view key, Rule rule, std::string_view rule_text) const {
    const Entry* entry = find(key);
    if (entry == nullptr) fail(key, "is missing; it must be a list of 4 numbers that " + std::string(rule_text));
    if (entry->values.size() != static_cast<std::size_t>(kJointCount)) {
      fail(key, "must be a list of 4 numbers (one per joint), not " + std::to_string(entry->values.size()));
    }
    JointVector v;
    for (int i = 0; i < kJointCount; ++i) {
      if (!rule(entry->values[static_cast<std::size_t>(i)])) {
        fail(key, "joint " + std::to_string(i + 1) + " " + std::string(rule_text));
      }
      v[i] = entry->values[static_cast<std::size_t>(i)];
    }
    return v;
  }
  [[noreturn]] void fail(std::string_view key, const std::string& rule) const {
    throw std::invalid_argument("controllers." + law_ + "." + std::string(key) + ": " + rule);
  }

 private:
  const Entry* find(std::string_view key) const noexcept {
    for (const Entry& entry : entries_) {
      if (entry.key == key) return &entry;
    }
    return nullptr;
  }
  std::string law_;
  std::vector<Entry> entries_;
};

namespace law_plugin {

inline void copy_error(const std::exception& error, char* out, std::size_t size) {
  if (size > 0) std::snprintf(out, size, "%s", error.what());
}

/// The C table for the TrackingController class `Law` (SCARA_CONTROL_LAW_PLUGIN).
template <typename Law>
const scara_law_plugin* table(const char* name, const char* title) {
  static const char* const law_name = name;  // static: the create lambda below captures nothing
  static const scara_law_plugin plugin{
      SCARA_LAW_PLUGIN_INTERFACE_VERSION,
      name,
      title,
      [](const scara_law_parameter* parameters, std::size_t count, char* error, std::size_t size) -> void* {
        try {
          std::vector<LawParameters::Entry> entries;
          for (std::size_t i = 0; i < count; ++i) {
            entries.push_back({parameters[i].key, {parameters[i].values, parameters[i].values + parameters[i].count}});
          }
          return new Law(LawParameters(law_name, std::move(entries)));
        } catch (const std::exception& e) {
          copy_error(e, error, size);
        } catch (...) {
          copy_error(std::runtime_error("the law's constructor threw a non-standard exception"), error, size);
        }
        return nullptr;
      },
      [](void* law, double period_s, char* error, std::size_t size) -> int {
        try {
          static_cast<Law*>(law)->configure(period_s);
          return 0;
        } catch (const std::exception& e) {
          copy_error(e, error, size);
        } catch (...) {
          copy_error(std::runtime_error("configure threw a non-standard exception"), error, size);
        }
        return 1;
      },
      [](void* law) { static_cast<Law*>(law)->reset(); },
      [](void* law, double state_time_s, const double* position, const double* velocity, double reference_time_s,
         const double* reference_position, const double* reference_velocity, const double* reference_acceleration,
         double* torque) {
        JointState state;
        state.time_s = state_time_s;
        state.position = Eigen::Map<const JointVector>(position);
        state.velocity = Eigen::Map<const JointVector>(velocity);
        JointReference reference;
        reference.time_s = reference_time_s;
        reference.position = Eigen::Map<const JointVector>(reference_position);
        reference.velocity = Eigen::Map<const JointVector>(reference_velocity);
        reference.acceleration = Eigen::Map<const JointVector>(reference_acceleration);
        Eigen::Map<JointVector> answer(torque);
        answer = static_cast<Law*>(law)->update(state_time_s, state, reference);
      },
      [](void* law, const double* applied) {
        static_cast<Law*>(law)->track(Eigen::Map<const JointVector>(applied));
      },
      [](const void* law) { return static_cast<const Law*>(law)->adaptive_weight_norm(); },
      [](void* law) { delete static_cast<Law*>(law); },
  };
  return &plugin;
}

}  // namespace law_plugin
}  // namespace scara

/// Exports `LawClass` as the plugin's law called `law_name` (see the top of this header).
#define SCARA_CONTROL_LAW_PLUGIN(LawClass, law_name, law_title)                                  \
  extern "C" __attribute__((visibility("default"))) const scara_law_plugin* scara_control_law_plugin(void) { \
    return ::scara::law_plugin::table<LawClass>(law_name, law_title);                             \
  }
