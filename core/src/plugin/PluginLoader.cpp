// Finding and opening plugin libraries. A library that loads is never closed again: captures it
// opened keep pointers into its code (depth sources, joint sets), and they may outlive any
// registry.

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <sstream>

#include "segue/plugin/PluginRegistry.h"
#include "segue/session/Session.h"

namespace segue {

Status PluginRegistry::loadLibrary(const std::filesystem::path& library) {
  const std::lock_guard lock(loading_);
  return loadLibraryLocked(library);
}

Status PluginRegistry::loadLibraryLocked(const std::filesystem::path& library) const {
  const Location where{library.string()};
  // RTLD_LOCAL: two plugins may carry their own copies of the same helper code.
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = dlerror();
    return fail(library,
                Status(StatusCode::IoError,
                       std::string("cannot load: ") + (reason ? reason : "dlopen failed"), where));
  }
  dlerror();
  void* symbol = dlsym(handle, SEGUE_PLUGIN_ENTRY_NAME);
  if (symbol == nullptr) {
    dlclose(handle);
    return fail(library,
                Status(StatusCode::Malformed,
                       "not a Segue plugin: no " SEGUE_PLUGIN_ENTRY_NAME " entry point", where));
  }
  SeguePluginEntryFunction entry = nullptr;
  static_assert(sizeof(entry) == sizeof(symbol));
  std::copy_n(reinterpret_cast<const char*>(&symbol), sizeof(symbol),
              reinterpret_cast<char*>(&entry));
  const SeguePluginDescriptor* descriptor = nullptr;
  try {
    descriptor = entry();
  } catch (...) {
    return fail(library, Status(StatusCode::Malformed, "entry point threw", where));
  }
  if (descriptor != nullptr && descriptor->apiVersion != kPluginApiVersion) {
    // Nothing of it has run beyond the entry point: safe to unload.
    Status status = registerDescriptor(descriptor, library);
    dlclose(handle);
    return status;
  }
  return registerDescriptor(descriptor, library);
}

void PluginRegistry::discoverFrom(const std::vector<std::filesystem::path>& folders) {
  const std::lock_guard lock(loading_);
  for (const std::filesystem::path& folder : folders) {
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) continue;
    searched_.push_back(folder);
    std::vector<std::filesystem::path> libraries;
    for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
      if (entry.path().extension() == ".so") libraries.push_back(entry.path());
    }
    std::sort(libraries.begin(), libraries.end());  // a stable, predictable load order
    pending_.insert(pending_.end(), libraries.begin(), libraries.end());
  }
}

void PluginRegistry::loadFrom(const std::vector<std::filesystem::path>& folders) {
  discoverFrom(folders);
  loadAllPending();
}

std::size_t PluginRegistry::pendingLibraries() const {
  const std::lock_guard lock(loading_);
  return pending_.size() - nextPending_;
}

bool PluginRegistry::loadNextPending() const {
  if (nextPending_ == pending_.size()) return false;
  const std::filesystem::path library = pending_[nextPending_++];
  // Failures are kept in failures(); one bad library never stops the others.
  (void)loadLibraryLocked(library);
  return true;
}

void PluginRegistry::loadAllPending() const {
  const std::lock_guard lock(loading_);
  while (loadNextPending()) {
  }
}

std::vector<std::filesystem::path> defaultPluginSearchPath() {
  std::vector<std::filesystem::path> folders;
  if (const char* variable = std::getenv("SEGUE_PLUGIN_PATH"); variable != nullptr) {
    std::stringstream list(variable);
    std::string folder;
    while (std::getline(list, folder, ':')) {
      if (!folder.empty()) folders.emplace_back(folder);
    }
  }
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    folders.push_back(
        (executable.parent_path() / ".." / "lib" / "segue" / "plugins").lexically_normal());
  }
#ifdef SEGUE_BUILD_PLUGIN_DIR
  // Only for programs run from the build tree: an installed program on the machine that built
  // it must see its own plugins, not the build's as well.
  if (!error) {
    const std::filesystem::path buildTree =
        std::filesystem::weakly_canonical(SEGUE_BUILD_TREE_DIR, error);
    const std::filesystem::path program = std::filesystem::weakly_canonical(executable, error);
    const bool inBuildTree =
        std::mismatch(buildTree.begin(), buildTree.end(), program.begin(), program.end()).first ==
        buildTree.end();
    if (!error && inBuildTree) folders.emplace_back(SEGUE_BUILD_PLUGIN_DIR);
    error.clear();
  }
#endif
  // The same folder reached two ways is searched once.
  std::vector<std::filesystem::path> unique;
  for (const auto& folder : folders) {
    const auto canonical = std::filesystem::weakly_canonical(folder, error);
    const auto& key = error ? folder : canonical;
    if (std::find(unique.begin(), unique.end(), key) == unique.end()) unique.push_back(key);
  }
  return unique;
}

PluginRegistry& processPluginRegistry() {
  static PluginRegistry registry;
  static std::once_flag found;
  std::call_once(found, [] { registry.discoverFrom(defaultPluginSearchPath()); });
  return registry;
}

void installPluginCaptureOpener() {
  captureOpenerHook() = [](const std::filesystem::path& path,
                           std::size_t cacheBytes) -> std::optional<Result<Capture>> {
    const PluginRegistry& registry = processPluginRegistry();
    if (registry.importerFor(path) == nullptr) return std::nullopt;
    PluginOptions options;
    options.cacheBytes = cacheBytes;
    return registry.open(path, options);
  };
}

}  // namespace segue
