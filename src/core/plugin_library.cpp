#include "conisim/core/plugin_library.hpp"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "conisim/core/sha256.hpp"

namespace conisim {
namespace fs = std::filesystem;

const PluginLibrary& load_plugin_library(const std::string& path) {
  // Process-wide because dlopen is: a library is mapped once whoever asks. Never unloaded.
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<PluginLibrary>> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  std::error_code ec;
  const fs::path canonical = fs::canonical(path, ec);
  if (ec) throw InputError("plugin library " + path + ": " + ec.message());
  if (!fs::is_regular_file(canonical)) throw InputError("plugin library " + path + ": not a regular file");
  if (auto it = loaded.find(canonical.string()); it != loaded.end()) return *it->second;
  auto lib = std::make_unique<PluginLibrary>();
  lib->path = path;
  lib->canonical = canonical.string();
  lib->sha256 = sha256_file(canonical);  // before dlopen: the bytes that are then mapped
  ::dlerror();
  lib->handle = ::dlopen(lib->canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle) {
    const char* why = ::dlerror();
    throw InputError("plugin library " + path + ": cannot load it: " + (why ? why : "unknown reason"));
  }
  return *loaded.emplace(lib->canonical, std::move(lib)).first->second;
}

const PluginHeader* plugin_manifest(const PluginLibrary& lib, const char* symbol, const char* what) {
  ::dlerror();
  void* fn = ::dlsym(lib.handle, symbol);
  if (!fn)
    throw InputError("plugin library " + lib.path + " provides no " + what + "s (no symbol " + symbol +
                     "; export them with CONISIM_EXPORT_" +
                     (std::strcmp(what, "planner") == 0 ? "PLANNER" : "CONTROLLER") + "_PLUGINS, docs/extending.md)");
  using Getter = const void* (*)();  // the type CONISIM_DEFINE_PLUGIN_MANIFEST defines it with
  Getter get = nullptr;
  std::memcpy(&get, &fn, sizeof get);  // dlsym gives an object pointer; POSIX guarantees the round trip
  // A manifest is standard-layout and starts with its header: the two addresses are one.
  const auto* h = static_cast<const PluginHeader*>(get());
  if (!h) throw InputError("plugin library " + lib.path + ": " + symbol + "() returned no manifest");
  const std::string theirs = h->conisim_version ? h->conisim_version : "?";
  if (h->abi_version != kPluginAbiVersion || theirs != CONISIM_VERSION)
    throw InputError("plugin library " + lib.path + " was built against conisim " + theirs + " (plugin ABI " +
                     std::to_string(h->abi_version) + (h->compiler ? std::string(", ") + h->compiler : "") +
                     "); this is conisim " + CONISIM_VERSION + " (plugin ABI " + std::to_string(kPluginAbiVersion) +
                     "): rebuild the plugin against this conisim");
  return h;
}

}  // namespace conisim
