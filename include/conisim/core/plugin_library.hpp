#pragma once
// Shared libraries of code conisim did not build: loaded once per process, hashed, and refused
// unless they were compiled against this very conisim (docs/extending.md, "Plugins"). What a
// library provides is read through typed manifests declared beside the interfaces they serve
// (planning/plugin_api.hpp for planners, control/plugin_api.hpp for controllers); every manifest
// starts with a PluginHeader, the only part read before the versions are known to match.
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/core/param_section.hpp"
#include "conisim/version.hpp"

namespace conisim {

/// Raised with every change of a type a plugin sees (LocalPlanner, UavController, PlannerInput,
/// Observation, ReferenceTrajectory, ParamSection, the manifests). A plugin must match this and
/// the conisim version (CONISIM_VERSION) exactly: C++ has no stable ABI across either.
inline constexpr std::uint32_t kPluginAbiVersion = 1;

struct PluginHeader {
  std::uint32_t abi_version;    // kPluginAbiVersion where the plugin was compiled
  const char* conisim_version;  // CONISIM_VERSION where the plugin was compiled
  const char* compiler;         // its compiler (__VERSION__), for messages
};
#define CONISIM_PLUGIN_HEADER \
  ::conisim::PluginHeader { ::conisim::kPluginAbiVersion, CONISIM_VERSION, __VERSION__ }

/// A library's list of one kind of entry (planners, controllers): the header, then the entries.
/// `Kind` names the kind: `Kind::kSymbol` is the exported function, `Kind::kWhat` the config section.
template <class E, class Kind> struct PluginManifest {
  PluginHeader header;  // first: checked before anything else is read
  std::span<const E> list;

  using Entry = E;
  static constexpr const char* kSymbol = Kind::kSymbol;
  static constexpr const char* kWhat = Kind::kWhat;
  static constexpr const char* kNoun = Kind::kNoun;
  std::span<const E> entries() const { return list; }
};

struct PluginLibrary {
  std::string path;       // as configured
  std::string canonical;  // the file dlopen() loaded
  std::string sha256;     // of its content when it was loaded
  void* handle = nullptr;
};

/// Loads a library (dlopen, RTLD_NOW | RTLD_LOCAL) once per process, by canonical path; it stays
/// loaded until the process ends (its code backs every planner and parameter it made). Throws
/// InputError naming the file and the loader's reason.
const PluginLibrary& load_plugin_library(const std::string& path);

/// The manifest `lib` exports as `extern "C" const void* symbol()` (a manifest M whose first
/// member is its PluginHeader), checked: throws InputError
/// naming both versions when the library was built against another conisim or plugin ABI, and
/// when it exports no such symbol. `what` ("planner", "controller") is for the messages.
const PluginHeader* plugin_manifest(const PluginLibrary& lib, const char* symbol, const char* what);

/// planner.plugin / uav_controller.plugin: a library, the name of what it provides, its content
/// hash and that entry's own typed parameters. `M` is a manifest type with `using Entry`,
/// `kSymbol`, `kWhat` and `entries()`; an Entry has `name` and `default_params()`.
template <class M> struct PluginParams {
  std::string library;  // path of the shared library (relative: to the working directory)
  std::string name;     // which of its entries
  /// SHA-256 of the library. Empty: the loaded library's is filled in (and so recorded in every
  /// resolved configuration); set (a replay, a stored run): the library must have exactly it.
  std::string sha256;
  ParamSection params;  // the entry's own parameters, read through its visit()

  const typename M::Entry* entry = nullptr;  // the resolved entry, valid while the process lives

  template <class A> void visit(A& a) {
    a("library", library, "", Check::any());
    a("name", name, "", Check::any());
    a("sha256", sha256, "", Check::any());
    resolve();
    a("params", params);
  }
  /// The entry's own checks (its params' validate()), keys relative to this section.
  void validate() const {
    try {
      params.validate();
    } catch (const ValidationError& e) {
      throw ValidationError("params." + e.key, e.what());
    }
  }
  /// When the section's kind is `plugin` (planner.type, uav_controller.type): a library and a
  /// name must be set. ValidationError, keys relative to this section.
  void require_set() const {
    const std::string kind = M::kWhat;
    if (library.empty())
      throw ValidationError("library",
                            kind + ".type plugin needs the shared library to load (" + kind + ".plugin.library)");
    if (name.empty())
      throw ValidationError("name",
                            kind + ".type plugin needs the " + M::kNoun + "'s name in it (" + kind + ".plugin.name)");
  }
  /// The entry, resolved, for a factory: what is wrong is an InputError naming the key.
  const typename M::Entry& resolved_entry() {
    try {
      require_set();
      resolve();
    } catch (const ValidationError& e) {
      throw InputError(std::string(M::kWhat) + ".plugin." + e.key + ": " + e.what());
    }
    return *entry;
  }
  /// Loads the library and finds the entry (once per library, name and hash), so that `params`
  /// is the entry's own struct before its keys are read. Throws ValidationError (key relative to
  /// this section) when the library cannot be used; the loader adds the file and line.
  void resolve() {
    if (library.empty()) {
      entry = nullptr, resolved_.clear();
      if (!name.empty()) throw ValidationError("library", "names a plugin (name: " + name + ") but no library");
      return;
    }
    if (resolved_ == library + '\n' + name + '\n' + sha256) return;
    entry = nullptr;
    const PluginLibrary* lib = nullptr;
    try {
      lib = &load_plugin_library(library);
    } catch (const InputError& e) {
      throw ValidationError("library", e.what());
    }
    if (!sha256.empty() && sha256 != lib->sha256)
      throw ValidationError(
          "sha256", lib->canonical + " has SHA-256 " + lib->sha256 + ", the configuration was made with " + sha256 +
                        " (another build of the plugin); set " + M::kWhat + ".plugin.sha256 to \"\" (--set " +
                        M::kWhat + ".plugin.sha256='\"\"') to accept this one");
    const M* m = nullptr;
    try {
      static_assert(std::is_standard_layout_v<M>, "a manifest starts with its header, and nothing else does");
      m = reinterpret_cast<const M*>(plugin_manifest(*lib, M::kSymbol, M::kWhat));
    } catch (const InputError& e) {
      throw ValidationError("library", e.what());
    }
    std::string names;
    for (const auto& e : m->entries()) {
      if (name == e.name) entry = &e;
      names += (names.empty() ? "" : ", ") + std::string(e.name);
    }
    if (!entry)
      throw ValidationError("name",
                            "library " + library + " has no " + M::kWhat + " '" + name + "' (it has: " + names + ")");
    sha256 = lib->sha256;
    params = entry->default_params();
    resolved_ = library + '\n' + name + '\n' + sha256;
  }

 private:
  std::string resolved_;  // library, name and hash the params were made for
};

}  // namespace conisim

/// Defines `extern "C" const void* symbol()` returning the library's manifest of `...` (entries). The
/// pointer is untyped so that the loader calls it through the type it was defined with.
#define CONISIM_DEFINE_PLUGIN_MANIFEST(M, symbol, ...)                                        \
  extern "C" __attribute__((visibility("default"))) const void* symbol() {                    \
    static const typename M::Entry list[] = {__VA_ARGS__};                                    \
    static const M manifest{CONISIM_PLUGIN_HEADER, std::span<const typename M::Entry>(list)}; \
    return &manifest;                                                                         \
  }
