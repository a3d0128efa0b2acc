// Loads the rendering module (cddr/render/module.hpp) on first use, so that
// build/cddr pays for OSMesa and libav* only when it renders.
#pragma once

#include <cddr/render/module.hpp>

namespace cddr::runner {

/// The rendering module, dlopen'ed on the first call from, in order, the
/// program's directory and <program's directory>/../lib/cddr/, then kept
/// until exit. Throws std::runtime_error naming every path tried and why each
/// failed (not found, dlerror(), missing entry point, other ABI).
const render::ModuleV1& renderModule();

}  // namespace cddr::runner
