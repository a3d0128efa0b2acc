// The entry point of cddr_render_module.so (see cddr/render/module.hpp). The
// module is linked with a version script (module.map) that keeps this the
// only exported symbol: the module's own static copies of cddr_render and
// cddr_scenario stay private and cannot bind to, or be bound by, the
// program's copies.
#include "cddr/render/module.hpp"

namespace {

const cddr::render::ModuleV1 kModule = {
    cddr::render::kModuleAbiVersion,
    cddr::render::kModuleLayout,
    &cddr::render::renderRun,
    &cddr::render::writeWorkspacePlots,
    &cddr::render::writeComparisonReport,
    &cddr::render::writeSweepReport,
};

}  // namespace

extern "C" __attribute__((visibility("default"))) const cddr::render::ModuleV1* cddr_render_module_v1() {
  return &kModule;
}
