// The loader of the rendering module. It is compiled into the cddr program
// only (not into cddr_runner), so the test binaries need no libdl.
#include "render_module.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#ifndef CDDR_RENDER_MODULE_FILE
#error "CDDR_RENDER_MODULE_FILE (the module's file name) must be set by the build"
#endif

namespace fs = std::filesystem;

namespace cddr::runner {
namespace {

/// Opens `path` and checks its entry point and ABI; nullptr with the reason
/// in `why` otherwise (the handle is closed again).
const render::ModuleV1* tryLoad(const fs::path& path, std::string& why) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    why = "no such file";
    return nullptr;
  }
  // RTLD_NOW: a missing symbol fails here, not in the middle of a render;
  // RTLD_LOCAL: nothing of the module becomes visible to later loads.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    why = ::dlerror();
    // glibc starts the message with the path, which the caller prints already.
    const std::string prefix = path.string() + ": ";
    if (why.compare(0, prefix.size(), prefix) == 0) why.erase(0, prefix.size());
    return nullptr;
  }
  const auto entry = reinterpret_cast<render::ModuleEntryPoint>(::dlsym(handle, render::kModuleEntryPoint));
  const render::ModuleV1* module = entry ? entry() : nullptr;
  if (!module) {
    why = std::string("no entry point ") + render::kModuleEntryPoint + " (not a cddr rendering module?)";
  } else if (module->abi_version != render::kModuleAbiVersion || module->layout != render::kModuleLayout) {
    why = "ABI version " + std::to_string(module->abi_version) + " layout " + std::to_string(module->layout) +
          ", this program needs version " + std::to_string(render::kModuleAbiVersion) + " layout " +
          std::to_string(render::kModuleLayout) + " (module from another build?)";
  } else if (!module->render_run || !module->write_workspace_plots || !module->write_comparison_report ||
             !module->write_sweep_report) {
    why = "incomplete entry table";
  } else {
    return module;  // kept loaded until exit: its functions are used to the end
  }
  ::dlclose(handle);
  return nullptr;
}

const render::ModuleV1& load() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("cannot load the rendering module: cannot read /proc/self/exe to find it: " +
                             ec.message());
  const fs::path dir = exe.parent_path();  // build/ in a build tree, PREFIX/bin/ when installed
  const fs::path candidates[] = {dir / CDDR_RENDER_MODULE_FILE,
                                 dir.parent_path() / "lib" / "cddr" / CDDR_RENDER_MODULE_FILE};
  std::string tried;
  for (const fs::path& path : candidates) {
    std::string why;
    if (const auto* module = tryLoad(path, why)) return *module;
    tried += "\n  " + path.string() + ": " + why;
  }
  throw std::runtime_error("cannot load the rendering module, which video, plots and reports need "
                           "(`cddr run --no-render` does not), tried:" + tried);
}

}  // namespace

const render::ModuleV1& renderModule() {
  // A failed load throws out of the initialiser, so the next call tries again.
  static const render::ModuleV1& module = load();
  return module;
}

}  // namespace cddr::runner
