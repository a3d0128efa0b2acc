// The rendering module (cddr_render_module.so): cddr_render built as a
// dlopen-able plugin, so that build/cddr loads OSMesa (-> LLVM) and
// libavcodec/libavformat only when it renders, not on every
// `cddr run --no-render` of a parameter sweep.
//
// The module exports one symbol, kModuleEntryPoint, an extern "C" function
// returning the table below. The table passes C++ types (std::string,
// std::function, exceptions derived from std::exception) across the
// boundary, which is sound because the module and the program come from the
// same build and share libstdc++; abi_version and layout catch a module left
// over from another build.
#pragma once

#include "cddr/render/plots.hpp"
#include "cddr/render/render.hpp"
#include "cddr/render/report.hpp"
#include "cddr/render/sweep_report.hpp"

#include <cstdint>

namespace cddr::render {

/// Bump when a signature below, or the meaning of a field, changes.
constexpr std::uint32_t kModuleAbiVersion = 3;  ///< 3: write_workspace_plots from the run's summary

/// Sizes of the structs passed by reference: a field added without bumping
/// kModuleAbiVersion still makes the program refuse the module.
constexpr std::uint64_t kModuleLayout = (std::uint64_t(sizeof(RenderOptions)) << 32) |
                                        (std::uint64_t(sizeof(RenderResult)) << 16) |
                                        std::uint64_t(sizeof(PlotOptions));

/// The entry points the program uses (same contracts as renderRun,
/// writeWorkspacePlots, writeComparisonReport and writeSweepReport; they
/// throw on failure).
struct ModuleV1 {
  std::uint32_t abi_version;
  std::uint64_t layout;
  RenderResult (*render_run)(const std::string& run_dir, const RenderOptions& options);
  std::vector<std::string> (*write_workspace_plots)(const std::string& dir, const PlotOptions& options);
  std::vector<std::string> (*write_comparison_report)(const std::string& out_dir,
                                                      const std::vector<std::string>& run_dirs);
  std::vector<std::string> (*write_sweep_report)(const std::string& sweep_dir, const PlotOptions& options);
};

/// The name of the module's only exported symbol, of type ModuleEntryPoint.
constexpr const char* kModuleEntryPoint = "cddr_render_module_v1";
using ModuleEntryPoint = const ModuleV1* (*)();

}  // namespace cddr::render
