#pragma once
// Controllers in a shared library built outside conisim, run as uav_controller.type plugin
// (docs/extending.md): a group's own MPC on conisim's observation and references.
//
//   CONISIM_EXPORT_CONTROLLER_PLUGINS(conisim::controller_plugin<MyController, MyParams>("my_mpc", "what it does"))
//
// with MyController a UavController constructible from (const MyParams&, double gravity_mps2).
// conisim calls it through a guard: an exception or a non-finite command is the tick's `failed`
// status, and the command sent is hover [g, 0, 0, 0] (counted as a controller failure).
#include <memory>
#include <span>

#include "conisim/control/controller.hpp"
#include "conisim/core/param_section.hpp"
#include "conisim/core/plugin_library.hpp"

namespace conisim {

struct ControllerPlugin {
  const char* name;
  const char* summary;
  ParamSection (*default_params)();
  std::unique_ptr<UavController> (*make)(const ParamSection& params, double gravity_mps2);
};

struct ControllerPluginKind {
  static constexpr const char* kSymbol = "conisim_controller_plugins";
  static constexpr const char* kWhat = "uav_controller";
  static constexpr const char* kNoun = "controller";
};
using ControllerPluginManifest = PluginManifest<ControllerPlugin, ControllerPluginKind>;

template <class Controller, class Params> ControllerPlugin controller_plugin(const char* name, const char* summary) {
  return {name, summary, [] { return ParamSection::of<Params>(); },
          [](const ParamSection& p, double gravity_mps2) -> std::unique_ptr<UavController> {
            return std::make_unique<Controller>(p.get<Params>(), gravity_mps2);
          }};
}

/// uav_controller.plugin: the library, the controller's name, the library's hash, its params.
using ControllerPluginParams = PluginParams<ControllerPluginManifest>;

}  // namespace conisim

/// Exports the library's controllers (once per library, at namespace scope).
#define CONISIM_EXPORT_CONTROLLER_PLUGINS(...) \
  CONISIM_DEFINE_PLUGIN_MANIFEST(::conisim::ControllerPluginManifest, conisim_controller_plugins, __VA_ARGS__)
