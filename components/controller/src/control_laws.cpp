#include "scara/controller/control_laws.hpp"

#include <dlfcn.h>

#include <array>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <stdexcept>

#include "plugin_controller.hpp"

namespace scara {
namespace {

template <typename Controller, auto Member>
std::unique_ptr<TrackingController> make(const ControlLawParameters& parameters) {
  return std::make_unique<Controller>(parameters.*Member);
}

// Room for every plugin a process loads: the registry never reallocates, so the pointers and
// spans handed out stay valid while plugins are added.
constexpr std::size_t kMaxLaws = 64;

// Wire codes are part of the IDL contract (ControllerStatus.kind): never renumber a law. Plugin
// laws get 1000 + a hash of their name (plugin_wire_kind), the same in every process.
std::vector<ControlLaw>& registry() {
  static std::vector<ControlLaw> laws = [] {
    std::vector<ControlLaw> built_in;
    built_in.reserve(kMaxLaws);
    built_in.push_back({"dsc", 1, "model-based dynamic surface control (eq. 23)",
                        &make<DscController, &ControlLawParameters::dsc>, nullptr, {}});
    built_in.push_back({"fadsc", 2, "model-free fuzzy adaptive dynamic surface control (eqs. 29-36)",
                        &make<FadscController, &ControlLawParameters::fadsc>, nullptr, {}});
    built_in.push_back({"ctc", 3, "computed-torque control: nominal M, C, G with PD on the tracking error",
                        &make<CtcController, &ControlLawParameters::ctc>, nullptr, {}});
    return built_in;
  }();
  return laws;
}

// FNV-1a of the name, into [1000, 2^31): stable across processes and builds.
std::int32_t plugin_wire_kind(std::string_view name) {
  std::uint32_t hash = 2166136261u;
  for (char c : name) hash = (hash ^ static_cast<unsigned char>(c)) * 16777619u;
  return static_cast<std::int32_t>(1000u + hash % 2'000'000'000u);
}

bool valid_law_name(std::string_view name) {
  if (name.empty() || name.size() > 48 || name[0] < 'a' || name[0] > 'z') return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

[[noreturn]] void refuse(const std::string& file, const std::string& rule) {
  throw std::runtime_error("law plugin " + file + ": " + rule);
}

// Files loaded so far (canonical paths), and the strings the registry's plugin_file views point
// into: a deque, whose push_back moves no element (a short string's characters live inside it).
std::deque<std::string>& loaded_files() {
  static std::deque<std::string> files;
  return files;
}

void load_one(const std::string& given) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::canonical(given, error);
  if (error) refuse(given, "does not exist or cannot be read (" + error.message() + ")");
  const std::string file = canonical.string();
  for (const std::string& done : loaded_files()) {
    if (done == file) return;
  }
  // RTLD_LOCAL: each plugin keeps its own copies of whatever it linked statically (the cores).
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) refuse(file, std::string("cannot be loaded: ") + ::dlerror());
  // The library is never unloaded: the registry's names, titles and tables point into it.
  void* symbol = ::dlsym(handle, SCARA_LAW_PLUGIN_ENTRY_POINT);
  if (symbol == nullptr) {
    refuse(file, std::string("has no entry point ") + SCARA_LAW_PLUGIN_ENTRY_POINT +
                     " (build it with scara_add_control_law and export the law with SCARA_CONTROL_LAW_PLUGIN)");
  }
  const scara_law_plugin* plugin = reinterpret_cast<scara_law_plugin_entry_point>(symbol)();
  if (plugin == nullptr) refuse(file, std::string(SCARA_LAW_PLUGIN_ENTRY_POINT) + "() returned no table");
  if (plugin->interface_version != SCARA_LAW_PLUGIN_INTERFACE_VERSION) {
    refuse(file, "was built for law-plugin interface version " + std::to_string(plugin->interface_version) +
                     "; this build loads version " + std::to_string(SCARA_LAW_PLUGIN_INTERFACE_VERSION) +
                     " (rebuild the plugin against this package)");
  }
  if (plugin->name == nullptr || plugin->title == nullptr || plugin->create == nullptr || plugin->configure == nullptr ||
      plugin->reset == nullptr || plugin->update == nullptr || plugin->track == nullptr || plugin->destroy == nullptr) {
    refuse(file, "its table leaves a required entry empty (name, title, create, configure, reset, update, track, "
                 "destroy)");
  }
  const std::string_view name = plugin->name;
  if (!valid_law_name(name)) {
    refuse(file, "its law name '" + std::string(name) + "' must match [a-z][a-z0-9_]* (at most 48 characters)");
  }
  if (const ControlLaw* taken = find_control_law(name)) {
    refuse(file, "its law name '" + std::string(name) + "' is already registered" +
                     (taken->plugin_file.empty() ? " (a built-in law)" : " by " + std::string(taken->plugin_file)));
  }
  const std::int32_t wire_kind = plugin_wire_kind(name);
  if (const ControlLaw* taken = find_control_law(wire_kind)) {
    refuse(file, "its law name '" + std::string(name) + "' has the same wire code as '" + std::string(taken->name) +
                     "'; rename it");
  }
  if (registry().size() == kMaxLaws) refuse(file, "is one plugin too many (at most " + std::to_string(kMaxLaws - 3) + ")");
  loaded_files().push_back(file);
  registry().push_back({name, wire_kind, plugin->title, nullptr, plugin, loaded_files().back()});
}

std::vector<std::string> split_paths(const char* list) {
  std::vector<std::string> paths;
  if (list == nullptr) return paths;
  std::string rest = list;
  for (std::size_t start = 0; start <= rest.size();) {
    const std::size_t end = std::min(rest.find(':', start), rest.size());
    if (end > start) paths.push_back(rest.substr(start, end - start));
    start = end + 1;
  }
  return paths;
}

}  // namespace

std::unique_ptr<TrackingController> ControlLaw::create(const ControlLawParameters& parameters) const {
  if (make != nullptr) return make(parameters);
  const auto section = parameters.plugins.find(name);
  static const std::vector<LawParameters::Entry> kNone;
  return make_plugin_controller(*this, section == parameters.plugins.end() ? kNone : section->second);
}

void load_law_plugins(const std::vector<std::string>& files) {
  std::vector<std::string> all = split_paths(std::getenv(kLawPluginsVariable));
  all.insert(all.end(), files.begin(), files.end());
  for (const std::string& file : all) load_one(file);
  std::string carried;
  for (const std::string& file : loaded_files()) carried += (carried.empty() ? "" : ":") + file;
  if (!carried.empty()) ::setenv(kLawPluginsVariable, carried.c_str(), 1);
}

std::vector<std::string> law_plugin_arguments(int argc, const char* const* argv) {
  std::vector<std::string> files;
  const std::string_view flag = "--law-plugin";
  for (int i = 1; i < argc; ++i) {
    const std::string_view argument = argv[i];
    if (argument == flag && i + 1 < argc) {
      files.emplace_back(argv[++i]);
    } else if (argument.size() > flag.size() + 1 && argument.substr(0, flag.size() + 1) == "--law-plugin=") {
      files.emplace_back(argument.substr(flag.size() + 1));
    }
  }
  return files;
}

std::span<const ControlLaw> control_laws() noexcept { return registry(); }

const ControlLaw* find_control_law(std::string_view name) noexcept {
  for (const ControlLaw& law : registry()) {
    if (law.name == name) return &law;
  }
  return nullptr;
}

const ControlLaw* find_control_law(std::int32_t wire_kind) noexcept {
  for (const ControlLaw& law : registry()) {
    if (law.wire_kind == wire_kind) return &law;
  }
  return nullptr;
}

std::vector<std::string> control_law_names() {
  std::vector<std::string> names;
  for (const ControlLaw& law : registry()) names.emplace_back(law.name);
  return names;
}

std::string control_law_list(std::string_view separator) {
  std::string list;
  for (const ControlLaw& law : registry()) {
    if (!list.empty()) list += separator;
    list += law.name;
  }
  return list;
}

const ControlLaw& control_law(std::string_view name) {
  if (const ControlLaw* law = find_control_law(name)) return *law;
  throw std::invalid_argument("controller kind '" + std::string(name) + "' is unknown (known: " +
                              control_law_list() + ")");
}

}  // namespace scara
